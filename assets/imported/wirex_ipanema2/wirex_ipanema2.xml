<!-- wirex_ipanema2: built by `cablesim robot build` from robots/imported/wirex_ipanema2.toml; see README.md. -->
<mujoco model="wirex_ipanema2">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.0350178" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.105053 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.0525267 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.0262633 2.04428" pos="-4.41128 2.80132 2.58169" quat="0.00289315 0.845138 -0.534541 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.0262633 2.8617" pos="-4.20972 -0.0628 0.547245" quat="0.705894 -0.706446 -0.0514525 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.0262633 3.54333" pos="-4.20579 -0.061629 2.62813" quat="0.45275 -0.88919 -0.0660151 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.0262633 5.0455" pos="-0.25735 -0.063377 0.528122" quat="0.707759 -0.399706 -0.582504 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.0262633 4.36476" pos="-0.0528735 2.80221 0.523433" quat="0.708241 0.00176083 -0.705969 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.0262633 2.87069" pos="-4.19947 -0.051632 4.67238" quat="0.701364 -0.710975 -0.0510295 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.0262633 4.81997" pos="-0.0465505 2.81221 2.56768" quat="0.844697 0.000109237 -0.535244 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.0262633 4.3709" pos="-0.034052 2.81106 4.62151" quat="0.707465 -4.26872e-05 -0.706748 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.0262633 2.08089" pos="-3.99792 -2.91575 2.63794" quat="0.000986256 0.285291 -0.958441 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.0262633 3.95242" pos="-0.049475 -2.9175 0.537926" quat="0.708815 -0.000102979 -0.705394 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.0262633 4.47182" pos="-0.039043 -2.91708 2.62908" quat="0.517999 -3.2162e-05 -0.855381 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.0262633 3.95888" pos="-0.035109 -2.9159 4.70997" quat="0.707897 -0.000235506 -0.706316 0" type="capsule" />
    <geom name="frame_edge_13" class="visual" size="0.0262633 5.05453" pos="0.171434 -0.051896 4.66795" quat="0.710656 0.398478 -0.579813 0" type="capsule" />
    <geom name="frame_edge_14" class="visual" size="0.0262633 2.09118" pos="3.91333 -2.91765 2.60996" quat="0.00249639 0.040993 -0.999156 0" type="capsule" />
    <geom name="frame_edge_15" class="visual" size="0.0262633 2.87288" pos="4.10738 -0.0524905 0.514115" quat="0.707684 0.704738 -0.050287 0" type="capsule" />
    <geom name="frame_edge_16" class="visual" size="0.0262633 3.5286" pos="4.11987 -0.053644 2.56794" quat="0.457863 0.886483 -0.0671491 0" type="capsule" />
    <geom name="frame_edge_17" class="visual" size="0.0262633 2.87175" pos="4.13031 -0.053216 4.6591" quat="0.712261 0.700097 -0.0504886 0" type="capsule" />
    <geom name="frame_edge_18" class="visual" size="0.0262633 2.05387" pos="4.32435 2.81195 2.56325" quat="0.00305562 -0.0919001 -0.995764 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="-4.404953 2.81132 4.625939" />
    <site name="anchor_2" class="anchor" pos="4.336849 2.810792 4.61708" />
    <site name="anchor_3" class="anchor" pos="3.923764 -2.917224 4.701115" />
    <site name="anchor_4" class="anchor" pos="-3.993982 -2.914584 4.718823" />
    <site name="anchor_5" class="anchor" pos="-4.417599 2.791326 0.537441" />
    <site name="anchor_6" class="anchor" pos="4.311852 2.813099 0.509426" />
    <site name="anchor_7" class="anchor" pos="3.9029 -2.91808 0.518803" />
    <site name="anchor_8" class="anchor" pos="-4.00185 -2.916926 0.557049" />
    <body name="swivel_1" pos="-4.404953 2.81132 4.625939" mocap="true">
      <geom name="pulley_1" class="visual" size="0.25 0.0375" pos="0.25 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_1" size="0.001" pos="0.25 0 0.5" />
    </body>
    <body name="winch_1" pos="-4.404953 2.81132 -9.11206453525406" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_1" type="slide" armature="0.3999999999999999" />
      <site name="spool_1" size="0.070035584" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_2" pos="4.336849 2.810792 4.61708" mocap="true">
      <geom name="pulley_2" class="visual" size="0.25 0.0375" pos="0.25 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_2" size="0.001" pos="0.25 0 0.5" />
    </body>
    <body name="winch_2" pos="4.336849 2.810792 -9.120923535254061" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_2" type="slide" armature="0.3999999999999999" />
      <site name="spool_2" size="0.070035584" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_3" pos="3.923764 -2.917224 4.701115" mocap="true">
      <geom name="pulley_3" class="visual" size="0.25 0.0375" pos="0.25 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_3" size="0.001" pos="0.25 0 0.5" />
    </body>
    <body name="winch_3" pos="3.923764 -2.917224 -9.03688853525406" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_3" type="slide" armature="0.3999999999999999" />
      <site name="spool_3" size="0.070035584" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_4" pos="-3.993982 -2.914584 4.718823" mocap="true">
      <geom name="pulley_4" class="visual" size="0.25 0.0375" pos="0.25 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_4" size="0.001" pos="0.25 0 0.5" />
    </body>
    <body name="winch_4" pos="-3.993982 -2.914584 -9.01918053525406" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_4" type="slide" armature="0.3999999999999999" />
      <site name="spool_4" size="0.070035584" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_5" pos="-4.417599 2.791326 0.537441" mocap="true">
      <geom name="pulley_5" class="visual" size="0.25 0.0375" pos="0.25 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_5" size="0.001" pos="0.25 0 0.5" />
    </body>
    <body name="winch_5" pos="-4.417599 2.791326 -13.200562535254061" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_5" type="slide" armature="0.3999999999999999" />
      <site name="spool_5" size="0.070035584" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_6" pos="4.311852 2.813099 0.509426" mocap="true">
      <geom name="pulley_6" class="visual" size="0.25 0.0375" pos="0.25 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_6" size="0.001" pos="0.25 0 0.5" />
    </body>
    <body name="winch_6" pos="4.311852 2.813099 -13.228577535254061" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_6" type="slide" armature="0.3999999999999999" />
      <site name="spool_6" size="0.070035584" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_7" pos="3.9029 -2.91808 0.518803" mocap="true">
      <geom name="pulley_7" class="visual" size="0.25 0.0375" pos="0.25 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_7" size="0.001" pos="0.25 0 0.5" />
    </body>
    <body name="winch_7" pos="3.9029 -2.91808 -13.21920053525406" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_7" type="slide" armature="0.3999999999999999" />
      <site name="spool_7" size="0.070035584" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_8" pos="-4.00185 -2.916926 0.557049" mocap="true">
      <geom name="pulley_8" class="visual" size="0.25 0.0375" pos="0.25 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_8" size="0.001" pos="0.25 0 0.5" />
    </body>
    <body name="winch_8" pos="-4.00185 -2.916926 -13.180954535254061" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_8" type="slide" armature="0.3999999999999999" />
      <site name="spool_8" size="0.070035584" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="platform">
      <inertial pos="0 0 0" mass="25" diaginertia="14 14 14" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="0.75 0.125 0.25" pos="-0.098 0 0.2" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.035017792" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="-0.748 0.125 -0.05" />
      <site name="attachment_2" class="attachment" pos="0.552 0.125 -0.05" />
      <site name="attachment_3" class="attachment" pos="0.552 -0.125 -0.05" />
      <site name="attachment_4" class="attachment" pos="-0.748 -0.125 -0.05" />
      <site name="attachment_5" class="attachment" pos="-0.848 0.1 0.45" />
      <site name="attachment_6" class="attachment" pos="0.652 0.1 0.45" />
      <site name="attachment_7" class="attachment" pos="0.652 -0.1 0.45" />
      <site name="attachment_8" class="attachment" pos="-0.848 -0.1 0.45" />
    </body>
  </worldbody>
  <tendon>
    <spatial name="cable_1" class="cable" limited="true" range="0 19.006034051117748" solreflimit="0.002" springlength="-1">
      <site site="spool_1" />
      <geom geom="pulley_1" sidesite="pulley_side_1" />
      <site site="attachment_1" />
    </spatial>
    <spatial name="cable_2" class="cable" limited="true" range="0 19.14968446736319" solreflimit="0.002" springlength="-1">
      <site site="spool_2" />
      <geom geom="pulley_2" sidesite="pulley_side_2" />
      <site site="attachment_2" />
    </spatial>
    <spatial name="cable_3" class="cable" limited="true" range="0 18.903417860116562" solreflimit="0.002" springlength="-1">
      <site site="spool_3" />
      <geom geom="pulley_3" sidesite="pulley_side_3" />
      <site site="attachment_3" />
    </spatial>
    <spatial name="cable_4" class="cable" limited="true" range="0 18.774857488990214" solreflimit="0.002" springlength="-1">
      <site site="spool_4" />
      <geom geom="pulley_4" sidesite="pulley_side_4" />
      <site site="attachment_4" />
    </spatial>
    <spatial name="cable_5" class="cable" limited="true" range="0 18.921075762017605" solreflimit="0.002" springlength="-1">
      <site site="spool_5" />
      <geom geom="pulley_5" sidesite="pulley_side_5" />
      <site site="attachment_5" />
    </spatial>
    <spatial name="cable_6" class="cable" limited="true" range="0 19.066170721050906" solreflimit="0.002" springlength="-1">
      <site site="spool_6" />
      <geom geom="pulley_6" sidesite="pulley_side_6" />
      <site site="attachment_6" />
    </spatial>
    <spatial name="cable_7" class="cable" limited="true" range="0 18.779473416616767" solreflimit="0.002" springlength="-1">
      <site site="spool_7" />
      <geom geom="pulley_7" sidesite="pulley_side_7" />
      <site site="attachment_7" />
    </spatial>
    <spatial name="cable_8" class="cable" limited="true" range="0 18.64278250726605" solreflimit="0.002" springlength="-1">
      <site site="spool_8" />
      <geom geom="pulley_8" sidesite="pulley_side_8" />
      <site site="attachment_8" />
    </spatial>
  </tendon>
  <actuator>
    <general name="winch_1" joint="winch_1" gear="-20" />
    <general name="winch_2" joint="winch_2" gear="-20" />
    <general name="winch_3" joint="winch_3" gear="-20" />
    <general name="winch_4" joint="winch_4" gear="-20" />
    <general name="winch_5" joint="winch_5" gear="-20" />
    <general name="winch_6" joint="winch_6" gear="-20" />
    <general name="winch_7" joint="winch_7" gear="-20" />
    <general name="winch_8" joint="winch_8" gear="-20" />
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
    <numeric name="cablesim_winch_radius" size="1" data="0.05" />
    <numeric name="cablesim_winch_inertia" size="1" data="0.001" />
    <numeric name="cablesim_winch_damping" size="1" data="0" />
    <numeric name="cablesim_spool_offset" size="1" data="13.73800353525406" />
    <numeric name="cablesim_reference_length" size="8" data="5.268030515863688 5.411680932109131 5.165414324862503 5.036853953736154 5.183072226763543 5.328167185796844 5.041469881362706 4.904778972011986" />
    <numeric name="cablesim_tension_min" size="8" data="40 40 40 40 40 40 40 40" />
    <numeric name="cablesim_tension_max" size="8" data="1000 1000 1000 1000 1000 1000 1000 1000" />
    <text name="cablesim_drive" data="slack_pulley" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="-0.00048436936987323416 -0.00042235299883238694 -0.00041406370401353795 -0.00046853535227715164 -0.00042878872303082845 -0.00039286436420405617 -0.00038240326359572805 -0.00041325975653266027 -0.040375 -0.05249 2.614125 1 0 0 0" mquat="0.9479452910354806 0 0 -0.31843323508022514 -0.3056698457468408 0 0 0.9521375664267756 0.33185066267862984 0 0 0.9433319339870533 0.9382148426900446 0 0 0.34605333253141035 0.945905743620253 0 0 -0.324441557427861 -0.31544060286804143 0 0 0.9489453230098385 0.34234516771052687 0 0 0.9395742579196448 0.9348204610679764 0 0 0.3551206915524015" ctrl="29.579354188153104 29.420204229892107 28.011068953391117 27.985659592725717 24.634150763261104 23.1255221194005 22.03333680248723 23.38838524608002" />
  </keyframe>
</mujoco>
