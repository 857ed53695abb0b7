<!-- Round head: a sphere; no flat face to stand on. -->
<mujoco>
  <geom name="head_shape" type="sphere" pos="0.03 0 0.01" size="0.045" rgba="0.3 0.4 0.9 1"/>
</mujoco>
