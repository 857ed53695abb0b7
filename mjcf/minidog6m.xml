<!--
  MiniDog6M: a six-servo quadruped (after the paper "Standing up with motor primitives").

  Two body halves joined by a spine with a bend (pitch) and a twist (roll) servo; four pitch-only
  legs (front shoulders, hind hips), each with a passive spring-damper slide (the paper's
  "resilient spring"). Dimensions and masses are documented in docs/model.md.

  This file is the one body definition shared by all heads and grounds. The loader
  (src/robot/model.rs) supplies the two included files from memory:
    head.xml   - the head's geoms, one of mjcf/heads/{original,vertical,round}.xml
    ground.xml - the ground plane, generated from the slope angle and direction
  The head body's inertial element is fixed here, so mass and centre of mass never depend on
  the head's shape.
-->
<mujoco model="minidog6m">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" gravity="0 0 -9.81"/>
  <size memory="4M"/>

  <default>
    <!-- Robot geoms collide with the ground only (contype 1, conaffinity 0). -->
    <geom contype="1" conaffinity="0" friction="1.0 0.005 0.0001" condim="3" solref="0.004 1"
          rgba="0.85 0.85 0.8 1"/>
    <joint armature="0.002" damping="0.05"/>
    <position kp="15" kv="0.2" forcerange="-1.5 1.5"/>
    <default class="leg">
      <joint type="hinge" axis="0 1 0" range="-135 135"/>
      <geom type="capsule" size="0.01" rgba="0.2 0.2 0.25 1"/>
    </default>
    <default class="spring">
      <joint type="slide" axis="0 0 1" range="-0.005 0.02" stiffness="600" damping="3"
             armature="0" springref="0"/>
    </default>
    <default class="housing">
      <geom type="box" size="0.022 0.012 0.022" rgba="0.1 0.3 0.7 1"/>
    </default>
    <!-- Massless collision shells (no effect on mass, inertia or the gait; docs/knockdown.md):
         side covers over the servo housings, flush with the legs' outer faces and the back, so
         that lying on a side is a stable rest; and a tail, so that standing on the tail is not. -->
    <default class="cover">
      <geom type="box" size="0.022 0.012 0.022" mass="0" rgba="0.1 0.3 0.7 0.4"/>
    </default>
  </default>

  <worldbody>
    <include file="ground.xml"/>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true"/>

    <!-- Hind half: the root body. Its origin is the centre of the hind half. -->
    <body name="hind" pos="0 0 0.135">
      <freejoint name="root"/>
      <geom name="hind_torso" type="box" size="0.07 0.06 0.03" mass="0.30"/>
      <geom name="hind_housing_l" class="housing" pos="-0.04 0.07 0" mass="0.04"/>
      <geom name="hind_housing_r" class="housing" pos="-0.04 -0.07 0" mass="0.04"/>
      <geom name="hind_cover_l" class="cover" pos="-0.04 0.09 0.008"/>
      <geom name="hind_cover_r" class="cover" pos="-0.04 -0.09 0.008"/>
      <geom name="tail" class="cover" type="capsule" fromto="-0.07 0 0 -0.19 0 0" size="0.008"/>

      <body name="hl_leg" pos="-0.04 0.092 0">
        <joint name="hl_hip" class="leg"/>
        <geom name="hl_thigh" class="leg" fromto="0 0 0 0 0 -0.065" mass="0.04"/>
        <body name="hl_shank">
          <joint name="hl_spring" class="spring"/>
          <geom name="hl_shin" class="leg" fromto="0 0 -0.055 0 0 -0.1" mass="0.015"/>
          <geom name="hl_foot" type="sphere" size="0.012" pos="0 0 -0.1" mass="0.005" rgba="0.1 0.1 0.1 1"/>
        </body>
      </body>
      <body name="hr_leg" pos="-0.04 -0.092 0">
        <joint name="hr_hip" class="leg"/>
        <geom name="hr_thigh" class="leg" fromto="0 0 0 0 0 -0.065" mass="0.04"/>
        <body name="hr_shank">
          <joint name="hr_spring" class="spring"/>
          <geom name="hr_shin" class="leg" fromto="0 0 -0.055 0 0 -0.1" mass="0.015"/>
          <geom name="hr_foot" type="sphere" size="0.012" pos="0 0 -0.1" mass="0.005" rgba="0.1 0.1 0.1 1"/>
        </body>
      </body>

      <!-- Front half, its origin at its centre; the spine joints sit at the junction. -->
      <body name="front" pos="0.15 0 0">
        <joint name="bend" type="hinge" axis="0 1 0" pos="-0.075 0 0" range="-45 45"/>
        <joint name="twist" type="hinge" axis="1 0 0" pos="-0.075 0 0" range="-90 90"/>
        <geom name="front_torso" type="box" size="0.065 0.06 0.03" mass="0.30"/>
        <geom name="front_housing_l" class="housing" pos="0.04 0.07 0" mass="0.04"/>
        <geom name="front_housing_r" class="housing" pos="0.04 -0.07 0" mass="0.04"/>
        <geom name="front_cover_l" class="cover" pos="0.04 0.09 0.008"/>
        <geom name="front_cover_r" class="cover" pos="0.04 -0.09 0.008"/>

        <body name="fl_leg" pos="0.04 0.092 0">
          <joint name="fl_shoulder" class="leg"/>
          <geom name="fl_thigh" class="leg" fromto="0 0 0 0 0 -0.065" mass="0.04"/>
          <body name="fl_shank">
            <joint name="fl_spring" class="spring"/>
            <geom name="fl_shin" class="leg" fromto="0 0 -0.055 0 0 -0.1" mass="0.015"/>
            <geom name="fl_foot" type="sphere" size="0.012" pos="0 0 -0.1" mass="0.005" rgba="0.1 0.1 0.1 1"/>
          </body>
        </body>
        <body name="fr_leg" pos="0.04 -0.092 0">
          <joint name="fr_shoulder" class="leg"/>
          <geom name="fr_thigh" class="leg" fromto="0 0 0 0 0 -0.065" mass="0.04"/>
          <body name="fr_shank">
            <joint name="fr_spring" class="spring"/>
            <geom name="fr_shin" class="leg" fromto="0 0 -0.055 0 0 -0.1" mass="0.015"/>
            <geom name="fr_foot" type="sphere" size="0.012" pos="0 0 -0.1" mass="0.005" rgba="0.1 0.1 0.1 1"/>
          </body>
        </body>

        <!-- The head: fixed inertia for every shape; the shape comes from head.xml. -->
        <body name="head" pos="0.065 0 0">
          <inertial pos="0.03 0 0.01" mass="0.12" diaginertia="6e-5 6e-5 6e-5"/>
          <include file="head.xml"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="fl_shoulder" joint="fl_shoulder" inheritrange="1"/>
    <position name="fr_shoulder" joint="fr_shoulder" inheritrange="1"/>
    <position name="hl_hip" joint="hl_hip" inheritrange="1"/>
    <position name="hr_hip" joint="hr_hip" inheritrange="1"/>
    <position name="bend" joint="bend" inheritrange="1"/>
    <position name="twist" joint="twist" inheritrange="1"/>
  </actuator>
</mujoco>
