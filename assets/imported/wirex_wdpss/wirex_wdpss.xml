<!-- wirex_wdpss: built by `cablesim robot build` from robots/imported/wirex_wdpss.toml; see README.md. -->
<mujoco model="wirex_wdpss">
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
    <site name="pulley_entry_1" size="0.001" pos="-4 3 4.9" />
    <site name="anchor_2" class="anchor" pos="4 3 5" />
    <site name="pulley_entry_2" size="0.001" pos="4 3 4.9" />
    <site name="anchor_3" class="anchor" pos="4 -3 5" />
    <site name="pulley_entry_3" size="0.001" pos="4 -3 4.9" />
    <site name="anchor_4" class="anchor" pos="-4 -3 5" />
    <site name="pulley_entry_4" size="0.001" pos="-4 -3 4.9" />
    <site name="anchor_5" class="anchor" pos="-4 3 1" />
    <site name="pulley_entry_5" size="0.001" pos="-4 3 0.9" />
    <site name="anchor_6" class="anchor" pos="4 3 1" />
    <site name="pulley_entry_6" size="0.001" pos="4 3 0.9" />
    <site name="anchor_7" class="anchor" pos="4 -3 1" />
    <site name="pulley_entry_7" size="0.001" pos="4 -3 0.9" />
    <site name="anchor_8" class="anchor" pos="-4 -3 1" />
    <site name="pulley_entry_8" size="0.001" pos="-4 -3 0.9" />
    <body name="swivel_1" pos="-4 3 5" mocap="true">
      <geom name="pulley_1" class="visual" size="0.025 0.00375" pos="0.025 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_1" size="0.001" pos="0.025 0 0.05" />
    </body>
    <body name="swivel_2" pos="4 3 5" mocap="true">
      <geom name="pulley_2" class="visual" size="0.025 0.00375" pos="0.025 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_2" size="0.001" pos="0.025 0 0.05" />
    </body>
    <body name="swivel_3" pos="4 -3 5" mocap="true">
      <geom name="pulley_3" class="visual" size="0.025 0.00375" pos="0.025 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_3" size="0.001" pos="0.025 0 0.05" />
    </body>
    <body name="swivel_4" pos="-4 -3 5" mocap="true">
      <geom name="pulley_4" class="visual" size="0.025 0.00375" pos="0.025 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_4" size="0.001" pos="0.025 0 0.05" />
    </body>
    <body name="swivel_5" pos="-4 3 1" mocap="true">
      <geom name="pulley_5" class="visual" size="0.025 0.00375" pos="0.025 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_5" size="0.001" pos="0.025 0 0.05" />
    </body>
    <body name="swivel_6" pos="4 3 1" mocap="true">
      <geom name="pulley_6" class="visual" size="0.025 0.00375" pos="0.025 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_6" size="0.001" pos="0.025 0 0.05" />
    </body>
    <body name="swivel_7" pos="4 -3 1" mocap="true">
      <geom name="pulley_7" class="visual" size="0.025 0.00375" pos="0.025 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_7" size="0.001" pos="0.025 0 0.05" />
    </body>
    <body name="swivel_8" pos="-4 -3 1" mocap="true">
      <geom name="pulley_8" class="visual" size="0.025 0.00375" pos="0.025 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_8" size="0.001" pos="0.025 0 0.05" />
    </body>
    <body name="platform">
      <inertial pos="0 0 0" mass="25" diaginertia="14 14 14" />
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
      <site site="pulley_entry_1" />
      <geom geom="pulley_1" sidesite="pulley_side_1" />
      <site site="attachment_1" />
    </spatial>
    <spatial name="cable_2" class="cable" springlength="-1">
      <site site="pulley_entry_2" />
      <geom geom="pulley_2" sidesite="pulley_side_2" />
      <site site="attachment_2" />
    </spatial>
    <spatial name="cable_3" class="cable" springlength="-1">
      <site site="pulley_entry_3" />
      <geom geom="pulley_3" sidesite="pulley_side_3" />
      <site site="attachment_3" />
    </spatial>
    <spatial name="cable_4" class="cable" springlength="-1">
      <site site="pulley_entry_4" />
      <geom geom="pulley_4" sidesite="pulley_side_4" />
      <site site="attachment_4" />
    </spatial>
    <spatial name="cable_5" class="cable" springlength="-1">
      <site site="pulley_entry_5" />
      <geom geom="pulley_5" sidesite="pulley_side_5" />
      <site site="attachment_5" />
    </spatial>
    <spatial name="cable_6" class="cable" springlength="-1">
      <site site="pulley_entry_6" />
      <geom geom="pulley_6" sidesite="pulley_side_6" />
      <site site="attachment_6" />
    </spatial>
    <spatial name="cable_7" class="cable" springlength="-1">
      <site site="pulley_entry_7" />
      <geom geom="pulley_7" sidesite="pulley_side_7" />
      <site site="attachment_7" />
    </spatial>
    <spatial name="cable_8" class="cable" springlength="-1">
      <site site="pulley_entry_8" />
      <geom geom="pulley_8" sidesite="pulley_side_8" />
      <site site="attachment_8" />
    </spatial>
  </tendon>
  <actuator>
    <general name="cable_1" tendon="cable_1" ctrlrange="0 1000" ctrllimited="true" gear="-1" />
    <general name="cable_2" tendon="cable_2" ctrlrange="0 1000" ctrllimited="true" gear="-1" />
    <general name="cable_3" tendon="cable_3" ctrlrange="0 1000" ctrllimited="true" gear="-1" />
    <general name="cable_4" tendon="cable_4" ctrlrange="0 1000" ctrllimited="true" gear="-1" />
    <general name="cable_5" tendon="cable_5" ctrlrange="0 1000" ctrllimited="true" gear="-1" />
    <general name="cable_6" tendon="cable_6" ctrlrange="0 1000" ctrllimited="true" gear="-1" />
    <general name="cable_7" tendon="cable_7" ctrlrange="0 1000" ctrllimited="true" gear="-1" />
    <general name="cable_8" tendon="cable_8" ctrlrange="0 1000" ctrllimited="true" gear="-1" />
  </actuator>
  <custom>
    <numeric name="cablesim_tension_min" size="8" data="40 40 40 40 40 40 40 40" />
    <numeric name="cablesim_tension_max" size="8" data="1000 1000 1000 1000 1000 1000 1000 1000" />
    <text name="cablesim_drive" data="force" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="0 0 3 1 0 0 0" mquat="0.9377784147133716 0 0 -0.34723427955441766 -0.3472342795544177 0 0 0.9377784147133716 0.3472342795544177 0 0 0.9377784147133716 0.9377784147133716 0 0 0.34723427955441766 0.9343824969688639 0 0 -0.3562714545935881 -0.3562714545935881 0 0 0.9343824969688639 0.3562714545935881 0 0 0.9343824969688639 0.9343824969688639 0 0 0.3562714545935881" ctrl="646.4442583135886 646.4442583135886 646.4442583135886 646.4442583135886 340.7546438539783 340.7546438539783 340.7546438539783 340.7546438539783" />
  </keyframe>
</mujoco>
