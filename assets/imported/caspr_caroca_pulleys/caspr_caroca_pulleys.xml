<!-- caspr_caroca_pulleys: built by `cablesim robot build` from robots/imported/caspr_caroca_pulleys.toml; see README.md. -->
<mujoco model="caspr_caroca_pulleys">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.025272" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.075816 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.037908 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.018954 2.85" pos="-1.659 0 3.221" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.018954 0.218496" pos="-1.5045 -3.0045 3.221" quat="0.707107 -0.5 -0.5 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.018954 0.218496" pos="-1.5045 3.0045 3.221" quat="0.707107 0.5 -0.5 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.018954 1.35" pos="0 -3.159 3.221" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.018954 1.3545" pos="0.0045 3.159 3.221" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.018954 0.218496" pos="1.5045 -3.0045 3.221" quat="0.707107 0.5 -0.5 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.018954 0.215338" pos="1.509 3.0045 3.221" quat="0.707107 -0.507334 -0.492557 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.018954 2.85" pos="1.659 0 3.221" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.018954 1.6105" pos="-1.659 -2.85 1.6105" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.018954 1.6105" pos="-1.659 2.85 1.6105" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.018954 1.6105" pos="-1.35 -3.159 1.6105" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.018954 1.6105" pos="-1.35 3.159 1.6105" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_13" class="visual" size="0.018954 1.6105" pos="1.35 -3.159 1.6105" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_14" class="visual" size="0.018954 1.6105" pos="1.359 3.159 1.6105" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_15" class="visual" size="0.018954 1.6105" pos="1.659 -2.85 1.6105" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_16" class="visual" size="0.018954 1.6105" pos="1.659 2.85 1.6105" quat="0 1 0 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="1.659 -2.85 3.221" />
    <site name="pulley_entry_1" size="0.001" pos="1.659 -2.85 3.121" />
    <site name="anchor_2" class="anchor" pos="1.35 -3.159 3.221" />
    <site name="pulley_entry_2" size="0.001" pos="1.35 -3.159 3.121" />
    <site name="anchor_3" class="anchor" pos="-1.35 -3.159 3.221" />
    <site name="pulley_entry_3" size="0.001" pos="-1.35 -3.159 3.121" />
    <site name="anchor_4" class="anchor" pos="-1.659 -2.85 3.221" />
    <site name="pulley_entry_4" size="0.001" pos="-1.659 -2.85 3.121" />
    <site name="anchor_5" class="anchor" pos="-1.659 2.85 3.221" />
    <site name="pulley_entry_5" size="0.001" pos="-1.659 2.85 3.121" />
    <site name="anchor_6" class="anchor" pos="-1.35 3.159 3.221" />
    <site name="pulley_entry_6" size="0.001" pos="-1.35 3.159 3.121" />
    <site name="anchor_7" class="anchor" pos="1.359 3.159 3.221" />
    <site name="pulley_entry_7" size="0.001" pos="1.359 3.159 3.121" />
    <site name="anchor_8" class="anchor" pos="1.659 2.85 3.221" />
    <site name="pulley_entry_8" size="0.001" pos="1.659 2.85 3.121" />
    <body name="swivel_1" pos="1.659 -2.85 3.221" mocap="true">
      <geom name="pulley_1" class="visual" size="0.045 0.00675" pos="0.045 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_1" size="0.001" pos="0.045 0 0.09" />
    </body>
    <body name="swivel_2" pos="1.35 -3.159 3.221" mocap="true">
      <geom name="pulley_2" class="visual" size="0.045 0.00675" pos="0.045 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_2" size="0.001" pos="0.045 0 0.09" />
    </body>
    <body name="swivel_3" pos="-1.35 -3.159 3.221" mocap="true">
      <geom name="pulley_3" class="visual" size="0.045 0.00675" pos="0.045 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_3" size="0.001" pos="0.045 0 0.09" />
    </body>
    <body name="swivel_4" pos="-1.659 -2.85 3.221" mocap="true">
      <geom name="pulley_4" class="visual" size="0.045 0.00675" pos="0.045 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_4" size="0.001" pos="0.045 0 0.09" />
    </body>
    <body name="swivel_5" pos="-1.659 2.85 3.221" mocap="true">
      <geom name="pulley_5" class="visual" size="0.045 0.00675" pos="0.045 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_5" size="0.001" pos="0.045 0 0.09" />
    </body>
    <body name="swivel_6" pos="-1.35 3.159 3.221" mocap="true">
      <geom name="pulley_6" class="visual" size="0.045 0.00675" pos="0.045 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_6" size="0.001" pos="0.045 0 0.09" />
    </body>
    <body name="swivel_7" pos="1.359 3.159 3.221" mocap="true">
      <geom name="pulley_7" class="visual" size="0.045 0.00675" pos="0.045 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_7" size="0.001" pos="0.045 0 0.09" />
    </body>
    <body name="swivel_8" pos="1.659 2.85 3.221" mocap="true">
      <geom name="pulley_8" class="visual" size="0.045 0.00675" pos="0.045 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_8" size="0.001" pos="0.045 0 0.09" />
    </body>
    <body name="platform">
      <inertial pos="0 0 0" mass="150" diaginertia="6.5 20 22.5" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="0.16 0.21 0.105" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.025272" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="0.16 0.14 0.105" />
      <site name="attachment_2" class="attachment" pos="-0.13 -0.21 -0.105" />
      <site name="attachment_3" class="attachment" pos="0.13 -0.21 0.105" />
      <site name="attachment_4" class="attachment" pos="-0.16 0.14 -0.105" />
      <site name="attachment_5" class="attachment" pos="-0.16 -0.14 0.105" />
      <site name="attachment_6" class="attachment" pos="0.13 0.21 -0.105" />
      <site name="attachment_7" class="attachment" pos="-0.13 0.21 0.105" />
      <site name="attachment_8" class="attachment" pos="0.16 -0.14 -0.105" />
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
    <numeric name="cablesim_tension_min" size="8" data="0 0 0 0 0 0 0 0" />
    <numeric name="cablesim_tension_max" size="8" data="1000 1000 1000 1000 1000 1000 1000 1000" />
    <text name="cablesim_drive" data="force" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="0 0 1 1 0 0 0" mquat="0.5252760828201003 0 0 0.8509318637923785 0.5250968408667208 0 0 0.8510424829065759 0.851042482906576 0 0 0.5250968408667208 0.8509318637923786 0 0 0.5252760828201003 0.8509318637923786 0 0 -0.5252760828201003 0.851042482906576 0 0 -0.5250968408667208 0.5240603598410906 0 0 -0.8516811253299128 0.5252760828201003 0 0 -0.8509318637923785" ctrl="318.28798596037853 326.5316655282083 317.01772423722093 328.33603385706317 318.7450591371061 327.0497964557093 316.4443881826108 328.21044803392294" />
  </keyframe>
</mujoco>
