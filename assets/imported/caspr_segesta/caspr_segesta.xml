<!-- caspr_segesta: built by `cablesim robot build` from robots/imported/caspr_segesta.toml; see README.md. -->
<mujoco model="caspr_segesta">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.00592" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.01776 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.00888 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.00444 0.845313" pos="-0.74 0 0.5035" quat="0.893207 0.449646 0 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.00444 0.679" pos="-0.74 0 1.007" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.00444 0.455126" pos="-0.737 -0.66075 0.55225" quat="0.999793 0.0200535 -0.00329647 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.00444 0.895049" pos="0 -0.679 0.5035" quat="0.883895 0 -0.467686 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.00444 0.74" pos="0 -0.679 1.007" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.00444 0.5035" pos="-0.74 0.679 0.5035" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.00444 0.662553" pos="-0.737 0.01825 0.04875" quat="0.680596 -0.732652 -0.00332645 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.00444 0.738836" pos="-0.003 0.66075 0.04875" quat="0.683381 -0.0180727 -0.729839 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.00444 1.00431" quat="0.707107 -0.478064 -0.521013 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.00444 0.895049" pos="0 0.679 0.5035" quat="0.467686 0 -0.883895 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.00444 0.74" pos="0 0.679 1.007" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.00444 0.738836" pos="0.003 -0.66075 0.04875" quat="0.730062 -0.0169171 -0.683171 0" type="capsule" />
    <geom name="frame_edge_13" class="visual" size="0.00444 0.662553" pos="0.737 -0.01825 0.04875" quat="0.732659 -0.680589 -0.00309007 0" type="capsule" />
    <geom name="frame_edge_14" class="visual" size="0.00444 0.455126" pos="0.737 0.66075 0.55225" quat="0.0203227 0.986553 -0.162173 0" type="capsule" />
    <geom name="frame_edge_15" class="visual" size="0.00444 0.5035" pos="0.74 -0.679 0.5035" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_16" class="visual" size="0.00444 0.845313" pos="0.74 0 0.5035" quat="0.449646 0.893207 0 0" type="capsule" />
    <geom name="frame_edge_17" class="visual" size="0.00444 0.679" pos="0.74 0 1.007" quat="0.707107 0.707107 0 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="0.74 -0.679 0" />
    <site name="anchor_2" class="anchor" pos="-0.734 -0.6425 0.0975" />
    <site name="anchor_3" class="anchor" pos="0.74 -0.679 1.007" />
    <site name="anchor_4" class="anchor" pos="-0.74 -0.679 1.007" />
    <site name="anchor_5" class="anchor" pos="0.734 0.6425 0.0975" />
    <site name="anchor_6" class="anchor" pos="-0.74 0.679 0" />
    <site name="anchor_7" class="anchor" pos="0.74 0.679 1.007" />
    <site name="anchor_8" class="anchor" pos="-0.74 0.679 1.007" />
    <site name="anchor_9" class="anchor" pos="-0.009 -0.632 0.811" />
    <site name="anchor_10" class="anchor" pos="0.009 0.632 0.811" />
    <body name="platform">
      <inertial pos="0 0 0" mass="0.125" diaginertia="0.0003 0.0003 0.0003" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="0.04 0.045 0.03675" pos="0 0 0.00175" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.00592" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="0.04 0 0.035" />
      <site name="attachment_2" class="attachment" pos="-0.04 0 0.035" />
      <site name="attachment_3" class="attachment" pos="0.0375 -0.0375 -0.035" />
      <site name="attachment_4" class="attachment" pos="-0.0375 -0.0375 -0.035" />
      <site name="attachment_5" class="attachment" pos="0.04 0 0.035" />
      <site name="attachment_6" class="attachment" pos="-0.04 0 0.035" />
      <site name="attachment_7" class="attachment" pos="0.0375 0.0375 -0.035" />
      <site name="attachment_8" class="attachment" pos="-0.0375 0.0375 -0.035" />
      <site name="attachment_9" class="attachment" pos="0 -0.045 0.0385" />
      <site name="attachment_10" class="attachment" pos="0 0.045 0.0385" />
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
    <spatial name="cable_9" class="cable" springlength="-1">
      <site site="anchor_9" />
      <site site="attachment_9" />
    </spatial>
    <spatial name="cable_10" class="cable" springlength="-1">
      <site site="anchor_10" />
      <site site="attachment_10" />
    </spatial>
  </tendon>
  <actuator>
    <general name="cable_1" tendon="cable_1" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_2" tendon="cable_2" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_3" tendon="cable_3" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_4" tendon="cable_4" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_5" tendon="cable_5" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_6" tendon="cable_6" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_7" tendon="cable_7" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_8" tendon="cable_8" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_9" tendon="cable_9" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_10" tendon="cable_10" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
  </actuator>
  <custom>
    <numeric name="cablesim_tension_min" size="10" data="0 0 0 0 0 0 0 0 0 0" />
    <numeric name="cablesim_tension_max" size="10" data="5000 5000 5000 5000 5000 5000 5000 5000 5000 5000" />
    <text name="cablesim_drive" data="force" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="0 0 0.5 1 0 0 0" ctrl="3025.4072614379497 3045.2942980913654 1915.8153664015879 1907.9396553501056 3045.2942980913654 3025.4072614379497 1907.9396553501056 1915.8153664015879 1998.61493051342 1998.61493051342" />
  </keyframe>
</mujoco>
