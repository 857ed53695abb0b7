<!-- Vertical head: a tall plate standing up above the back, so the robot cannot lie on its back. -->
<mujoco>
  <geom name="head_shape" type="box" pos="0.02 0 0.06" size="0.02 0.035 0.08" rgba="0.3 0.7 0.3 1"/>
</mujoco>
