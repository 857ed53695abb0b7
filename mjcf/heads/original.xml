<!-- Original head: a forward-pointing snout box. Shape only: the inertia is set in minidog6m.xml. -->
<mujoco>
  <geom name="head_shape" type="box" pos="0.03 0 0.01" size="0.03 0.035 0.03" rgba="0.8 0.3 0.2 1"/>
</mujoco>
