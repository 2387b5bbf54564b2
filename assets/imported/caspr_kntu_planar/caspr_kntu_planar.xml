<!-- caspr_kntu_planar: built by `cablesim robot build` from robots/imported/caspr_kntu_planar.toml; see README.md. -->
<mujoco model="caspr_kntu_planar">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.00896" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.02688 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.01344 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.00672 1.05" pos="-1.12 0 0" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.00672 1.12" pos="0 -1.05 0" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.00672 1.12" pos="0 1.05 0" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.00672 1.05" pos="1.12 0 0" quat="0.707107 0.707107 0 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="-1.12 -1.05 0" />
    <site name="anchor_2" class="anchor" pos="-1.12 1.05 0" />
    <site name="anchor_3" class="anchor" pos="1.12 -1.05 0" />
    <site name="anchor_4" class="anchor" pos="1.12 1.05 0" />
    <body name="platform">
      <inertial pos="0 0 0" mass="5" diaginertia="0.05 0.05 0.1" />
      <joint name="platform_x" type="slide" axis="1 0 0" />
      <joint name="platform_y" type="slide" axis="0 1 0" />
      <joint name="platform_yaw" />
      <geom name="platform_body" class="visual" size="0.15 0.0224 0.0224" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.008960000000000001" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="-0.15 0 0" />
      <site name="attachment_2" class="attachment" pos="-0.15 0 0" />
      <site name="attachment_3" class="attachment" pos="0.15 0 0" />
      <site name="attachment_4" class="attachment" pos="0.15 0 0" />
    </body>
  </worldbody>
  <tendon>
    <spatial name="cable_1" class="cable" springlength="-1">
      <site site="anchor_1" />
      <site site="attachment_1" />
    </spatial>
    <spatial name="cable_2" class="cable" springlength="-1">
      <site site="anchor_2" />
      <site site="attachment_2" />
    </spatial>
    <spatial name="cable_3" class="cable" springlength="-1">
      <site site="anchor_3" />
      <site site="attachment_3" />
    </spatial>
    <spatial name="cable_4" class="cable" springlength="-1">
      <site site="anchor_4" />
      <site site="attachment_4" />
    </spatial>
  </tendon>
  <actuator>
    <general name="cable_1" tendon="cable_1" ctrlrange="0 60" ctrllimited="true" gear="-1" />
    <general name="cable_2" tendon="cable_2" ctrlrange="0 60" ctrllimited="true" gear="-1" />
    <general name="cable_3" tendon="cable_3" ctrlrange="0 60" ctrllimited="true" gear="-1" />
    <general name="cable_4" tendon="cable_4" ctrlrange="0 60" ctrllimited="true" gear="-1" />
  </actuator>
  <custom>
    <numeric name="cablesim_tension_min" size="4" data="0.001 0.001 0.001 0.001" />
    <numeric name="cablesim_tension_max" size="4" data="60 60 60 60" />
    <text name="cablesim_drive" data="force" />
    <text name="cablesim_task" data="planar" />
  </custom>
  <keyframe>
    <key name="home" ctrl="30.0005 30.0005 30.0005 30.0005" />
  </keyframe>
</mujoco>
