<!-- wirex_exporight: built by `cablesim robot build` from robots/imported/wirex_exporight.toml; see README.md. -->
<mujoco model="wirex_exporight">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.0552499" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.16575 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.0828749 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.0414374 6.90626" pos="-2.09771 -0.017863 6.323" quat="0.706676 0.707536 -0.0013386 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.0414374 0.508788" pos="-2.07705 -6.91921 6.82224" quat="0.0335082 0.14337 -0.989102 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.0414374 6.92224" pos="-2.06714 -0.020589 6.82156" quat="0.680721 0.732528 -0.00463099 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.0414374 2.74621" pos="0.563195 -6.55112 6.81701" quat="0.639159 0.106246 -0.7617 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.0414374 2.73623" pos="0.597554 -6.53442 6.31734" quat="0.706752 0.100754 -0.70025 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.0414374 7.05399" pos="0.597554 -0.410758 6.31598" quat="0.707037 0.652976 -0.271516 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.0414374 0.499505" pos="-2.05407 6.88565 6.82997" quat="0.0307437 -0.0887564 -0.995579 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.0414374 2.7316" pos="0.576202 6.51498 6.82345" quat="0.640262 -0.106748 -0.760703 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.0414374 2.72376" pos="0.610621 6.49548 6.32439" quat="0.708017 -0.101867 -0.69881 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.0414374 6.89863" pos="-2.03341 -0.0157005 7.32921" quat="0.707142 0.707071 -0.00101654 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.0414374 2.66579" pos="0.59692 -6.54623 7.32466" quat="0.707799 0.0975415 -0.699647 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.0414374 2.65627" pos="0.606779 6.51226 7.32201" quat="0.707974 -0.0985517 -0.699328 0" type="capsule" />
    <geom name="frame_edge_13" class="visual" size="0.0414374 7.04035" pos="0.606838 0.35239 7.32398" quat="0.707335 -0.655691 -0.264096 0" type="capsule" />
    <geom name="frame_edge_14" class="visual" size="0.0414374 6.15987" pos="3.23711 -0.0182765 7.31746" quat="0.706993 -0.70722 -6.71644e-06 0" type="capsule" />
    <geom name="frame_edge_15" class="visual" size="0.0414374 0.50062" pos="3.27147 6.12209 6.81643" quat="0.999218 -0.0194926 -0.0344028 0" type="capsule" />
    <geom name="frame_edge_16" class="visual" size="0.0414374 0.501131" pos="3.27153 -6.16144 6.81976" quat="0.999272 0.0166794 -0.0343074 0" type="capsule" />
    <geom name="frame_edge_17" class="visual" size="0.0414374 6.16087" pos="3.27153 -0.037778 6.81841" quat="0.735297 0.677734 -0.00379244 0" type="capsule" />
    <geom name="frame_edge_18" class="visual" size="0.0414374 6.12366" pos="3.30589 -0.021073 6.31873" quat="0.707185 0.707028 0 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="3.237169 -6.178142 7.319435" />
    <site name="anchor_2" class="anchor" pos="-2.043329 -6.914324 7.329884" />
    <site name="anchor_3" class="anchor" pos="-2.023493 6.882923 7.328529" />
    <site name="anchor_4" class="anchor" pos="3.237052 6.141589 7.315485" />
    <site name="anchor_5" class="anchor" pos="3.305889 -6.144732 6.32009" />
    <site name="anchor_6" class="anchor" pos="-2.11078 -6.924101 6.314594" />
    <site name="anchor_7" class="anchor" pos="-2.084648 6.888375 6.331408" />
    <site name="anchor_8" class="anchor" pos="3.305889 6.102586 6.317376" />
    <body name="swivel_1" pos="3.237169 -6.178142 7.319435" quat="-0.01981728859815884 0.03953947775937128 0.8931219021863394 -0.4476350886673077" mocap="true">
      <geom name="pulley_1" class="visual" size="0.2 0.03" pos="0.2 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_1" size="0.001" pos="0.2 0 0.4" />
    </body>
    <body name="winch_1" pos="4.539088416446532 8.49698729748193 18.32479813638419" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_1" type="slide" armature="1.3742999999999999" axis="-0.07079702424327697 -0.7980182732682373 -0.5984602049328578" />
      <site name="spool_1" size="0.110499808" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_2" pos="-2.043329 -6.914324 7.329884" quat="-0.2353831215870939 0.4696361322897071 0.7607048755628857 -0.3812673361497609" mocap="true">
      <geom name="pulley_2" class="visual" size="0.2 0.03" pos="0.2 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_2" size="0.001" pos="0.2 0 0.4" />
    </body>
    <body name="winch_2" pos="11.127721106401047 -0.31296561699163306 18.33524353170886" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_2" type="slide" armature="1.3742999999999999" axis="-0.7162280106685744 -0.35897500534711224 -0.5984600089143612" />
      <site name="spool_2" size="0.110499808" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_3" pos="-2.023493 6.882923 7.328529" quat="-0.44632065372410945 0.89049919873477 -0.07900140200224716 0.0395958279834592" mocap="true">
      <geom name="pulley_3" class="visual" size="0.2 0.03" pos="0.2 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_3" size="0.001" pos="0.2 0 0.4" />
    </body>
    <body name="winch_3" pos="-4.6171435629245785 -7.6197470222974975 18.33389000317529" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_3" type="slide" armature="1.3742999999999999" axis="0.14104002095854867 0.7886401171919302 -0.5984600889311759" />
      <site name="spool_3" size="0.110499808" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_4" pos="3.237052 6.141589 7.315485" quat="-0.3704840065441092 0.7391895947473311 -0.5028207797339072 0.2520150935560932" mocap="true">
      <geom name="pulley_4" class="visual" size="0.2 0.03" pos="0.2 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_4" size="0.001" pos="0.2 0 0.4" />
    </body>
    <body name="winch_4" pos="-10.465820947988949 0.729955675799653 18.320844129264877" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_4" type="slide" armature="1.3742999999999999" axis="0.7451479838507805 0.2942789936222386 -0.598459987029876" />
      <site name="spool_4" size="0.110499808" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_5" pos="3.305889 -6.144732 6.32009" quat="-0.01981728859815884 0.03953947775937128 0.8931219021863394 -0.4476350886673077" mocap="true">
      <geom name="pulley_5" class="visual" size="0.2 0.03" pos="0.2 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_5" size="0.001" pos="0.2 0 0.4" />
    </body>
    <body name="winch_5" pos="4.607808416446532 8.53039729748193 17.325453136384187" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_5" type="slide" armature="1.3742999999999999" axis="-0.07079702424327697 -0.7980182732682373 -0.5984602049328578" />
      <site name="spool_5" size="0.110499808" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_6" pos="-2.11078 -6.924101 6.314594" quat="-0.2353831215870939 0.4696361322897071 0.7607048755628857 -0.3812673361497609" mocap="true">
      <geom name="pulley_6" class="visual" size="0.2 0.03" pos="0.2 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_6" size="0.001" pos="0.2 0 0.4" />
    </body>
    <body name="winch_6" pos="11.060270106401047 -0.32274261699163365 17.319953531708858" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_6" type="slide" armature="1.3742999999999999" axis="-0.7162280106685744 -0.35897500534711224 -0.5984600089143612" />
      <site name="spool_6" size="0.110499808" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_7" pos="-2.084648 6.888375 6.331408" quat="-0.44632065372410945 0.89049919873477 -0.07900140200224716 0.0395958279834592" mocap="true">
      <geom name="pulley_7" class="visual" size="0.2 0.03" pos="0.2 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_7" size="0.001" pos="0.2 0 0.4" />
    </body>
    <body name="winch_7" pos="-4.678298562924578 -7.614295022297497 17.33676900317529" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_7" type="slide" armature="1.3742999999999999" axis="0.14104002095854867 0.7886401171919302 -0.5984600889311759" />
      <site name="spool_7" size="0.110499808" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_8" pos="3.305889 6.102586 6.317376" quat="-0.3704840065441092 0.7391895947473311 -0.5028207797339072 0.2520150935560932" mocap="true">
      <geom name="pulley_8" class="visual" size="0.2 0.03" pos="0.2 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_8" size="0.001" pos="0.2 0 0.4" />
    </body>
    <body name="winch_8" pos="-10.396983947988948 0.6909526757996529 17.322735129264878" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_8" type="slide" armature="1.3742999999999999" axis="0.7451479838507805 0.2942789936222386 -0.598459987029876" />
      <site name="spool_8" size="0.110499808" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="platform">
      <inertial pos="0 0 0" mass="25" diaginertia="14 14 14" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="0.6765 0.43742 0.44303" pos="0 0.0007225 0.89895" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.055249904" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="0.4345 -0.221369 1.338574" />
      <site name="attachment_2" class="attachment" pos="-0.4345 -0.224422 1.339072" />
      <site name="attachment_3" class="attachment" pos="-0.4345 0.219248 1.341979" />
      <site name="attachment_4" class="attachment" pos="0.4345 0.22283 1.338658" />
      <site name="attachment_5" class="attachment" pos="0.6765 -0.436698 0.45592" />
      <site name="attachment_6" class="attachment" pos="-0.6765 -0.435643 0.457506" />
      <site name="attachment_7" class="attachment" pos="-0.6765 0.438143 0.458423" />
      <site name="attachment_8" class="attachment" pos="0.6765 0.436725 0.457932" />
    </body>
  </worldbody>
  <tendon>
    <spatial name="cable_1" class="cable" limited="true" range="0 25.173542036530403" solreflimit="0.002" springlength="-1">
      <site site="spool_1" />
      <geom geom="pulley_1" sidesite="pulley_side_1" />
      <site site="attachment_1" />
    </spatial>
    <spatial name="cable_2" class="cable" limited="true" range="0 25.801316466287396" solreflimit="0.002" springlength="-1">
      <site site="spool_2" />
      <geom geom="pulley_2" sidesite="pulley_side_2" />
      <site site="attachment_2" />
    </spatial>
    <spatial name="cable_3" class="cable" limited="true" range="0 25.85195010346321" solreflimit="0.002" springlength="-1">
      <site site="spool_3" />
      <geom geom="pulley_3" sidesite="pulley_side_3" />
      <site site="attachment_3" />
    </spatial>
    <spatial name="cable_4" class="cable" limited="true" range="0 25.107089745586073" solreflimit="0.002" springlength="-1">
      <site site="spool_4" />
      <geom geom="pulley_4" sidesite="pulley_side_4" />
      <site site="attachment_4" />
    </spatial>
    <spatial name="cable_5" class="cable" limited="true" range="0 24.8660937854444" solreflimit="0.002" springlength="-1">
      <site site="spool_5" />
      <geom geom="pulley_5" sidesite="pulley_side_5" />
      <site site="attachment_5" />
    </spatial>
    <spatial name="cable_6" class="cable" limited="true" range="0 25.5341895771093" solreflimit="0.002" springlength="-1">
      <site site="spool_6" />
      <geom geom="pulley_6" sidesite="pulley_side_6" />
      <site site="attachment_6" />
    </spatial>
    <spatial name="cable_7" class="cable" limited="true" range="0 25.580920243098596" solreflimit="0.002" springlength="-1">
      <site site="spool_7" />
      <geom geom="pulley_7" sidesite="pulley_side_7" />
      <site site="attachment_7" />
    </spatial>
    <spatial name="cable_8" class="cable" limited="true" range="0 24.791200630190275" solreflimit="0.002" springlength="-1">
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
    <numeric name="cablesim_spool_offset" size="1" data="18.3894652404146" />
    <numeric name="cablesim_reference_length" size="8" data="6.784076796115801 7.411851225872796 7.462484863048607 6.717624505171471 6.476628545029797 7.144724336694697 7.191455002683995 6.401735389775672" />
    <numeric name="cablesim_tension_min" size="8" data="0 0 0 0 0 0 0 0" />
    <numeric name="cablesim_tension_max" size="8" data="720 720 720 720 720 720 720 720" />
    <text name="cablesim_drive" data="slack_pulley" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="-5.589398887204652e-05 -6.770047961751528e-05 -6.275980994722582e-05 -5.998493124875846e-05 -5.010546671064895e-05 -6.67564266180285e-05 -5.668124923157153e-05 -5.88605099913858e-05 0.597554 -0.017863 4.5 1 0 0 0" mquat="0.20473376279790367 0.4771594135858044 0.7560085955152098 -0.39856490550998447 -0.09108525176560008 0.7011126882960703 0.5546809918930322 -0.4387179873832581 -0.41298082477201176 0.7500531860595794 -0.48646712380947404 -0.17382978428635582 0.4326120655136548 -0.5335975406852996 0.7172891035625302 -0.11669107616725125 0.20667619217617791 0.48084280829134163 0.7536712122543391 -0.39756112627007023 -0.09563846423682357 0.6953119021375747 0.5619353727992291 -0.43774796367457974 -0.4119376750215787 0.747141107095439 -0.49092790769499944 -0.1762875702714979 0.43171201490240607 -0.5390377148050399 0.7132098818249075 -0.11997809247511272" ctrl="5.2491263750319845 6.089906077441954 5.877696776249838 5.450327140958833 5.424840529093398 6.611643545627991 6.142833534649124 5.925368959439023" />
  </keyframe>
</mujoco>
