# MiniDog6M running gait: one sinusoid per motor (src/robot/gait.rs).
# target = offset + amplitude * sin(2*pi*frequency*t + phase), degrees; clamped to the motor range.
# A bounding gait: both front legs together, both hind legs together, the spine bending in time.
front_left:  { amplitude_deg: 35, frequency_hz: 3.0, offset_deg: 0, phase_deg: 180 }
front_right: { amplitude_deg: 35, frequency_hz: 3.0, offset_deg: 0, phase_deg: 180 }
hind_left:   { amplitude_deg: 35, frequency_hz: 3.0, offset_deg: 0, phase_deg: 0 }
hind_right:  { amplitude_deg: 35, frequency_hz: 3.0, offset_deg: 0, phase_deg: 0 }
bend:        { amplitude_deg: 10, frequency_hz: 3.0, offset_deg: 0, phase_deg: 270 }
twist:       { amplitude_deg: 0,  frequency_hz: 3.0, offset_deg: 0, phase_deg: 0 }
