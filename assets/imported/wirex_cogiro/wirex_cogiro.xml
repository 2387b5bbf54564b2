<!-- wirex_cogiro: built by `cablesim robot build` from robots/imported/wirex_cogiro.toml; see README.md. -->
<mujoco model="wirex_cogiro">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.058556" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.175668 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.087834 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.043917 5.1695" pos="-7.3095 0.0665 5.474" quat="0.70697 0.707243 -0.00088927 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.043917 0.0998274" pos="-7.2455 -5.1735 5.467" quat="0.724599 -0.487318 -0.487318 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.043917 5.23858" pos="-7.2385 0.135 5.4785" quat="0.706668 0.707468 -0.0104675 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.043917 7.23899" pos="-0.0775 -5.1865 5.4845" quat="0.706496 -0.00816335 -0.70767 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.043917 5.2404" pos="-7.239 -0.004 5.469" quat="0.707579 -0.706582 -0.00863 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.043917 0.0987598" pos="-7.232 5.3045 5.4805" quat="0.690809 0.502021 -0.520343 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.043917 7.24272" pos="-0.0605 5.292 5.482" quat="0.706814 0.00546955 -0.707378 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.043917 7.16803" pos="-0.007 -5.257 5.4795" quat="0.706243 -0.00128398 -0.707968 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.043917 8.92069" pos="0.0035 0.052 5.475" quat="0.706591 0.420099 -0.569426 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.043917 7.23873" pos="0.0635 -5.1885 5.4755" quat="0.706447 0.00542652 -0.707745 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.043917 8.92179" pos="0 0.0515 5.491" quat="0.706869 -0.421904 -0.567744 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.043917 7.17151" pos="0.0105 5.3605 5.4865" quat="0.707033 -0.00123262 -0.70718 0" type="capsule" />
    <geom name="frame_edge_13" class="visual" size="0.043917 7.24248" pos="0.081 5.2895 5.492" quat="0.706765 -0.00815631 -0.707401 0" type="capsule" />
    <geom name="frame_edge_14" class="visual" size="0.043917 0.0983794" pos="7.2315 -5.2015 5.493" quat="0.721339 0.482633 -0.496725 0" type="capsule" />
    <geom name="frame_edge_15" class="visual" size="0.043917 5.23863" pos="7.242 -0.032 5.498" quat="0.707039 0.70709 -0.0109344 0" type="capsule" />
    <geom name="frame_edge_16" class="visual" size="0.043917 5.24084" pos="7.242 0.1075 5.4885" quat="0.707073 -0.707094 -0.00809573 0" type="capsule" />
    <geom name="frame_edge_17" class="visual" size="0.043917 0.100207" pos="7.2525 5.277 5.4935" quat="0.687428 -0.51535 -0.51172 0" type="capsule" />
    <geom name="frame_edge_18" class="visual" size="0.043917 5.16951" pos="7.3125 0.0365 5.494" quat="0.706765 0.707447 -0.00143693 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="-7.175 -5.244 5.462" />
    <site name="anchor_2" class="anchor" pos="-7.316 -5.103 5.472" />
    <site name="anchor_3" class="anchor" pos="-7.303 5.236 5.476" />
    <site name="anchor_4" class="anchor" pos="-7.161 5.373 5.485" />
    <site name="anchor_5" class="anchor" pos="7.182 5.348 5.488" />
    <site name="anchor_6" class="anchor" pos="7.323 5.206 5.499" />
    <site name="anchor_7" class="anchor" pos="7.302 -5.133 5.489" />
    <site name="anchor_8" class="anchor" pos="7.161 -5.27 5.497" />
    <body name="swivel_1" pos="-7.175 -5.244 5.462" mocap="true">
      <geom name="pulley_1" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_1" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_1" pos="-7.175 -5.244 -16.262290919671944" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_1" type="slide" armature="1.3742999999999999" />
      <site name="spool_1" size="0.117112" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_2" pos="-7.316 -5.103 5.472" mocap="true">
      <geom name="pulley_2" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_2" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_2" pos="-7.316 -5.103 -16.252290919671943" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_2" type="slide" armature="1.3742999999999999" />
      <site name="spool_2" size="0.117112" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_3" pos="-7.303 5.236 5.476" mocap="true">
      <geom name="pulley_3" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_3" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_3" pos="-7.303 5.236 -16.248290919671945" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_3" type="slide" armature="1.3742999999999999" />
      <site name="spool_3" size="0.117112" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_4" pos="-7.161 5.373 5.485" mocap="true">
      <geom name="pulley_4" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_4" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_4" pos="-7.161 5.373 -16.239290919671944" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_4" type="slide" armature="1.3742999999999999" />
      <site name="spool_4" size="0.117112" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_5" pos="7.182 5.348 5.488" mocap="true">
      <geom name="pulley_5" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_5" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_5" pos="7.182 5.348 -16.236290919671944" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_5" type="slide" armature="1.3742999999999999" />
      <site name="spool_5" size="0.117112" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_6" pos="7.323 5.206 5.499" mocap="true">
      <geom name="pulley_6" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_6" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_6" pos="7.323 5.206 -16.225290919671945" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_6" type="slide" armature="1.3742999999999999" />
      <site name="spool_6" size="0.117112" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_7" pos="7.302 -5.133 5.489" mocap="true">
      <geom name="pulley_7" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_7" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_7" pos="7.302 -5.133 -16.235290919671943" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_7" type="slide" armature="1.3742999999999999" />
      <site name="spool_7" size="0.117112" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_8" pos="7.161 -5.27 5.497" mocap="true">
      <geom name="pulley_8" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_8" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_8" pos="7.161 -5.27 -16.227290919671944" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_8" type="slide" armature="1.3742999999999999" />
      <site name="spool_8" size="0.117112" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="platform">
      <inertial pos="0 0 0" mass="25" diaginertia="14 14 14" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="0.5065 0.493 0.5" pos="-0.0035 0 0.5" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.058556" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="0.503 -0.493 0" />
      <site name="attachment_2" class="attachment" pos="-0.51 0.351 0.998" />
      <site name="attachment_3" class="attachment" pos="-0.503 -0.27 0" />
      <site name="attachment_4" class="attachment" pos="0.496 0.356 1" />
      <site name="attachment_5" class="attachment" pos="-0.503 0.493 0" />
      <site name="attachment_6" class="attachment" pos="0.5 -0.34 0.999" />
      <site name="attachment_7" class="attachment" pos="0.502 0.275 0" />
      <site name="attachment_8" class="attachment" pos="-0.505 -0.346 0.998" />
    </body>
  </worldbody>
  <tendon>
    <spatial name="cable_1" class="cable" limited="true" range="0 31.495587644948287" solreflimit="0.002" springlength="-1">
      <site site="spool_1" />
      <geom geom="pulley_1" sidesite="pulley_side_1" />
      <site site="attachment_1" />
    </spatial>
    <spatial name="cable_2" class="cable" limited="true" range="0 30.87949272883848" solreflimit="0.002" springlength="-1">
      <site site="spool_2" />
      <geom geom="pulley_2" sidesite="pulley_side_2" />
      <site site="attachment_2" />
    </spatial>
    <spatial name="cable_3" class="cable" limited="true" range="0 31.24206486132605" solreflimit="0.002" springlength="-1">
      <site site="spool_3" />
      <geom geom="pulley_3" sidesite="pulley_side_3" />
      <site site="attachment_3" />
    </spatial>
    <spatial name="cable_4" class="cable" limited="true" range="0 31.297742289567996" solreflimit="0.002" springlength="-1">
      <site site="spool_4" />
      <geom geom="pulley_4" sidesite="pulley_side_4" />
      <site site="attachment_4" />
    </spatial>
    <spatial name="cable_5" class="cable" limited="true" range="0 31.56194712816907" solreflimit="0.002" springlength="-1">
      <site site="spool_5" />
      <geom geom="pulley_5" sidesite="pulley_side_5" />
      <site site="attachment_5" />
    </spatial>
    <spatial name="cable_6" class="cable" limited="true" range="0 30.954976095601552" solreflimit="0.002" springlength="-1">
      <site site="spool_6" />
      <geom geom="pulley_6" sidesite="pulley_side_6" />
      <site site="attachment_6" />
    </spatial>
    <spatial name="cable_7" class="cable" limited="true" range="0 31.19044572336216" solreflimit="0.002" springlength="-1">
      <site site="spool_7" />
      <geom geom="pulley_7" sidesite="pulley_side_7" />
      <site site="attachment_7" />
    </spatial>
    <spatial name="cable_8" class="cable" limited="true" range="0 31.26021961423966" solreflimit="0.002" springlength="-1">
      <site site="spool_8" />
      <geom geom="pulley_8" sidesite="pulley_side_8" />
      <site site="attachment_8" />
    </spatial>
  </tendon>
  <actuator>
    <general name="winch_1" joint="winch_1" gear="-30" />
    <general name="winch_2" joint="winch_2" gear="-30" />
    <general name="winch_3" joint="winch_3" gear="-30" />
    <general name="winch_4" joint="winch_4" gear="-30" />
    <general name="winch_5" joint="winch_5" gear="-30" />
    <general name="winch_6" joint="winch_6" gear="-30" />
    <general name="winch_7" joint="winch_7" gear="-30" />
    <general name="winch_8" joint="winch_8" gear="-30" />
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
    <numeric name="cablesim_winch_radius" size="1" data="0.03333333333333333" />
    <numeric name="cablesim_winch_inertia" size="1" data="0.001527" />
    <numeric name="cablesim_winch_damping" size="1" data="0" />
    <numeric name="cablesim_spool_offset" size="1" data="21.724290919671944" />
    <numeric name="cablesim_reference_length" size="8" data="9.771296725276342 9.155201809166535 9.517773941654108 9.573451369896052 9.837656208497126 9.230685175929606 9.466154803690218 9.535928694567717" />
    <numeric name="cablesim_tension_min" size="8" data="0 0 0 0 0 0 0 0" />
    <numeric name="cablesim_tension_max" size="8" data="720 720 720 720 720 720 720 720" />
    <text name="cablesim_drive" data="slack_pulley" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="-3.5739982051956965e-05 -3.150822959130593e-05 -2.728006840675058e-05 -3.7311971055155016e-05 -2.8449067045067253e-05 -2.662403576375262e-05 -2.306124884023447e-05 -2.8284677777564866e-05 0 0 2 1 0 0 0" mquat="0.9618644979443525 0 0 0.27352639286595154 0.9434919149960527 0 0 0.3313955436288808 0.9426493689155397 0 0 -0.3337846121125638 0.9582389737824334 0 0 -0.28596865059720983 -0.2780076037814075 0 0 0.9605788735131124 -0.33467501591893206 0 0 0.9423336106282438 0.32964964579509926 0 0 0.9441033370490571 0.28161565527486865 0 0 0.959527291276338" ctrl="3.436471822369676 3.0085833540042017 2.6862447337387283 3.307642307309559 3.3862361641802483 2.985055580005369 2.7471046733202247 3.3295414752094663" />
  </keyframe>
</mujoco>
