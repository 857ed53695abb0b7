<!--
  Round head: a large ball in front and a round shell (an ellipsoid) over the whole back.
  Collision shape only; mass and inertia are fixed in minidog6m.xml (docs/knockdown.md).
  No headstand: nose down, the ball meets the ground together with the front feet at only ~30°
  pitch, where the centre of mass is behind the feet, so the robot drops back onto its feet;
  steeper, only the ball touches, far below the centre of mass: no balance either.
  No lying on the back: across the back the shell's centre of curvature is 0.110 m (b²/c) from
  its top, the robot's centre of mass 0.133 m (the shell is centred 3.3 cm above it): lying on
  the back is an unstable balance, and the robot rolls on to a side, where it rests on the
  shell's flank (just outside the legs) and its feet.
-->
<mujoco>
  <geom name="head_shape" type="sphere" pos="0.05 0 0.01" size="0.07" rgba="0.3 0.4 0.9 1"/>
  <geom name="head_dome" type="ellipsoid" pos="-0.122 0 0.025" size="0.18 0.105 0.1" rgba="0.3 0.4 0.9 0.5"/>
</mujoco>
