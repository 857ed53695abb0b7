<!--
  Vertical head: a tall, thin plate standing up on the neck, its top edge continued by a crest
  (a thin fin with a rounded top) along the whole back to the tail.
  Collision shape only; mass and inertia are fixed in minidog6m.xml (docs/knockdown.md).
  Headstand: nose down, the plate's lower front edge and the two front feet form a tripod at
  ~70° pitch with the centre of mass between them. No lying on the back: on its back the robot
  rests on the crest's rounded top edge alone, a line under the centre of mass, and tips onto a
  side, where it rests on the side covers (and feet, or the crest, 34° from lying flat on the
  side). The crest runs to the tail, so no part of the back can also touch and prop it up.
-->
<mujoco>
  <geom name="head_shape" type="box" pos="0.015 0 0.115" size="0.03 0.008 0.045" rgba="0.3 0.7 0.3 1"/>
  <geom name="head_crest" type="capsule" fromto="-0.285 0 0.13 0.045 0 0.16" size="0.012" rgba="0.3 0.7 0.3 1"/>
  <geom name="head_fin" type="box" pos="-0.1405 0 0.0929" euler="0 -5.2 0" size="0.1306 0.006 0.05" rgba="0.3 0.7 0.3 1"/>
  <geom name="head_neck" type="capsule" fromto="-0.02 0 0.02 0.005 0 0.08" size="0.015" rgba="0.3 0.7 0.3 1"/>
</mujoco>
