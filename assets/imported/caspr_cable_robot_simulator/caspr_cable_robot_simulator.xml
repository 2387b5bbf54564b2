<!-- caspr_cable_robot_simulator: built by `cablesim robot build` from robots/imported/caspr_cable_robot_simulator.toml; see README.md. -->
<mujoco model="caspr_cable_robot_simulator">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.0576" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.1728 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.0864 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.0432 3.65" pos="0.42 0.5 4.35" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.0432 7.20268" pos="0.61 7.7 0.65" quat="0.709557 0.704403 -0.0185884 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.0432 5.39579" pos="5.81 0.5 0.95" quat="0.690532 0 -0.723302 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.0432 7.20268" pos="0.61 7.7 7.95" quat="0.709557 0.704403 -0.0185884 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.0432 6.37276" pos="5.81 0.5 4.6" quat="0.875649 0 -0.482949 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.0432 5.39046" pos="5.81 0.55 7.95" quat="0.710379 0.00652866 -0.703789 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.0432 8.90498" pos="5.86 7.55 7.95" quat="0.709089 0.558246 -0.43076 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.0432 3.65" pos="0.8 14.9 4.25" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.0432 8.88651" pos="6 7.7 0.9" quat="0.695069 -0.582832 -0.420935 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.0432 5.2607" pos="6.05 14.75 0.9" quat="0.686649 -0.0207626 -0.726693 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.0432 5.25214" pos="6.05 14.75 7.9" quat="0.707107 -0.0201948 -0.706818 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.0432 3.35037" pos="11.2 0.55 4.55" quat="0.00746206 0.999972 0 0" type="capsule" />
    <geom name="frame_edge_13" class="visual" size="0.0432 7.05018" pos="11.25 7.55 1.2" quat="0.707107 0.707089 -0.00501482 0" type="capsule" />
    <geom name="frame_edge_14" class="visual" size="0.0432 7.80561" pos="11.25 7.55 4.55" quat="0.534238 0.845313 -0.00599512 0" type="capsule" />
    <geom name="frame_edge_15" class="visual" size="0.0432 7.00018" pos="11.25 7.6 7.9" quat="0.707107 0.707089 -0.00505063 0" type="capsule" />
    <geom name="frame_edge_16" class="visual" size="0.0432 3.35" pos="11.3 14.6 4.55" quat="0 1 0 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="0.8 14.9 7.9" />
    <site name="anchor_2" class="anchor" pos="0.8 14.9 0.6" />
    <site name="anchor_3" class="anchor" pos="11.3 14.6 7.9" />
    <site name="anchor_4" class="anchor" pos="11.3 14.6 1.2" />
    <site name="anchor_5" class="anchor" pos="11.2 0.6 7.9" />
    <site name="anchor_6" class="anchor" pos="11.2 0.5 1.2" />
    <site name="anchor_7" class="anchor" pos="0.42 0.5 8" />
    <site name="anchor_8" class="anchor" pos="0.42 0.5 0.7" />
    <body name="platform">
      <inertial pos="0 0 0" mass="100" diaginertia="10 10 10" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="1.45 1.25 0.7" pos="0.05 -0.05 0" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.057600000000000005" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="-1.4 0.5 -0.7" />
      <site name="attachment_2" class="attachment" pos="-0.8 1.2 0.7" />
      <site name="attachment_3" class="attachment" pos="1.5 0.4 -0.7" />
      <site name="attachment_4" class="attachment" pos="1 1.1 0.7" />
      <site name="attachment_5" class="attachment" pos="0.8 -1.3 -0.7" />
      <site name="attachment_6" class="attachment" pos="1.4 -0.6 0.7" />
      <site name="attachment_7" class="attachment" pos="-0.9 -1.2 -0.7" />
      <site name="attachment_8" class="attachment" pos="-1.4 -0.4 0.7" />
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
    <general name="cable_1" tendon="cable_1" ctrlrange="0 14000" ctrllimited="true" gear="-1" />
    <general name="cable_2" tendon="cable_2" ctrlrange="0 14000" ctrllimited="true" gear="-1" />
    <general name="cable_3" tendon="cable_3" ctrlrange="0 14000" ctrllimited="true" gear="-1" />
    <general name="cable_4" tendon="cable_4" ctrlrange="0 14000" ctrllimited="true" gear="-1" />
    <general name="cable_5" tendon="cable_5" ctrlrange="0 14000" ctrllimited="true" gear="-1" />
    <general name="cable_6" tendon="cable_6" ctrlrange="0 14000" ctrllimited="true" gear="-1" />
    <general name="cable_7" tendon="cable_7" ctrlrange="0 14000" ctrllimited="true" gear="-1" />
    <general name="cable_8" tendon="cable_8" ctrlrange="0 14000" ctrllimited="true" gear="-1" />
  </actuator>
  <custom>
    <numeric name="cablesim_tension_min" size="8" data="1000 1000 1000 1000 1000 1000 1000 1000" />
    <numeric name="cablesim_tension_max" size="8" data="14000 14000 14000 14000 14000 14000 14000 14000" />
    <text name="cablesim_drive" data="force" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="5.9 7.5 4.3 1 0 0 0" ctrl="9370.29305110118 6840.519624496043 7418.707740081438 4472.224458168193 6901.617512259299 9203.722737291304 5278.8290643275395 7697.259813261362" />
  </keyframe>
</mujoco>
