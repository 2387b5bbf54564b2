<!-- wirex_expo2015_lucia: built by `cablesim robot build` from robots/imported/wirex_expo2015_lucia.toml; see README.md. -->
<mujoco model="wirex_expo2015_lucia">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.0551293" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.165388 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.082694 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.041347 0.503512" pos="-3.25091 -6.14935 6.54667" quat="0.0297519 -0.693087 -0.720239 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.041347 6.11804" pos="-3.21508 -0.0108165 6.04501" quat="0.707051 0.707132 -0.00663634 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.041347 2.71511" pos="-0.586422 -6.5242 6.06237" quat="0.704716 -0.103382 -0.701917 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.041347 7.04469" pos="-0.526927 0.359047 6.05738" quat="0.706437 0.65181 -0.275846 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.041347 6.1591" pos="-3.1935 -0.031582 6.54764" quat="0.73534 0.677687 -0.0039562 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.041347 6.1626" pos="-3.17123 -0.0077885 7.04702" quat="0.707237 0.706945 -0.00666514 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.041347 2.65543" pos="-0.601322 -6.5504 7.06524" quat="0.70498 -0.101569 -0.701917 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.041347 2.73396" pos="-0.564843 -6.54497 6.56499" quat="0.767183 -0.0893588 -0.635174 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.041347 0.500446" pos="-3.1354 6.13075 6.54537" quat="0.0325734 0.729806 -0.682877 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.041347 2.7135" pos="-0.469512 6.47682 6.05835" quat="0.705494 0.0966023 -0.702102 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.041347 7.02926" pos="-0.543224 -0.388068 7.06297" quat="0.70619 -0.659007 -0.258855 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.041347 2.65492" pos="-0.481212 6.50309 7.05506" quat="0.705732 0.0930138 -0.702346 0" type="capsule" />
    <geom name="frame_edge_13" class="visual" size="0.041347 2.73201" pos="-0.447249 6.50061 6.55774" quat="0.767549 0.0825172 -0.635657 0" type="capsule" />
    <geom name="frame_edge_14" class="visual" size="0.041347 0.5016" pos="2.06317 -6.92525 6.58095" quat="0.999323 0.00541435 -0.0363878 0" type="capsule" />
    <geom name="frame_edge_15" class="visual" size="0.041347 6.89145" pos="2.0887 -0.0395145 7.07328" quat="0.707512 0.706672 -0.00635918 0" type="capsule" />
    <geom name="frame_edge_16" class="visual" size="0.041347 6.90336" pos="2.12518 -0.0340865 6.57304" quat="0.681426 0.731882 -0.00271384 0" type="capsule" />
    <geom name="frame_edge_17" class="visual" size="0.041347 6.88351" pos="2.15914 -0.0365705 6.07571" quat="0.707363 0.706824 -0.00610939 0" type="capsule" />
    <geom name="frame_edge_18" class="visual" size="0.041347 0.498492" pos="2.18467 6.84916 6.56805" quat="0.999416 -0.00249297 -0.0340852 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="2.026688 -6.930677 7.081188" />
    <site name="anchor_2" class="anchor" pos="-3.229333 -6.170118 7.049287" />
    <site name="anchor_3" class="anchor" pos="-3.113135 6.154541 7.044752" />
    <site name="anchor_4" class="anchor" pos="2.150712 6.851648 7.065373" />
    <site name="anchor_5" class="anchor" pos="2.099647 -6.919821 6.080703" />
    <site name="anchor_6" class="anchor" pos="-3.272491 -6.128587 6.044045" />
    <site name="anchor_7" class="anchor" pos="-3.157662 6.106954 6.045984" />
    <site name="anchor_8" class="anchor" pos="2.218637 6.84668 6.070718" />
    <body name="swivel_1" pos="2.026688 -6.930677 7.081188" quat="-0 0.9238795325112867 -0.3826834323650898 0" mocap="true">
      <geom name="pulley_1" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_1" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_1" pos="2.026688 -6.930677 25.102026089165342" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_1" type="slide" armature="0.038175" axis="0 0 -1" />
      <site name="spool_1" size="0.1102586" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_2" pos="-3.229333 -6.170118 7.049287" quat="0 -0.3826834323650898 0.9238795325112867 -0" mocap="true">
      <geom name="pulley_2" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_2" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_2" pos="-3.229333 -6.170118 25.07012508916534" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_2" type="slide" armature="0.038175" axis="0 -0 -1" />
      <site name="spool_2" size="0.1102586" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_3" pos="-3.113135 6.154541 7.044752" quat="-0 0.3826834323650898 0.9238795325112867 -0" mocap="true">
      <geom name="pulley_3" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_3" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_3" pos="-3.113135 6.154541 25.06559008916534" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_3" type="slide" armature="0.038175" axis="-0 -0 -1" />
      <site name="spool_3" size="0.1102586" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_4" pos="2.150712 6.851648 7.065373" quat="-0 0.9238795325112867 0.3826834323650898 0" mocap="true">
      <geom name="pulley_4" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_4" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_4" pos="2.150712 6.851648 25.086211089165342" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_4" type="slide" armature="0.038175" axis="-0 0 -1" />
      <site name="spool_4" size="0.1102586" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_5" pos="2.099647 -6.919821 6.080703" quat="-0 0.9238795325112867 -0.3826834323650898 0" mocap="true">
      <geom name="pulley_5" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_5" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_5" pos="2.099647 -6.919821 24.10154108916534" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_5" type="slide" armature="0.038175" axis="0 0 -1" />
      <site name="spool_5" size="0.1102586" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_6" pos="-3.272491 -6.128587 6.044045" quat="0 -0.3826834323650898 0.9238795325112867 -0" mocap="true">
      <geom name="pulley_6" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_6" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_6" pos="-3.272491 -6.128587 24.064883089165342" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_6" type="slide" armature="0.038175" axis="0 -0 -1" />
      <site name="spool_6" size="0.1102586" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_7" pos="-3.157662 6.106954 6.045984" quat="-0 0.3826834323650898 0.9238795325112867 -0" mocap="true">
      <geom name="pulley_7" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_7" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_7" pos="-3.157662 6.106954 24.066822089165342" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_7" type="slide" armature="0.038175" axis="-0 -0 -1" />
      <site name="spool_7" size="0.1102586" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_8" pos="2.218637 6.84668 6.070718" quat="-0 0.9238795325112867 0.3826834323650898 0" mocap="true">
      <geom name="pulley_8" class="visual" size="0.01 0.0015" pos="0.01 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_8" size="0.001" pos="0.01 0 0.02" />
    </body>
    <body name="winch_8" pos="2.218637 6.84668 24.09155608916534" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_8" type="slide" armature="0.038175" axis="-0 0 -1" />
      <site name="spool_8" size="0.1102586" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="platform">
      <inertial pos="0 0 0" mass="130" diaginertia="14 14 14" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="0.679596 0.438321 0.441969" pos="0.0024315 0.001514 0.707976" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.0551293" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="0.433029 -0.218309 1.149945" />
      <site name="attachment_2" class="attachment" pos="-0.441023 -0.222854 1.147" />
      <site name="attachment_3" class="attachment" pos="-0.440439 0.221128 1.144934" />
      <site name="attachment_4" class="attachment" pos="0.43251 0.226811 1.148399" />
      <site name="attachment_5" class="attachment" pos="0.681845 -0.436781 0.275" />
      <site name="attachment_6" class="attachment" pos="-0.677165 -0.436807 0.269534" />
      <site name="attachment_7" class="attachment" pos="-0.676626 0.434815 0.266007" />
      <site name="attachment_8" class="attachment" pos="0.682028 0.439835 0.272427" />
    </body>
  </worldbody>
  <tendon>
    <spatial name="cable_1" class="cable" limited="true" range="0 25.820272842873514" solreflimit="0.002" springlength="-1">
      <site site="spool_1" />
      <geom geom="pulley_1" sidesite="pulley_side_1" />
      <site site="attachment_1" />
    </spatial>
    <spatial name="cable_2" class="cable" limited="true" range="0 25.205487496663828" solreflimit="0.002" springlength="-1">
      <site site="spool_2" />
      <geom geom="pulley_2" sidesite="pulley_side_2" />
      <site site="attachment_2" />
    </spatial>
    <spatial name="cable_3" class="cable" limited="true" range="0 25.222742710528312" solreflimit="0.002" springlength="-1">
      <site site="spool_3" />
      <geom geom="pulley_3" sidesite="pulley_side_3" />
      <site site="attachment_3" />
    </spatial>
    <spatial name="cable_4" class="cable" limited="true" range="0 25.841592098373837" solreflimit="0.002" springlength="-1">
      <site site="spool_4" />
      <geom geom="pulley_4" sidesite="pulley_side_4" />
      <site site="attachment_4" />
    </spatial>
    <spatial name="cable_5" class="cable" limited="true" range="0 25.521583955036494" solreflimit="0.002" springlength="-1">
      <site site="spool_5" />
      <geom geom="pulley_5" sidesite="pulley_side_5" />
      <site site="attachment_5" />
    </spatial>
    <spatial name="cable_6" class="cable" limited="true" range="0 24.874700467437577" solreflimit="0.002" springlength="-1">
      <site site="spool_6" />
      <geom geom="pulley_6" sidesite="pulley_side_6" />
      <site site="attachment_6" />
    </spatial>
    <spatial name="cable_7" class="cable" limited="true" range="0 24.892993914974664" solreflimit="0.002" springlength="-1">
      <site site="spool_7" />
      <geom geom="pulley_7" sidesite="pulley_side_7" />
      <site site="attachment_7" />
    </spatial>
    <spatial name="cable_8" class="cable" limited="true" range="0 25.55246400600061" solreflimit="0.002" springlength="-1">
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
    <numeric name="cablesim_spool_offset" size="1" data="18.02083808916534" />
    <numeric name="cablesim_reference_length" size="8" data="7.799434753708173 7.184649407498487 7.201904621362971 7.820754009208495 7.500745865871152 6.853862378272236 6.8721558258093225 7.531625916835268" />
    <numeric name="cablesim_tension_min" size="8" data="0 0 0 0 0 0 0 0" />
    <numeric name="cablesim_tension_max" size="8" data="720 720 720 720 720 720 720 720" />
    <text name="cablesim_drive" data="slack_pulley" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="-0.001760215154800941 -0.0016349509516006611 -0.001608999382381778 -0.0017972662783003707 -0.0017604512987820415 -0.0016721962207498478 -0.0016158517973283446 -0.0017981816375604823 -0.526927 -0.039515 2.5 1 0 0 0" mquat="0 0.590395142462534 0.8071143511031409 0 0 0.8238590458558933 0.5667947358271925 0 0 0.8179528681660904 -0.5752852383460455 0 0 -0.5834138763367595 0.8121750112492482 0 0 0.5962640346723383 0.8027883911444313 0 0 0.8196506516912211 0.572863691624942 0 0 0.8135434183057164 -0.5815041758503975 0 0 -0.5895465862029934 0.8077343763245418 0" ctrl="72.71823119237679 67.07896688320325 65.92919986371618 74.16694669225906 72.27772436584777 68.12037777383499 65.73562067188314 73.75379392639772" />
  </keyframe>
</mujoco>
