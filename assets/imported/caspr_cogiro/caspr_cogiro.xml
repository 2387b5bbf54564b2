<!-- caspr_cogiro: built by `cablesim robot build` from robots/imported/caspr_cogiro.toml; see README.md. -->
<mujoco model="caspr_cogiro">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.0599208" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.179762 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.0898812 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.0449406 5.17231" pos="-7.42525 0.0218 5.39875" quat="0.707185 0.707013 -0.00466813 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.0449406 0.20073" pos="-7.31845 -5.29325 5.3955" quat="0.714815 -0.497789 -0.491168 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.0449406 5.31585" pos="-7.281 0.16245 5.40465" quat="0.706791 0.707024 -0.0237411 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.0449406 7.31262" pos="-0.1493 -5.3423 5.3986" quat="0.70717 -0.0185545 -0.7068 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.0449406 9.07155" pos="0.0307 -0.03265 5.40995" quat="0.706715 0.399138 -0.58416 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.0449406 5.31612" pos="-7.2843 -0.12105 5.39435" quat="0.707323 -0.706748 -0.0142013 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.0449406 0.201557" pos="-7.24685 5.33465 5.4035" quat="0.696681 0.500815 -0.513634 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.0449406 7.31602" pos="-0.07565 5.28495 5.40345" quat="0.706824 0.008794 -0.707335 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.0449406 9.07333" pos="0.0275 -0.02995 5.3925" quat="0.707305 -0.407001 -0.577987 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.0449406 7.16932" pos="-0.00835 -5.48515 5.3942" quat="0.706954 -0.00483883 -0.707243 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.0449406 7.31237" pos="0.1343 -5.345 5.38925" quat="0.707196 0.00880827 -0.706962 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.0449406 7.17137" pos="0.0686 5.4256 5.40935" quat="0.707109 -0.00490047 -0.707087 0" type="capsule" />
    <geom name="frame_edge_13" class="visual" size="0.0449406 7.3143" pos="0.2091 5.2802 5.4147" quat="0.706851 -0.018868 -0.707111 0" type="capsule" />
    <geom name="frame_edge_14" class="visual" size="0.0449406 0.200039" pos="7.30345 -5.39405 5.39235" quat="0.715802 0.489391 -0.498121 0" type="capsule" />
    <geom name="frame_edge_15" class="visual" size="0.0449406 5.31271" pos="7.3408 -0.22455 5.40865" quat="0.706351 0.707455 -0.0239831 0" type="capsule" />
    <geom name="frame_edge_16" class="visual" size="0.0449406 5.31591" pos="7.34295 0.061 5.39835" quat="0.707835 -0.706245 -0.0137066 0" type="capsule" />
    <geom name="frame_edge_17" class="visual" size="0.0449406 0.202262" pos="7.3803 5.2305 5.41465" quat="0.697692 -0.515176 -0.497814 0" type="capsule" />
    <geom name="frame_edge_18" class="visual" size="0.0449406 5.16966" pos="7.48345 -0.0844 5.4037" quat="0.705991 0.708202 -0.00511681 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="-7.1775 -5.4361 5.3911" />
    <site name="anchor_2" class="anchor" pos="-7.4594 -5.1504 5.3999" />
    <site name="anchor_3" class="anchor" pos="-7.3911 5.194 5.3976" />
    <site name="anchor_4" class="anchor" pos="-7.1026 5.4753 5.4094" />
    <site name="anchor_5" class="anchor" pos="7.2398 5.3759 5.4093" />
    <site name="anchor_6" class="anchor" pos="7.5208 5.0851 5.42" />
    <site name="anchor_7" class="anchor" pos="7.4461 -5.2539 5.3874" />
    <site name="anchor_8" class="anchor" pos="7.1608 -5.5342 5.3973" />
    <body name="platform">
      <inertial pos="-0.034 -0.013 0.264" quat="0.5888085560005931 -0.18814994669255028 -0.7725947232130652 -0.14491885868793652" mass="91.058" diaginertia="24.51087641184676 35.7423262066901 37.76579738146315" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="0.50645 0.4928 0.50015" pos="-0.00325 0 0.49945" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.0599208" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="0.5032 -0.4928 0" />
      <site name="attachment_2" class="attachment" pos="-0.5097 0.3508 0.9976" />
      <site name="attachment_3" class="attachment" pos="-0.5032 -0.27 0" />
      <site name="attachment_4" class="attachment" pos="0.496 0.3561 0.9996" />
      <site name="attachment_5" class="attachment" pos="-0.5032 0.4928 0" />
      <site name="attachment_6" class="attachment" pos="0.4998 -0.3404 0.9991" />
      <site name="attachment_7" class="attachment" pos="0.5021 0.275 -0.0007" />
      <site name="attachment_8" class="attachment" pos="-0.5045 -0.3463 0.9976" />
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
    <general name="cable_1" tendon="cable_1" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_2" tendon="cable_2" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_3" tendon="cable_3" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_4" tendon="cable_4" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_5" tendon="cable_5" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_6" tendon="cable_6" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_7" tendon="cable_7" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
    <general name="cable_8" tendon="cable_8" ctrlrange="0 5000" ctrllimited="true" gear="-1" />
  </actuator>
  <custom>
    <numeric name="cablesim_tension_min" size="8" data="100 100 100 100 100 100 100 100" />
    <numeric name="cablesim_tension_max" size="8" data="5000 5000 5000 5000 5000 5000 5000 5000" />
    <text name="cablesim_drive" data="force" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="0 0 2 1 0 0 0" ctrl="451.67698760070925 326.0957439074791 288.2168264716247 408.0588520774372 428.18705629003534 351.21621159822325 268.02775232703425 420.8155700926741" />
  </keyframe>
</mujoco>
