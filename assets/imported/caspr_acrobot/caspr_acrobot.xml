<!-- caspr_acrobot: built by `cablesim robot build` from robots/imported/caspr_acrobot.toml; see README.md. -->
<mujoco model="caspr_acrobot">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.00422" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.01266 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.00633 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.003165 0.47" pos="0.045 0.57 1.165" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.003165 0.0390512" pos="0.07 0.07 1.165" quat="0.707107 -0.543214 -0.452679 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.003165 0.0371652" pos="0.07 1.0675 1.165" quat="0.707107 0.523217 -0.475651 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.003165 0.470007" pos="0.565 0.0425 1.165" quat="0.707107 0.00376115 -0.707097 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.003165 0.47" pos="0.565 1.095 1.165" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.003165 0.0371652" pos="1.0625 0.07 1.165" quat="0.707107 0.475651 -0.523217 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.003165 0.0371652" pos="1.06 1.0675 1.165" quat="0.707107 -0.523217 -0.475651 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.003165 0.472507" pos="1.0875 0.5675 1.165" quat="0.707107 -0.707097 -0.00374125 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.003165 0.5825" pos="0.045 0.1 0.5825" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.003165 0.5825" pos="0.045 1.04 0.5825" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.003165 0.5825" pos="0.095 0.04 0.5825" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.003165 0.5825" pos="0.095 1.095 0.5825" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_13" class="visual" size="0.003165 0.5825" pos="1.035 0.045 0.5825" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_14" class="visual" size="0.003165 0.5825" pos="1.035 1.095 0.5825" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_15" class="visual" size="0.003165 0.5825" pos="1.085 1.04 0.5825" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_16" class="visual" size="0.003165 0.5825" pos="1.09 0.095 0.5825" quat="0 1 0 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="0.095 0.04 1.165" />
    <site name="anchor_2" class="anchor" pos="0.045 0.1 1.165" />
    <site name="anchor_3" class="anchor" pos="0.045 1.04 1.165" />
    <site name="anchor_4" class="anchor" pos="0.095 1.095 1.165" />
    <site name="anchor_5" class="anchor" pos="1.035 1.095 1.165" />
    <site name="anchor_6" class="anchor" pos="1.085 1.04 1.165" />
    <site name="anchor_7" class="anchor" pos="1.09 0.095 1.165" />
    <site name="anchor_8" class="anchor" pos="1.035 0.045 1.165" />
    <body name="platform">
      <inertial pos="0.1645 0.177 0.149" mass="1" diaginertia="1 1 1" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="0.1645 0.177 0.0635" pos="0.1645 0.177 0.0745" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.00422" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="0.306 0 0.137" />
      <site name="attachment_2" class="attachment" pos="0 0.327 0.013" />
      <site name="attachment_3" class="attachment" pos="0 0.025 0.137" />
      <site name="attachment_4" class="attachment" pos="0.302 0.354 0.011" />
      <site name="attachment_5" class="attachment" pos="0.013 0.354 0.138" />
      <site name="attachment_6" class="attachment" pos="0.329 0.025 0.012" />
      <site name="attachment_7" class="attachment" pos="0.328 0.332 0.137" />
      <site name="attachment_8" class="attachment" pos="0.028 0 0.012" />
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
    <general name="cable_1" tendon="cable_1" ctrlrange="0 80" ctrllimited="true" gear="-1" />
    <general name="cable_2" tendon="cable_2" ctrlrange="0 80" ctrllimited="true" gear="-1" />
    <general name="cable_3" tendon="cable_3" ctrlrange="0 80" ctrllimited="true" gear="-1" />
    <general name="cable_4" tendon="cable_4" ctrlrange="0 80" ctrllimited="true" gear="-1" />
    <general name="cable_5" tendon="cable_5" ctrlrange="0 80" ctrllimited="true" gear="-1" />
    <general name="cable_6" tendon="cable_6" ctrlrange="0 80" ctrllimited="true" gear="-1" />
    <general name="cable_7" tendon="cable_7" ctrlrange="0 80" ctrllimited="true" gear="-1" />
    <general name="cable_8" tendon="cable_8" ctrlrange="0 80" ctrllimited="true" gear="-1" />
  </actuator>
  <custom>
    <numeric name="cablesim_tension_min" size="8" data="0 0 0 0 0 0 0 0" />
    <numeric name="cablesim_tension_max" size="8" data="80 80 80 80 80 80 80 80" />
    <text name="cablesim_drive" data="force" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="0.5 0.5 0.5 1 0 0 0" ctrl="0.911448733354014 1.564984277868497 2.0949175120682852 1.8561058976340519 2.06118338893625 2.7788823794731883 2.1124116223796108 1.7653232218246515" />
  </keyframe>
</mujoco>
