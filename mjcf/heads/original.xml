<!--
  Original head: a box head held up on a short neck, its face 7 cm ahead of the front shoulders.
  Collision shape only; mass and inertia are fixed in minidog6m.xml (docs/knockdown.md).
  Headstand: nose down, the face's lower front edge and the two front feet form a tripod at ~70°
  pitch with the centre of mass between them. On its back the head's flat top and the tail carry
  it (pitched ~18°), so that is a rest too.
-->
<mujoco>
  <geom name="head_shape" type="box" pos="0.015 0 0.10" size="0.03 0.035 0.03" rgba="0.8 0.3 0.2 1"/>
  <geom name="head_neck" type="capsule" fromto="-0.02 0 0.02 0.005 0 0.08" size="0.015" rgba="0.8 0.3 0.2 1"/>
</mujoco>
