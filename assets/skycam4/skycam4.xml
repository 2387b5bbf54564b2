<!-- skycam4: built by `cablesim robot build` from robots/skycam4.toml; see README.md. -->
<mujoco model="skycam4">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.12" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.36 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.18 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.09 10" pos="-15 0 15" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.09 15" pos="0 -10 15" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.09 15" pos="0 10 15" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.09 10" pos="15 0 15" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.09 7.5" pos="-15 -10 7.5" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.09 7.5" pos="-15 10 7.5" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.09 7.5" pos="15 -10 7.5" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.09 7.5" pos="15 10 7.5" quat="0 1 0 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="15 10 15" />
    <site name="anchor_2" class="anchor" pos="-15 10 15" />
    <site name="anchor_3" class="anchor" pos="-15 -10 15" />
    <site name="anchor_4" class="anchor" pos="15 -10 15" />
    <body name="platform">
      <inertial pos="0 0 0" mass="15" diaginertia="0.135 0.135 0.135" />
      <joint name="platform_x" type="slide" axis="1 0 0" />
      <joint name="platform_y" type="slide" axis="0 1 0" />
      <joint name="platform_z" type="slide" />
      <geom name="platform_body" class="visual" size="0.3" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.12" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" />
      <site name="attachment_2" class="attachment" />
      <site name="attachment_3" class="attachment" />
      <site name="attachment_4" class="attachment" />
    </body>
  </worldbody>
  <tendon>
    <spatial name="cable_1" class="cable" damping="4.999999999999999" armature="4.999999999999999" springlength="-1">
      <site site="anchor_1" />
      <site site="attachment_1" />
    </spatial>
    <spatial name="cable_2" class="cable" damping="4.999999999999999" armature="4.999999999999999" springlength="-1">
      <site site="anchor_2" />
      <site site="attachment_2" />
    </spatial>
    <spatial name="cable_3" class="cable" damping="4.999999999999999" armature="4.999999999999999" springlength="-1">
      <site site="anchor_3" />
      <site site="attachment_3" />
    </spatial>
    <spatial name="cable_4" class="cable" damping="4.999999999999999" armature="4.999999999999999" springlength="-1">
      <site site="anchor_4" />
      <site site="attachment_4" />
    </spatial>
  </tendon>
  <actuator>
    <general name="winch_1" tendon="cable_1" ctrlrange="-300 300" ctrllimited="true" gear="-10" />
    <general name="winch_2" tendon="cable_2" ctrlrange="-300 300" ctrllimited="true" gear="-10" />
    <general name="winch_3" tendon="cable_3" ctrlrange="-300 300" ctrllimited="true" gear="-10" />
    <general name="winch_4" tendon="cable_4" ctrlrange="-300 300" ctrllimited="true" gear="-10" />
  </actuator>
  <custom>
    <numeric name="cablesim_winch_radius" size="1" data="0.1" />
    <numeric name="cablesim_winch_inertia" size="1" data="0.05" />
    <numeric name="cablesim_winch_damping" size="1" data="0.05" />
    <numeric name="cablesim_reference_length" size="4" data="19.339079605813716 19.339079605813716 19.339079605813716 19.339079605813716" />
    <numeric name="cablesim_tension_min" size="4" data="20 20 20 20" />
    <numeric name="cablesim_tension_max" size="4" data="3000 3000 3000 3000" />
    <text name="cablesim_drive" data="rigid_pulley" />
    <text name="cablesim_task" data="spatial_translational" />
  </custom>
  <keyframe>
    <key name="home" qpos="0 0 8" ctrl="10.1633770142696 10.1633770142696 10.1633770142696 10.1633770142696" />
  </keyframe>
</mujoco>
