# MiniDog6M running gait: one sinusoid per motor (src/robot/gait.rs), no stance/flight phases.
# target = offset + amplitude * sin(2*pi*frequency*t + phase), degrees; clamped to the motor range.
# Leg angles: positive swings the foot backwards (towards -x), negative forwards.
# Bend: positive pitches the front half nose-down (back arched), negative nose-up (back hollow).
#
# A running (flying) trot: diagonal pairs FL+HR and FR+HL alternate (left/right 180 deg apart),
# the hind leg of a pair 73 deg behind its front leg; the spine bends at twice the stride
# frequency, hollow in the middle of each diagonal stance. Front feet always reach ahead of the
# shoulders (offset -44), hind feet sweep under and behind the hips (offset +7). The commanded
# amplitudes exceed what the servo can follow at 3.8 Hz (400 deg/s), so the joints move in
# near-triangle waves of about +-24 deg (legs) and +-12 deg (bend); see docs/gait.md.
front_left:  { amplitude_deg: 30, frequency_hz: 3.8, offset_deg: -44, phase_deg: 0 }
front_right: { amplitude_deg: 30, frequency_hz: 3.8, offset_deg: -44, phase_deg: 180 }
hind_left:   { amplitude_deg: 32, frequency_hz: 3.8, offset_deg: 7, phase_deg: 107 }
hind_right:  { amplitude_deg: 32, frequency_hz: 3.8, offset_deg: 7, phase_deg: 287 }
bend:        { amplitude_deg: 20, frequency_hz: 7.6, offset_deg: 0, phase_deg: 128 }
twist:       { amplitude_deg: 0,  frequency_hz: 3.8, offset_deg: 0, phase_deg: 0 }
