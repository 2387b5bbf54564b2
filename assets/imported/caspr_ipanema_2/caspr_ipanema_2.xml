<!-- caspr_ipanema_2: built by `cablesim robot build` from robots/imported/caspr_ipanema_2.toml; see README.md. -->
<mujoco model="caspr_ipanema_2">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.032" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.096 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.048 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.024 2" pos="-4 -3 3" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.024 3" pos="-4 0 1" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.024 4" pos="0 -3 1" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.024 3" pos="-4 0 5" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.024 4" pos="0 -3 5" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.024 2" pos="-4 3 3" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.024 4" pos="0 3 1" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.024 4" pos="0 3 5" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.024 2" pos="4 -3 3" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.024 3" pos="4 0 1" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.024 3" pos="4 0 5" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.024 2" pos="4 3 3" quat="0 1 0 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="-4 3 5" />
    <site name="anchor_2" class="anchor" pos="4 3 5" />
    <site name="anchor_3" class="anchor" pos="4 -3 5" />
    <site name="anchor_4" class="anchor" pos="-4 -3 5" />
    <site name="anchor_5" class="anchor" pos="-4 3 1" />
    <site name="anchor_6" class="anchor" pos="4 3 1" />
    <site name="anchor_7" class="anchor" pos="4 -3 1" />
    <site name="anchor_8" class="anchor" pos="-4 -3 1" />
    <body name="platform">
      <inertial pos="0 0 0.5" mass="10" diaginertia="1 1 1" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="0.75 0.125 0.25" pos="0 0 0.5" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.032" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="-0.65 0.125 0.25" />
      <site name="attachment_2" class="attachment" pos="0.65 0.125 0.25" />
      <site name="attachment_3" class="attachment" pos="0.65 -0.125 0.25" />
      <site name="attachment_4" class="attachment" pos="-0.65 -0.125 0.25" />
      <site name="attachment_5" class="attachment" pos="-0.75 0.1 0.75" />
      <site name="attachment_6" class="attachment" pos="0.75 0.1 0.75" />
      <site name="attachment_7" class="attachment" pos="0.75 -0.1 0.75" />
      <site name="attachment_8" class="attachment" pos="-0.75 -0.1 0.75" />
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
    <spatial name="cable_5" class="cable" springlength="-1">
      <site site="anchor_5" />
      <site site="attachment_5" />
    </spatial>
    <spatial name="cable_6" class="cable" springlength="-1">
      <site site="anchor_6" />
      <site site="attachment_6" />
    </spatial>
    <spatial name="cable_7" class="cable" springlength="-1">
      <site site="anchor_7" />
      <site site="attachment_7" />
    </spatial>
    <spatial name="cable_8" class="cable" springlength="-1">
      <site site="anchor_8" />
      <site site="attachment_8" />
    </spatial>
  </tendon>
  <actuator>
    <general name="cable_1" tendon="cable_1" ctrlrange="0 200" ctrllimited="true" gear="-1" />
    <general name="cable_2" tendon="cable_2" ctrlrange="0 200" ctrllimited="true" gear="-1" />
    <general name="cable_3" tendon="cable_3" ctrlrange="0 200" ctrllimited="true" gear="-1" />
    <general name="cable_4" tendon="cable_4" ctrlrange="0 200" ctrllimited="true" gear="-1" />
    <general name="cable_5" tendon="cable_5" ctrlrange="0 200" ctrllimited="true" gear="-1" />
    <general name="cable_6" tendon="cable_6" ctrlrange="0 200" ctrllimited="true" gear="-1" />
    <general name="cable_7" tendon="cable_7" ctrlrange="0 200" ctrllimited="true" gear="-1" />
    <general name="cable_8" tendon="cable_8" ctrlrange="0 200" ctrllimited="true" gear="-1" />
  </actuator>
  <custom>
    <numeric name="cablesim_tension_min" size="8" data="0 0 0 0 0 0 0 0" />
    <numeric name="cablesim_tension_max" size="8" data="200 200 200 200 200 200 200 200" />
    <text name="cablesim_drive" data="force" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="0 0 3 1 0 0 0" ctrl="135.95681855719232 135.95681855719232 135.95681855719232 135.95681855719232 47.911044461860484 47.911044461860484 47.911044461860484 47.911044461860484" />
  </keyframe>
</mujoco>
