<!-- caspr_fast: built by `cablesim robot build` from robots/imported/caspr_fast.toml; see README.md. -->
<mujoco model="caspr_fast">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="2.4" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="7.2 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="3.6 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="1.8 150" pos="-259.808 0 270" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="1.8 150" pos="-129.904 -225 270" quat="0.707107 -0.353553 -0.612372 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="1.8 150" pos="-129.904 225 270" quat="0.707107 0.353553 -0.612372 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="1.8 150" pos="129.904 -225 270" quat="0.707107 0.353553 -0.612372 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="1.8 150" pos="129.904 225 270" quat="0.707107 -0.353553 -0.612372 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="1.8 150" pos="259.808 0 270" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="1.8 135" pos="-259.808 -150 135" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="1.8 135" pos="-259.808 150 135" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="1.8 135" pos="0 -300 135" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="1.8 135" pos="0 300 135" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="1.8 135" pos="259.808 -150 135" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="1.8 135" pos="259.808 150 135" quat="0 1 0 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="259.8076 150 270" />
    <site name="anchor_2" class="anchor" pos="0 300 270" />
    <site name="anchor_3" class="anchor" pos="-259.8076 150 270" />
    <site name="anchor_4" class="anchor" pos="-259.8076 -150 270" />
    <site name="anchor_5" class="anchor" pos="0 -300 270" />
    <site name="anchor_6" class="anchor" pos="259.8076 -150 270" />
    <body name="platform">
      <inertial pos="0 0 0" mass="30091.8" diaginertia="10000 10000 10000" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="6 6 6" pos="-1.625 0 0" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="2.4" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="3.25 5.6292 0" />
      <site name="attachment_2" class="attachment" pos="3.25 5.6292 0" />
      <site name="attachment_3" class="attachment" pos="-6.5 0 0" />
      <site name="attachment_4" class="attachment" pos="-6.5 0 0" />
      <site name="attachment_5" class="attachment" pos="3.25 -5.6292 0" />
      <site name="attachment_6" class="attachment" pos="3.25 -5.6292 0" />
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
  </tendon>
  <actuator>
    <general name="cable_1" tendon="cable_1" ctrlrange="0 1200000" ctrllimited="true" gear="-1" />
    <general name="cable_2" tendon="cable_2" ctrlrange="0 1200000" ctrllimited="true" gear="-1" />
    <general name="cable_3" tendon="cable_3" ctrlrange="0 1200000" ctrllimited="true" gear="-1" />
    <general name="cable_4" tendon="cable_4" ctrlrange="0 1200000" ctrllimited="true" gear="-1" />
    <general name="cable_5" tendon="cable_5" ctrlrange="0 1200000" ctrllimited="true" gear="-1" />
    <general name="cable_6" tendon="cable_6" ctrlrange="0 1200000" ctrllimited="true" gear="-1" />
  </actuator>
  <custom>
    <numeric name="cablesim_tension_min" size="6" data="120000 120000 120000 120000 120000 120000" />
    <numeric name="cablesim_tension_max" size="6" data="1200000 1200000 1200000 1200000 1200000 1200000" />
    <text name="cablesim_drive" data="force" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="0 0 180 1 0 0 0" ctrl="168285.53163024154 168285.53196963714 168285.5406934814 168285.54069348142 168285.53196963714 168285.53163024154" />
  </keyframe>
</mujoco>
