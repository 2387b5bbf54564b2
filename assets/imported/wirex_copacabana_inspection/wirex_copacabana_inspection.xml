<!-- wirex_copacabana_inspection: built by `cablesim robot build` from robots/imported/wirex_copacabana_inspection.toml; see README.md. -->
<mujoco model="wirex_copacabana_inspection">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.0165849" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.0497546 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.0248773 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.0124387 1.58872" pos="-1.29574 -1.69884 1.41579" quat="0.0361475 -0.651852 -0.757484 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.0124387 2.00506" pos="-1.21783 0.374268 -0.157891" quat="0.705184 0.706622 -0.0583182 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.0124387 1.45319" pos="0.0704045 -1.62397 -0.157303" quat="0.704308 0 -0.709894 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.0124387 2.42947" pos="0.210839 0.209796 -0.158664" quat="0.705633 0.534841 -0.464788 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.0124387 2.6039" pos="-1.13082 0.299399 1.42668" quat="0.895643 0.444459 -0.0167043 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.0124387 2.04163" pos="-1.01816 0.258949 3.01497" quat="0.704572 0.706534 -0.0662418 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.0124387 2.08484" pos="0.157407 -1.69884 1.42727" quat="0.936626 0.0191706 -0.349806 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.0124387 1.51803" pos="0.308699 -1.73208 3.00807" quat="0.705309 0.0194398 -0.708634 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.0124387 2.35319" pos="0.40765 -0.06362 3.02019" quat="0.704121 0.516041 -0.487765 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.0124387 1.59279" pos="-0.94025 2.33206 1.44129" quat="0.0376024 -0.337686 -0.940507 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.0124387 1.4381" pos="0.375755 2.20804 -0.147773" quat="0.707297 -0.0808483 -0.702279 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.0124387 2.06697" pos="0.488415 2.16759 1.44052" quat="0.940422 -0.0319015 -0.338509 0" type="capsule" />
    <geom name="frame_edge_13" class="visual" size="0.0124387 1.46186" pos="0.598224 1.96904 3.0348" quat="0.705843 -0.156308 -0.690908 0" type="capsule" />
    <geom name="frame_edge_14" class="visual" size="0.0124387 1.83914" pos="1.66399 0.209796 -0.147184" quat="0.707368 0.704781 -0.0539739 0" type="capsule" />
    <geom name="frame_edge_15" class="visual" size="0.0124387 1.58837" pos="1.67484 -1.65721 1.43498" quat="0.0488193 -0.214345 -0.975537 0" type="capsule" />
    <geom name="frame_edge_16" class="visual" size="0.0124387 2.44726" pos="1.81528 0.176554 1.43362" quat="0.420414 -0.907317 -0.0052767 0" type="capsule" />
    <geom name="frame_edge_17" class="visual" size="0.0124387 1.61035" pos="1.91423 1.84502 1.44574" quat="0.0706238 -0.872897 -0.482767 0" type="capsule" />
    <geom name="frame_edge_18" class="visual" size="0.0124387 1.67144" pos="1.92509 -0.0219925 3.0279" quat="0.704538 0.708421 -0.0420141 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="-0.82759 2.291608 3.029579" />
    <site name="anchor_2" class="anchor" pos="2.024038 1.64647 3.04002" />
    <site name="anchor_3" class="anchor" pos="1.826136 -1.690455 3.015777" />
    <site name="anchor_4" class="anchor" pos="-1.208738 -1.77371 3.000357" />
    <site name="anchor_5" class="anchor" pos="-1.052909 2.372508 -0.147001" />
    <site name="anchor_6" class="anchor" pos="1.80442 2.043564 -0.148545" />
    <site name="anchor_7" class="anchor" pos="1.523551 -1.623971 -0.145824" />
    <site name="anchor_8" class="anchor" pos="-1.382742 -1.623971 -0.168782" />
    <body name="swivel_1" pos="-0.82759 2.291608 3.029579" mocap="true">
      <geom name="pulley_1" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_1" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_1" pos="-0.82759 2.291608 -4.49048959817527" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_1" type="slide" armature="1.3742999999999999" />
      <site name="spool_1" size="0.033169743999999994" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_2" pos="2.024038 1.64647 3.04002" mocap="true">
      <geom name="pulley_2" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_2" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_2" pos="2.024038 1.64647 -4.48004859817527" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_2" type="slide" armature="1.3742999999999999" />
      <site name="spool_2" size="0.033169743999999994" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_3" pos="1.826136 -1.690455 3.015777" mocap="true">
      <geom name="pulley_3" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_3" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_3" pos="1.826136 -1.690455 -4.5042915981752705" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_3" type="slide" armature="1.3742999999999999" />
      <site name="spool_3" size="0.033169743999999994" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_4" pos="-1.208738 -1.77371 3.000357" mocap="true">
      <geom name="pulley_4" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_4" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_4" pos="-1.208738 -1.77371 -4.51971159817527" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_4" type="slide" armature="1.3742999999999999" />
      <site name="spool_4" size="0.033169743999999994" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_5" pos="-1.052909 2.372508 -0.147001" mocap="true">
      <geom name="pulley_5" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_5" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_5" pos="-1.052909 2.372508 -7.667069598175271" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_5" type="slide" armature="1.3742999999999999" />
      <site name="spool_5" size="0.033169743999999994" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_6" pos="1.80442 2.043564 -0.148545" mocap="true">
      <geom name="pulley_6" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_6" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_6" pos="1.80442 2.043564 -7.668613598175271" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_6" type="slide" armature="1.3742999999999999" />
      <site name="spool_6" size="0.033169743999999994" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_7" pos="1.523551 -1.623971 -0.145824" mocap="true">
      <geom name="pulley_7" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_7" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_7" pos="1.523551 -1.623971 -7.665892598175271" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_7" type="slide" armature="1.3742999999999999" />
      <site name="spool_7" size="0.033169743999999994" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_8" pos="-1.382742 -1.623971 -0.168782" mocap="true">
      <geom name="pulley_8" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_8" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_8" pos="-1.382742 -1.623971 -7.688850598175271" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_8" type="slide" armature="1.3742999999999999" />
      <site name="spool_8" size="0.033169743999999994" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="platform">
      <inertial pos="0 0 0" mass="25" diaginertia="14 14 14" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="0.459487 0.45822 0.155184" pos="0.0215105 0.0227245 0.0002615" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.016584871999999997" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="-0.285796 0.480944 -0.149339" />
      <site name="attachment_2" class="attachment" pos="0.410017 0.407661 -0.154922" />
      <site name="attachment_3" class="attachment" pos="0.322917 -0.435495 -0.153719" />
      <site name="attachment_4" class="attachment" pos="-0.373828 -0.361566 -0.149112" />
      <site name="attachment_5" class="attachment" pos="-0.364679 0.415713 0.149339" />
      <site name="attachment_6" class="attachment" pos="0.480998 0.330955 0.15136" />
      <site name="attachment_7" class="attachment" pos="0.405271 -0.371952 0.155445" />
      <site name="attachment_8" class="attachment" pos="-0.437977 -0.281052 0.150882" />
    </body>
  </worldbody>
  <tendon>
    <spatial name="cable_1" class="cable" limited="true" range="0 10.154322193779928" solreflimit="0.002" springlength="-1">
      <site site="spool_1" />
      <geom geom="pulley_1" sidesite="pulley_side_1" />
      <site site="attachment_1" />
    </spatial>
    <spatial name="cable_2" class="cable" limited="true" range="0 10.076860410326114" solreflimit="0.002" springlength="-1">
      <site site="spool_2" />
      <geom geom="pulley_2" sidesite="pulley_side_2" />
      <site site="attachment_2" />
    </spatial>
    <spatial name="cable_3" class="cable" limited="true" range="0 10.29209555381393" solreflimit="0.002" springlength="-1">
      <site site="spool_3" />
      <geom geom="pulley_3" sidesite="pulley_side_3" />
      <site site="attachment_3" />
    </spatial>
    <spatial name="cable_4" class="cable" limited="true" range="0 10.358266869808148" solreflimit="0.002" springlength="-1">
      <site site="spool_4" />
      <geom geom="pulley_4" sidesite="pulley_side_4" />
      <site site="attachment_4" />
    </spatial>
    <spatial name="cable_5" class="cable" limited="true" range="0 10.130755389913075" solreflimit="0.002" springlength="-1">
      <site site="spool_5" />
      <geom geom="pulley_5" sidesite="pulley_side_5" />
      <site site="attachment_5" />
    </spatial>
    <spatial name="cable_6" class="cable" limited="true" range="0 9.980555609332942" solreflimit="0.002" springlength="-1">
      <site site="spool_6" />
      <geom geom="pulley_6" sidesite="pulley_side_6" />
      <site site="attachment_6" />
    </spatial>
    <spatial name="cable_7" class="cable" limited="true" range="0 9.989828172244732" solreflimit="0.002" springlength="-1">
      <site site="spool_7" />
      <geom geom="pulley_7" sidesite="pulley_side_7" />
      <site site="attachment_7" />
    </spatial>
    <spatial name="cable_8" class="cable" limited="true" range="0 10.247334336375905" solreflimit="0.002" springlength="-1">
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
    <numeric name="cablesim_spool_offset" size="1" data="7.52006859817527" />
    <numeric name="cablesim_reference_length" size="8" data="2.6342535956046573 2.556791812150844 2.7720269556386588 2.838198271632878 2.6106867917378045 2.4604870111576718 2.469759574069461 2.727265738200635" />
    <numeric name="cablesim_tension_min" size="8" data="0 0 0 0 0 0 0 0" />
    <numeric name="cablesim_tension_max" size="8" data="720 720 720 720 720 720 720 720" />
    <text name="cablesim_drive" data="slack_pulley" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="-0.00013919414556565974 -0.00010504080300863486 -0.000103785738138821 -0.0001297920472873705 -0.00013822521702322498 -9.048128847276276e-05 -0.00012028287659060895 -7.836438226626798e-05 0.320648 0.299399 1.435619 1 0 0 0" mquat="0.8647675514509311 0 0 -0.5021723627974376 -0.30894948974342856 0 0 0.9510784472309711 0.4441331298312836 0 0 0.8959608043805645 0.883051951641801 0 0 0.46927523981306163 0.8717676222446108 0 0 -0.4899195983076994 -0.4589718223729426 0 0 0.8884508237756663 0.520941860760684 0 0 0.8535921612264232 0.8973138606471979 0 0 0.44139306234967174" ctrl="13.803896757609781 12.235526940199058 11.94180879448403 12.758402400313441 14.264985224524949 9.214178172910323 12.067980206150429 7.789151297200274" />
  </keyframe>
</mujoco>
