<!-- wirex_copacabana_handling: built by `cablesim robot build` from robots/imported/wirex_copacabana_handling.toml; see README.md. -->
<mujoco model="wirex_copacabana_handling">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.0174168" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.0522503 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.0261252 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.0130626 1.7673" pos="-1.32216 0.142682 2.86711" quat="0.707107 -0.705826 -0.0425476 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.0130626 1.69552" pos="-1.28675 2.02773 1.18186" quat="0.998484 0.035722 -0.0418662 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.0130626 2.43831" pos="-1.22037 0.161434 1.1772" quat="0.920072 -0.388992 -0.0463862 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.0130626 2.03017" pos="-0.343471 2.24132 1.18414" quat="0.95629 0.0861572 -0.279441 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.0130626 1.28286" pos="-0.165544 2.11115 2.77279" quat="0.73264 0.108721 -0.671877 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.0130626 1.69308" pos="-1.11403 -1.60267 1.1772" quat="0.999532 0.00554044 -0.0300737 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.0130626 2.28506" pos="-0.0592025 0.34705 2.77279" quat="0.721553 0.596941 -0.350746 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.0130626 1.28221" pos="0.0591995 -1.69988 2.75648" quat="0.73698 -0.0415156 -0.674639 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.0130626 1.86748" pos="-1.07862 0.282385 -0.508047" quat="0.707989 -0.705777 -0.0251002 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.0130626 0.967156" pos="-0.201716 2.36227 -0.501104" quat="0.706273 0.156341 -0.690461 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.0130626 2.12661" pos="-0.125486 0.282385 -0.509059" quat="0.70805 -0.619724 -0.338538 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.0130626 0.953133" pos="-0.059113 -1.58391 -0.513723" quat="0.707482 0 -0.706731 0" type="capsule" />
    <geom name="frame_edge_13" class="visual" size="0.0130626 1.96979" pos="0.160986 -1.68113 1.06657" quat="0.314838 -0.0783772 -0.945904 0" type="capsule" />
    <geom name="frame_edge_14" class="visual" size="0.0130626 2.08129" pos="0.817789 0.49597 -0.506779" quat="0.708457 -0.705281 -0.0258493 0" type="capsule" />
    <geom name="frame_edge_15" class="visual" size="0.0130626 1.60387" pos="0.919486 2.44569 1.08982" quat="0.0688904 -0.589039 -0.805163 0" type="capsule" />
    <geom name="frame_edge_16" class="visual" size="0.0130626 2.70182" pos="1.03789 0.398756 1.07352" quat="0.457189 -0.881244 -0.119948 0" type="capsule" />
    <geom name="frame_edge_17" class="visual" size="0.0130626 1.59851" pos="1.11412 -1.68113 1.06556" quat="0.0754766 -0.402874 -0.912138 0" type="capsule" />
    <geom name="frame_edge_18" class="visual" size="0.0130626 2.05042" pos="1.21582 0.268589 2.66216" quat="0.709913 -0.703114 -0.0406707 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="-1.4285 1.906781 2.867111" />
    <site name="anchor_2" class="anchor" pos="1.097413 2.315518 2.678472" />
    <site name="anchor_3" class="anchor" pos="1.334217 -1.77834 2.645858" />
    <site name="anchor_4" class="anchor" pos="-1.215818 -1.621417 2.867111" />
    <site name="anchor_5" class="anchor" pos="-1.144991 2.148683 -0.503384" />
    <site name="anchor_6" class="anchor" pos="0.741559 2.575853 -0.498823" />
    <site name="anchor_7" class="anchor" pos="0.894019 -1.583913 -0.514734" />
    <site name="anchor_8" class="anchor" pos="-1.012245 -1.583913 -0.512711" />
    <body name="swivel_1" pos="-1.4285 1.906781 2.867111" mocap="true">
      <geom name="pulley_1" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_1" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_1" pos="-1.4285 1.906781 -4.453360288751876" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_1" type="slide" armature="1.3742999999999999" />
      <site name="spool_1" size="0.034833544" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_2" pos="1.097413 2.315518 2.678472" mocap="true">
      <geom name="pulley_2" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_2" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_2" pos="1.097413 2.315518 -4.641999288751876" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_2" type="slide" armature="1.3742999999999999" />
      <site name="spool_2" size="0.034833544" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_3" pos="1.334217 -1.77834 2.645858" mocap="true">
      <geom name="pulley_3" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_3" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_3" pos="1.334217 -1.77834 -4.6746132887518765" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_3" type="slide" armature="1.3742999999999999" />
      <site name="spool_3" size="0.034833544" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_4" pos="-1.215818 -1.621417 2.867111" mocap="true">
      <geom name="pulley_4" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_4" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_4" pos="-1.215818 -1.621417 -4.453360288751876" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_4" type="slide" armature="1.3742999999999999" />
      <site name="spool_4" size="0.034833544" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_5" pos="-1.144991 2.148683 -0.503384" mocap="true">
      <geom name="pulley_5" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_5" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_5" pos="-1.144991 2.148683 -7.823855288751876" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_5" type="slide" armature="1.3742999999999999" />
      <site name="spool_5" size="0.034833544" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_6" pos="0.741559 2.575853 -0.498823" mocap="true">
      <geom name="pulley_6" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_6" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_6" pos="0.741559 2.575853 -7.819294288751876" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_6" type="slide" armature="1.3742999999999999" />
      <site name="spool_6" size="0.034833544" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_7" pos="0.894019 -1.583913 -0.514734" mocap="true">
      <geom name="pulley_7" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_7" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_7" pos="0.894019 -1.583913 -7.835205288751876" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_7" type="slide" armature="1.3742999999999999" />
      <site name="spool_7" size="0.034833544" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_8" pos="-1.012245 -1.583913 -0.512711" mocap="true">
      <geom name="pulley_8" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_8" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_8" pos="-1.012245 -1.583913 -7.8331822887518765" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_8" type="slide" armature="1.3742999999999999" />
      <site name="spool_8" size="0.034833544" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="platform">
      <inertial pos="0 0 0" mass="25" diaginertia="14 14 14" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="0.229065 0.226244 0.50721" pos="-0.009153 -0.022364 0.00431" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.017416772" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="-0.177276 0.197409 -0.500304" />
      <site name="attachment_2" class="attachment" pos="0.123734 0.20388 -0.500574" />
      <site name="attachment_3" class="attachment" pos="0.150426 -0.242733 -0.5029" />
      <site name="attachment_4" class="attachment" pos="-0.155693 -0.248608 -0.500268" />
      <site name="attachment_5" class="attachment" pos="-0.238218 0.123466 0.500304" />
      <site name="attachment_6" class="attachment" pos="0.200032 0.145981 0.51152" />
      <site name="attachment_7" class="attachment" pos="0.219912 -0.159162 0.504081" />
      <site name="attachment_8" class="attachment" pos="-0.228031 -0.17921 0.499766" />
    </body>
  </worldbody>
  <tendon>
    <spatial name="cable_1" class="cable" limited="true" range="0 10.332026365444673" solreflimit="0.002" springlength="-1">
      <site site="spool_1" />
      <geom geom="pulley_1" sidesite="pulley_side_1" />
      <site site="attachment_1" />
    </spatial>
    <spatial name="cable_2" class="cable" limited="true" range="0 10.317267883522865" solreflimit="0.002" springlength="-1">
      <site site="spool_2" />
      <geom geom="pulley_2" sidesite="pulley_side_2" />
      <site site="attachment_2" />
    </spatial>
    <spatial name="cable_3" class="cable" limited="true" range="0 10.501982956200138" solreflimit="0.002" springlength="-1">
      <site site="spool_3" />
      <geom geom="pulley_3" sidesite="pulley_side_3" />
      <site site="attachment_3" />
    </spatial>
    <spatial name="cable_4" class="cable" limited="true" range="0 10.490925089303925" solreflimit="0.002" springlength="-1">
      <site site="spool_4" />
      <geom geom="pulley_4" sidesite="pulley_side_4" />
      <site site="attachment_4" />
    </spatial>
    <spatial name="cable_5" class="cable" limited="true" range="0 10.178574323742218" solreflimit="0.002" springlength="-1">
      <site site="spool_5" />
      <geom geom="pulley_5" sidesite="pulley_side_5" />
      <site site="attachment_5" />
    </spatial>
    <spatial name="cable_6" class="cable" limited="true" range="0 10.36980906173073" solreflimit="0.002" springlength="-1">
      <site site="spool_6" />
      <geom geom="pulley_6" sidesite="pulley_side_6" />
      <site site="attachment_6" />
    </spatial>
    <spatial name="cable_7" class="cable" limited="true" range="0 10.270243041961262" solreflimit="0.002" springlength="-1">
      <site site="spool_7" />
      <geom geom="pulley_7" sidesite="pulley_side_7" />
      <site site="attachment_7" />
    </spatial>
    <spatial name="cable_8" class="cable" limited="true" range="0 10.257015608483911" solreflimit="0.002" springlength="-1">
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
    <numeric name="cablesim_spool_offset" size="1" data="7.320471288751876" />
    <numeric name="cablesim_reference_length" size="8" data="3.011555076692797 2.996796594770989 3.1815116674482615 3.1704538005520497 2.858103034990341 3.0493377729788538 2.9497717532093866 2.9365443197320356" />
    <numeric name="cablesim_tension_min" size="8" data="0 0 0 0 0 0 0 0" />
    <numeric name="cablesim_tension_max" size="8" data="720 720 720 720 720 720 720 720" />
    <text name="cablesim_drive" data="slack_pulley" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="-0.00013506326740899517 -0.00011269425955560704 -0.00010652295639585556 -0.00012119557571634231 -0.00010744659309244125 -0.00010340137946297638 -0.00011617586689154828 -9.631967895229879e-05 -0.047142 0.398756 1.176188 1 0 0 0" mquat="0.9155718682941754 0 0 -0.40215439073608683 -0.4939908578278344 0 0 0.8694670967797 0.481213234098783 0 0 0.8766035725048067 0.8649805708142101 0 0 0.5018053528151362 0.8565271925062086 0 0 -0.5161018973976286 0.6006788850398238 0 0 -0.799490385850458 0.5622262107627387 0 0 0.8269834870971563 0.8301572447234763 0 0 0.5575293257158105" ctrl="13.540313576811373 14.427561192186774 12.651103533842415 12.008965134167763 10.852205240352458 10.922007982157776 11.756856143471024 9.471405305113812" />
  </keyframe>
</mujoco>
