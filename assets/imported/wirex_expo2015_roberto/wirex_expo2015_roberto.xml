<!-- wirex_expo2015_roberto: built by `cablesim robot build` from robots/imported/wirex_expo2015_roberto.toml; see README.md. -->
<mujoco model="wirex_expo2015_roberto">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.0551309" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.165393 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.0826964 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.0413482 0.499333" pos="-2.29582 -6.93134 6.56166" quat="0.0295648 -0.319623 -0.947083 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.0413482 6.88219" pos="-2.26325 -0.0399755 6.06005" quat="0.707269 0.706917 -0.00621811 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.0413482 2.73374" pos="0.342186 -6.5955 6.57253" quat="0.637844 0.0935939 -0.764458 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.0413482 2.71877" pos="0.373061 -6.57758 6.07732" quat="0.705269 0.0897858 -0.703232 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.0413482 7.02945" pos="0.423373 -0.451485 6.06952" quat="0.706789 0.651165 -0.276466 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.0413482 6.90967" pos="-2.23528 -0.0494125 6.55851" quat="0.732324 0.680949 -0.0032184 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.0413482 6.89088" pos="-2.20438 -0.0501915 7.05493" quat="0.707373 0.70681 -0.00651051 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.0413482 2.65932" pos="0.37015 -6.60494 7.07099" quat="0.705661 0.0894811 -0.702877 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.0413482 7.03749" pos="0.421394 -0.437381 7.06767" quat="0.706727 0.653793 -0.270353 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.0413482 0.497379" pos="-2.17181 6.84117 6.55331" quat="0.0310867 -0.025191 -0.999199 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.0413482 2.73271" pos="0.453965 6.45398 6.56606" quat="0.637839 -0.111291 -0.762086 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.0413482 2.71797" pos="0.483907 6.43044 6.06636" quat="0.705874 -0.107245 -0.700171 0" type="capsule" />
    <geom name="frame_edge_13" class="visual" size="0.0413482 2.6542" pos="0.484864 6.4532 7.06248" quat="0.705407 -0.1034 -0.70122 0" type="capsule" />
    <geom name="frame_edge_14" class="visual" size="0.0413482 0.496495" pos="3.03903 -6.25118 6.58664" quat="0.999353 0.0180612 -0.0311131 0" type="capsule" />
    <geom name="frame_edge_15" class="visual" size="0.0413482 6.16777" pos="3.0594 -0.101545 7.07854" quat="0.707297 0.706892 -0.00587331 0" type="capsule" />
    <geom name="frame_edge_16" class="visual" size="0.0413482 6.16931" pos="3.09027 -0.083622 6.58333" quat="0.678332 0.734752 -0.00243367 0" type="capsule" />
    <geom name="frame_edge_17" class="visual" size="0.0413482 6.12631" pos="3.12021 -0.107163 6.08363" quat="0.707557 0.706633 -0.00580339 0" type="capsule" />
    <geom name="frame_edge_18" class="visual" size="0.0413482 0.501145" pos="3.14058 6.04247 6.57552" quat="0.999277 -0.0235047 -0.0298962 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="3.008153 -6.269103 7.081854" />
    <site name="anchor_2" class="anchor" pos="-2.267854 -6.940775 7.060122" />
    <site name="anchor_3" class="anchor" pos="-2.140914 6.840392 7.049731" />
    <site name="anchor_4" class="anchor" pos="3.110641 6.066013 7.07522" />
    <site name="anchor_5" class="anchor" pos="3.069903 -6.233257 6.091435" />
    <site name="anchor_6" class="anchor" pos="-2.32378 -6.921901 6.063201" />
    <site name="anchor_7" class="anchor" pos="-2.202712 6.84195 6.056895" />
    <site name="anchor_8" class="anchor" pos="3.170527 6.01893 6.07583" />
    <body name="swivel_1" pos="3.008153 -6.269103 7.081854" quat="-0 0.3826834323650898 0.9238795325112867 -0" mocap="true">
      <geom name="pulley_1" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_1" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_1" pos="3.008153 -6.269103 25.09681471772782" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_1" type="slide" armature="0.038175" axis="-0 -0 -1" />
      <site name="spool_1" size="0.1102618" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_2" pos="-2.267854 -6.940775 7.060122" quat="-0 0.7071067811865475 0.7071067811865476 0" mocap="true">
      <geom name="pulley_2" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_2" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_2" pos="-2.267854 -6.940775 25.07508271772782" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_2" type="slide" armature="0.038175" axis="-0 -0 -1" />
      <site name="spool_2" size="0.1102618" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_3" pos="-2.140914 6.840392 7.049731" quat="0 -0.7071067811865475 0.7071067811865476 0" mocap="true">
      <geom name="pulley_3" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_3" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_3" pos="-2.140914 6.840392 25.064691717727822" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_3" type="slide" armature="0.038175" axis="0 0 -1" />
      <site name="spool_3" size="0.1102618" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_4" pos="3.110641 6.066013 7.07522" quat="0 -0.3826834323650898 0.9238795325112867 -0" mocap="true">
      <geom name="pulley_4" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_4" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_4" pos="3.110641 6.066013 25.09018071772782" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_4" type="slide" armature="0.038175" axis="0 -0 -1" />
      <site name="spool_4" size="0.1102618" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_5" pos="3.069903 -6.233257 6.091435" quat="-0 0.3826834323650898 0.9238795325112867 -0" mocap="true">
      <geom name="pulley_5" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_5" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_5" pos="3.069903 -6.233257 24.10639571772782" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_5" type="slide" armature="0.038175" axis="-0 -0 -1" />
      <site name="spool_5" size="0.1102618" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_6" pos="-2.32378 -6.921901 6.063201" quat="-0 0.7071067811865475 0.7071067811865476 0" mocap="true">
      <geom name="pulley_6" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_6" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_6" pos="-2.32378 -6.921901 24.07816171772782" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_6" type="slide" armature="0.038175" axis="-0 -0 -1" />
      <site name="spool_6" size="0.1102618" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_7" pos="-2.202712 6.84195 6.056895" quat="0 -0.7071067811865475 0.7071067811865476 0" mocap="true">
      <geom name="pulley_7" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_7" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_7" pos="-2.202712 6.84195 24.07185571772782" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_7" type="slide" armature="0.038175" axis="0 0 -1" />
      <site name="spool_7" size="0.1102618" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_8" pos="3.170527 6.01893 6.07583" quat="0 -0.3826834323650898 0.9238795325112867 -0" mocap="true">
      <geom name="pulley_8" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_8" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_8" pos="3.170527 6.01893 24.09079071772782" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_8" type="slide" armature="0.038175" axis="0 -0 -1" />
      <site name="spool_8" size="0.1102618" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="platform">
      <inertial pos="0 0 0" mass="130" diaginertia="14 14 14" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="0.678687 0.441274 0.442415" pos="-0.0010385 0.000574 0.704769" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.0551309" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="0.433287 -0.217653 1.147185" />
      <site name="attachment_2" class="attachment" pos="-0.439492 -0.213906 1.142829" />
      <site name="attachment_3" class="attachment" pos="-0.442317 0.231018 1.139009" />
      <site name="attachment_4" class="attachment" pos="0.432211 0.228158 1.144583" />
      <site name="attachment_5" class="attachment" pos="0.67611 -0.4407 0.275" />
      <site name="attachment_6" class="attachment" pos="-0.679726 -0.432593 0.269429" />
      <site name="attachment_7" class="attachment" pos="-0.678445 0.441848 0.262354" />
      <site name="attachment_8" class="attachment" pos="0.677649 0.433423 0.271033" />
    </body>
  </worldbody>
  <tendon>
    <spatial name="cable_1" class="cable" limited="true" range="0 25.036223040511448" solreflimit="0.002" springlength="-1">
      <site site="spool_1" />
      <geom geom="pulley_1" sidesite="pulley_side_1" />
      <site site="attachment_1" />
    </spatial>
    <spatial name="cable_2" class="cable" limited="true" range="0 25.644388518879236" solreflimit="0.002" springlength="-1">
      <site site="spool_2" />
      <geom geom="pulley_2" sidesite="pulley_side_2" />
      <site site="attachment_2" />
    </spatial>
    <spatial name="cable_3" class="cable" limited="true" range="0 25.58812772978051" solreflimit="0.002" springlength="-1">
      <site site="spool_3" />
      <geom geom="pulley_3" sidesite="pulley_side_3" />
      <site site="attachment_3" />
    </spatial>
    <spatial name="cable_4" class="cable" limited="true" range="0 24.969505874889297" solreflimit="0.002" springlength="-1">
      <site site="spool_4" />
      <geom geom="pulley_4" sidesite="pulley_side_4" />
      <site site="attachment_4" />
    </spatial>
    <spatial name="cable_5" class="cable" limited="true" range="0 24.71042938214054" solreflimit="0.002" springlength="-1">
      <site site="spool_5" />
      <geom geom="pulley_5" sidesite="pulley_side_5" />
      <site site="attachment_5" />
    </spatial>
    <spatial name="cable_6" class="cable" limited="true" range="0 25.335411845725183" solreflimit="0.002" springlength="-1">
      <site site="spool_6" />
      <geom geom="pulley_6" sidesite="pulley_side_6" />
      <site site="attachment_6" />
    </spatial>
    <spatial name="cable_7" class="cable" limited="true" range="0 25.31126723220594" solreflimit="0.002" springlength="-1">
      <site site="spool_7" />
      <geom geom="pulley_7" sidesite="pulley_side_7" />
      <site site="attachment_7" />
    </spatial>
    <spatial name="cable_8" class="cable" limited="true" range="0 24.643103390376005" solreflimit="0.002" springlength="-1">
      <site site="spool_8" />
      <geom geom="pulley_8" sidesite="pulley_side_8" />
      <site site="attachment_8" />
    </spatial>
  </tendon>
  <actuator>
    <general name="winch_1" joint="winch_1" gear="-5" />
    <general name="winch_2" joint="winch_2" gear="-5" />
    <general name="winch_3" joint="winch_3" gear="-5" />
    <general name="winch_4" joint="winch_4" gear="-5" />
    <general name="winch_5" joint="winch_5" gear="-5" />
    <general name="winch_6" joint="winch_6" gear="-5" />
    <general name="winch_7" joint="winch_7" gear="-5" />
    <general name="winch_8" joint="winch_8" gear="-5" />
  </actuator>
  <sensor>
    <tendonlimitfrc tendon="cable_1" name="cable_1_tension" />
    <tendonlimitfrc tendon="cable_2" name="cable_2_tension" />
    <tendonlimitfrc tendon="cable_3" name="cable_3_tension" />
    <tendonlimitfrc tendon="cable_4" name="cable_4_tension" />
    <tendonlimitfrc tendon="cable_5" name="cable_5_tension" />
    <tendonlimitfrc tendon="cable_6" name="cable_6_tension" />
    <tendonlimitfrc tendon="cable_7" name="cable_7_tension" />
    <tendonlimitfrc tendon="cable_8" name="cable_8_tension" />
  </sensor>
  <custom>
    <numeric name="cablesim_winch_radius" size="1" data="0.19999999999999998" />
    <numeric name="cablesim_winch_inertia" size="1" data="0.001527" />
    <numeric name="cablesim_winch_damping" size="1" data="0" />
    <numeric name="cablesim_spool_offset" size="1" data="18.01496071772782" />
    <numeric name="cablesim_reference_length" size="8" data="7.021262322783627 7.629427801151415 7.57316701205269 6.954545157161477 6.6954686644127195 7.320451127997364 7.296306514478117 6.628142672648184" />
    <numeric name="cablesim_tension_min" size="8" data="0 0 0 0 0 0 0 0" />
    <numeric name="cablesim_tension_max" size="8" data="720 720 720 720 720 720 720 720" />
    <text name="cablesim_drive" data="slack_pulley" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="-0.001915931148347092 -0.002191396915802822 -0.0022065528583130505 -0.0019918311212631253 -0.0019868122334773925 -0.0022022972476512972 -0.002123000032409326 -0.0020008048875224233 0.423373 -0.049413 3 1 0 0 0" mquat="0 0.5755709380166456 0.8177518543608683 0 0 0.8122609701221524 0.5832941937103607 0 0 0.8073499443950177 -0.5900729338695021 0 0 -0.5667023584752673 0.823922591569481 0 0 0.5811531208262685 0.8137942308433309 0 0 0.807981710395071 0.5892075658603304 0 0 0.8028351228949528 -0.5962011115774996 0 0 -0.5723857440942195 0.8199844876323616 0" ctrl="73.68274621650335 83.86542956923358 84.40100114832293 76.49515563270991 76.42143604843159 84.26778244044087 81.19100990272592 76.85136356715446" />
  </keyframe>
</mujoco>
