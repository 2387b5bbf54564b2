<!--
  A three-cable planar point-mass robot (not one of the papers' robots): a 4 kg point mass on two
  slides in the plane z = 0, pulled by three rigid cables wound on pulleys at the vertices of an
  equilateral triangle of circumradius 0.8 m. Drive "rigid_pulley", task "planar_translational".
  Three cables for two degrees of freedom: the smallest redundancy that can keep every cable taut.
  Cable 1 runs to the bottom vertex A1 = (0, -0.8); cables 2, 3 counter-clockwise from it.
  See README.md for every parameter.
-->
<mujoco model="tri_point">
  <compiler angle="radian" autolimits="true"/>

  <!-- RK4 at 1 ms: a smooth ODE (no contact, no constraint). Gravity along -z, normal to the plane:
       the slides carry it and it does no work. -->
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>

  <custom>
    <text name="cablesim_drive" data="rigid_pulley"/>
    <text name="cablesim_task" data="planar_translational"/>
    <!-- r = 0.02 m, J = 2e-4 kg m^2, c = 5e-3 N m s -->
    <numeric name="cablesim_winch_radius" data="0.02"/>
    <numeric name="cablesim_winch_inertia" data="0.0002"/>
    <numeric name="cablesim_winch_damping" data="0.005"/>
    <!-- L0 = 0.8 m: every cable's length with the point mass at the triangle's centre -->
    <numeric name="cablesim_reference_length" data="0.8 0.8 0.8"/>
  </custom>

  <default>
    <!-- Massless inextensible cable on a pulley: tendon armature J/r^2 [kg], damping c/r^2 [N s/m]. -->
    <default class="cable">
      <tendon armature="0.5" damping="12.5" width="0.003" rgba="0.9 0.6 0.1 1"/>
    </default>
    <default class="anchor">
      <site type="sphere" size="0.012" rgba="0.8 0.1 0.1 1"/>
    </default>
    <default class="attachment">
      <site type="sphere" size="0.006" rgba="0.1 0.6 0.1 1"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" density="0" rgba="0.6 0.6 0.65 1"/>
    </default>
    <!-- Pulley torque [N m]; gear = -1/r: a positive torque pulls. +-10 N m: 500 N of tension. -->
    <motor ctrllimited="true" ctrlrange="-10 10" gear="-50.0"/>
  </default>

  <worldbody>
    <geom name="frame_side_12" class="visual" type="capsule" size="0.008" fromto="4.898587196589413e-17 -0.8 0  0.692820323027551 0.39999999999999997 0"/>
    <geom name="frame_side_23" class="visual" type="capsule" size="0.008" fromto="0.692820323027551 0.39999999999999997 0  -0.692820323027551 0.39999999999999997 0"/>
    <geom name="frame_side_31" class="visual" type="capsule" size="0.008" fromto="-0.692820323027551 0.39999999999999997 0  4.898587196589413e-17 -0.8 0"/>
    <site name="anchor_1" class="anchor" pos="4.898587196589413e-17 -0.8 0"/>
    <site name="anchor_2" class="anchor" pos="0.692820323027551 0.39999999999999997 0"/>
    <site name="anchor_3" class="anchor" pos="-0.692820323027551 0.39999999999999997 0"/>
    <!-- The point mass: slides along x and y, no rotation; every cable attached at its centre. -->
    <body name="platform" pos="0 0 0">
      <joint name="platform_x" type="slide" axis="1 0 0"/>
      <joint name="platform_y" type="slide" axis="0 1 0"/>
      <inertial pos="0 0 0" mass="4" diaginertia="1e-3 1e-3 1e-3"/>
      <geom name="platform_payload" class="visual" type="sphere" size="0.03" rgba="0.2 0.3 0.8 1"/>
      <site name="platform_center" type="sphere" size="0.004" rgba="1 1 1 1"/>
        <site name="attachment_1" class="attachment"/>
        <site name="attachment_2" class="attachment"/>
        <site name="attachment_3" class="attachment"/>
    </body>
  </worldbody>

  <tendon>
    <spatial name="cable_1" class="cable"><site site="anchor_1"/><site site="attachment_1"/></spatial>
    <spatial name="cable_2" class="cable"><site site="anchor_2"/><site site="attachment_2"/></spatial>
    <spatial name="cable_3" class="cable"><site site="anchor_3"/><site site="attachment_3"/></spatial>
  </tendon>

  <actuator>
    <motor name="winch_1" tendon="cable_1"/>
    <motor name="winch_2" tendon="cable_2"/>
    <motor name="winch_3" tendon="cable_3"/>
  </actuator>

  <!-- The point mass at the triangle's centre (every pulley angle zero), at rest. -->
  <keyframe>
    <key name="home" qpos="0 0"/>
  </keyframe>
</mujoco>
