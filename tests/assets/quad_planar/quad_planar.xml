<!--
  A four-cable planar robot with a turning platform (not one of the papers' robots): a 3 kg,
  0.2 x 0.1 m platform on the slides platform_x, platform_y and the hinge platform_yaw in the
  plane z = 0, pulled by four rigid cables on pulleys at the corners of a 1.2 x 0.8 m frame.
  Drive "rigid_pulley", task "planar" (x, y, phi). Cable i runs from frame corner A_i
  (counter-clockwise from (+x, +y)) to the platform corner on the other side in x (crossed
  cables: a moment arm of 0.09 m each, where same-side corners give 0.016 m). See README.md.
-->
<mujoco model="quad_planar">
  <compiler angle="radian" autolimits="true"/>

  <!-- RK4 at 1 ms: a smooth ODE. Gravity -z, normal to the plane: the joints carry it. -->
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>

  <custom>
    <text name="cablesim_drive" data="rigid_pulley"/>
    <text name="cablesim_task" data="planar"/>
    <numeric name="cablesim_winch_radius" data="0.02"/>
    <numeric name="cablesim_winch_inertia" data="0.0002"/>
    <numeric name="cablesim_winch_damping" data="0.005"/>
    <!-- L0_i = |A_i - B_i| at home: every pulley angle zero there -->
    <numeric name="cablesim_reference_length" data="0.7826237921249264 0.7826237921249264 0.7826237921249264 0.7826237921249264"/>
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
    <site name="anchor_1" class="anchor" pos="0.6 0.4 0"/>
    <site name="anchor_2" class="anchor" pos="-0.6 0.4 0"/>
    <site name="anchor_3" class="anchor" pos="-0.6 -0.4 0"/>
    <site name="anchor_4" class="anchor" pos="0.6 -0.4 0"/>
    <body name="platform" pos="0 0 0">
      <joint name="platform_x" type="slide" axis="1 0 0"/>
      <joint name="platform_y" type="slide" axis="0 1 0"/>
      <joint name="platform_yaw" type="hinge" axis="0 0 1"/>
      <!-- 3 kg, Izz = 3 (0.2^2 + 0.1^2)/12 = 0.0125 kg m^2 (a uniform plate), centre of mass at
           the origin -->
      <inertial pos="0 0 0" mass="3" diaginertia="0.0025 0.01 0.0125"/>
      <geom name="platform_plate" class="visual" type="box" size="0.1 0.05 0.01" rgba="0.2 0.3 0.8 1"/>
      <site name="platform_center" type="sphere" size="0.004" rgba="1 1 1 1"/>
      <site name="attachment_1" class="attachment" pos="-0.1 0.05 0"/>
      <site name="attachment_2" class="attachment" pos="0.1 0.05 0"/>
      <site name="attachment_3" class="attachment" pos="0.1 -0.05 0"/>
      <site name="attachment_4" class="attachment" pos="-0.1 -0.05 0"/>
    </body>
  </worldbody>

  <tendon>
    <spatial name="cable_1" class="cable"><site site="anchor_1"/><site site="attachment_1"/></spatial>
    <spatial name="cable_2" class="cable"><site site="anchor_2"/><site site="attachment_2"/></spatial>
    <spatial name="cable_3" class="cable"><site site="anchor_3"/><site site="attachment_3"/></spatial>
    <spatial name="cable_4" class="cable"><site site="anchor_4"/><site site="attachment_4"/></spatial>
  </tendon>

  <actuator>
    <motor name="winch_1" tendon="cable_1"/>
    <motor name="winch_2" tendon="cable_2"/>
    <motor name="winch_3" tendon="cable_3"/>
    <motor name="winch_4" tendon="cable_4"/>
  </actuator>

  <!-- The platform at the frame's centre, unturned (every pulley angle zero), at rest. -->
  <keyframe>
    <key name="home" qpos="0 0 0"/>
  </keyframe>
</mujoco>
