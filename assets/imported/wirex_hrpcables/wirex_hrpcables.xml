<!-- wirex_hrpcables: built by `cablesim robot build` from robots/imported/wirex_hrpcables.toml; see README.md. -->
<mujoco model="wirex_hrpcables">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.0367944" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.110383 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.0551916 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.0275958 1.34336" pos="-4.6021 0.02715 3.01245" quat="0.705908 0.70804 -0.019298 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.0275958 0.317686" pos="-4.4191 -1.54525 3.01055" quat="0.704151 -0.513078 -0.490838 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.0275958 1.58495" pos="-4.37235 0.2467 3.0121" quat="0.706169 0.697974 -0.118987 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.0275958 4.37041" pos="-0.2747 -1.5522 3.0135" quat="0.706654 -0.0382889 -0.706523 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.0275958 4.64134" pos="-0.26365 0.2338 3.0109" quat="0.706878 0.236142 -0.666753 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.0275958 1.58301" pos="-4.3825 -0.2024 3.0151" quat="0.707531 -0.701944 -0.0816941 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.0275958 0.317785" pos="-4.33575 1.58955 3.01665" quat="0.707496 0.488254 -0.510938 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.0275958 4.75202" pos="-0.0113 0.0132 3.0199" quat="0.706891 -0.201955 -0.677878 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.0275958 4.56274" pos="-0.0028 1.35155 3.0189" quat="0.70696 -0.00285987 -0.707248 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.0275958 4.14441" pos="-0.0551 -1.78175 3.01615" quat="0.706855 -0.00118621 -0.707357 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.0275958 4.37652" pos="0.1717 -1.5592 3.018" quat="0.706719 0.0348533 -0.706635 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.0275958 4.10872" pos="0.0027 1.7962 3.0151" quat="0.70721 -0.00221975 -0.707 0" type="capsule" />
    <geom name="frame_edge_13" class="visual" size="0.0275958 4.33948" pos="0.22695 1.5711 3.01855" quat="0.706923 -0.0387915 -0.706226 0" type="capsule" />
    <geom name="frame_edge_14" class="visual" size="0.0275958 1.78604" pos="4.10035 -0.0027 3.0165" quat="0.707621 0.706578 -0.00437161 0" type="capsule" />
    <geom name="frame_edge_15" class="visual" size="0.0275958 0.317758" pos="4.3161 -1.56615 3.02095" quat="0.705045 0.496688 -0.506174 0" type="capsule" />
    <geom name="frame_edge_16" class="visual" size="0.0275958 1.57827" pos="4.32715 0.21985 3.01835" quat="0.706109 -0.701456 -0.0967981 0" type="capsule" />
    <geom name="frame_edge_17" class="visual" size="0.0275958 0.317758" pos="4.33565 1.5582 3.01735" quat="0.703258 -0.503657 -0.501755 0" type="capsule" />
    <geom name="frame_edge_18" class="visual" size="0.0275958 1.33838" pos="4.5514 -0.00525 3.0218" quat="0.707371 0.706828 -0.00448914 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="-4.1995 -1.7748 3.0132" />
    <site name="anchor_2" class="anchor" pos="-4.6387 -1.3157 3.0079" />
    <site name="anchor_3" class="anchor" pos="-4.5655 1.37 3.017" />
    <site name="anchor_4" class="anchor" pos="-4.106 1.8091 3.0163" />
    <site name="anchor_5" class="anchor" pos="4.1114 1.7833 3.0139" />
    <site name="anchor_6" class="anchor" pos="4.5599 1.3331 3.0208" />
    <site name="anchor_7" class="anchor" pos="4.5429 -1.3436 3.0228" />
    <site name="anchor_8" class="anchor" pos="4.0893 -1.7887 3.0191" />
    <body name="swivel_1" pos="-4.1995 -1.7748 3.0132" mocap="true">
      <geom name="pulley_1" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_1" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_1" pos="-4.1995 -1.7748 -8.647633643055492" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_1" type="slide" armature="169.66666666666666" />
      <site name="spool_1" size="0.0735888" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_2" pos="-4.6387 -1.3157 3.0079" mocap="true">
      <geom name="pulley_2" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_2" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_2" pos="-4.6387 -1.3157 -8.652933643055492" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_2" type="slide" armature="169.66666666666666" />
      <site name="spool_2" size="0.0735888" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_3" pos="-4.5655 1.37 3.017" mocap="true">
      <geom name="pulley_3" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_3" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_3" pos="-4.5655 1.37 -8.643833643055492" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_3" type="slide" armature="169.66666666666666" />
      <site name="spool_3" size="0.0735888" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_4" pos="-4.106 1.8091 3.0163" mocap="true">
      <geom name="pulley_4" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_4" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_4" pos="-4.106 1.8091 -8.644533643055492" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_4" type="slide" armature="169.66666666666666" />
      <site name="spool_4" size="0.0735888" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_5" pos="4.1114 1.7833 3.0139" mocap="true">
      <geom name="pulley_5" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_5" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_5" pos="4.1114 1.7833 -8.646933643055492" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_5" type="slide" armature="169.66666666666666" />
      <site name="spool_5" size="0.0735888" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_6" pos="4.5599 1.3331 3.0208" mocap="true">
      <geom name="pulley_6" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_6" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_6" pos="4.5599 1.3331 -8.640033643055492" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_6" type="slide" armature="169.66666666666666" />
      <site name="spool_6" size="0.0735888" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_7" pos="4.5429 -1.3436 3.0228" mocap="true">
      <geom name="pulley_7" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_7" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_7" pos="4.5429 -1.3436 -8.638033643055492" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_7" type="slide" armature="169.66666666666666" />
      <site name="spool_7" size="0.0735888" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_8" pos="4.0893 -1.7887 3.0191" mocap="true">
      <geom name="pulley_8" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_8" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_8" pos="4.0893 -1.7887 -8.641733643055492" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_8" type="slide" armature="169.66666666666666" />
      <site name="spool_8" size="0.0735888" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="platform">
      <inertial pos="0 0 0.2" mass="5" diaginertia="2 3 4" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="0.25 0.25 0.25" pos="0 0 0.25" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.0367944" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="0.25 -0.25 0" />
      <site name="attachment_2" class="attachment" pos="-0.25 0.17 0.5" />
      <site name="attachment_3" class="attachment" pos="-0.25 -0.13 0" />
      <site name="attachment_4" class="attachment" pos="0.25 0.17 0.5" />
      <site name="attachment_5" class="attachment" pos="-0.25 0.25 0" />
      <site name="attachment_6" class="attachment" pos="0.25 -0.17 0.5" />
      <site name="attachment_7" class="attachment" pos="0.25 0.13 0" />
      <site name="attachment_8" class="attachment" pos="-0.25 -0.17 0.5" />
    </body>
  </worldbody>
  <tendon>
    <spatial name="cable_1" class="cable" limited="true" range="0 16.804177632248198" solreflimit="0.002" springlength="-1">
      <site site="spool_1" />
      <geom geom="pulley_1" sidesite="pulley_side_1" />
      <site site="attachment_1" />
    </spatial>
    <spatial name="cable_2" class="cable" limited="true" range="0 16.565315158975285" solreflimit="0.002" springlength="-1">
      <site site="spool_2" />
      <geom geom="pulley_2" sidesite="pulley_side_2" />
      <site site="attachment_2" />
    </spatial>
    <spatial name="cable_3" class="cable" limited="true" range="0 16.681599447960068" solreflimit="0.002" springlength="-1">
      <site site="spool_3" />
      <geom geom="pulley_3" sidesite="pulley_side_3" />
      <site site="attachment_3" />
    </spatial>
    <spatial name="cable_4" class="cable" limited="true" range="0 16.587694507920215" solreflimit="0.002" springlength="-1">
      <site site="spool_4" />
      <geom geom="pulley_4" sidesite="pulley_side_4" />
      <site site="attachment_4" />
    </spatial>
    <spatial name="cable_5" class="cable" limited="true" range="0 16.73031576354178" solreflimit="0.002" springlength="-1">
      <site site="spool_5" />
      <geom geom="pulley_5" sidesite="pulley_side_5" />
      <site site="attachment_5" />
    </spatial>
    <spatial name="cable_6" class="cable" limited="true" range="0 16.503517991443886" solreflimit="0.002" springlength="-1">
      <site site="spool_6" />
      <geom geom="pulley_6" sidesite="pulley_side_6" />
      <site site="attachment_6" />
    </spatial>
    <spatial name="cable_7" class="cable" limited="true" range="0 16.656392830659005" solreflimit="0.002" springlength="-1">
      <site site="spool_7" />
      <geom geom="pulley_7" sidesite="pulley_side_7" />
      <site site="attachment_7" />
    </spatial>
    <spatial name="cable_8" class="cable" limited="true" range="0 16.566777129391806" solreflimit="0.002" springlength="-1">
      <site site="spool_8" />
      <geom geom="pulley_8" sidesite="pulley_side_8" />
      <site site="attachment_8" />
    </spatial>
  </tendon>
  <actuator>
    <general name="winch_1" joint="winch_1" gear="-333.3333333333333" />
    <general name="winch_2" joint="winch_2" gear="-333.3333333333333" />
    <general name="winch_3" joint="winch_3" gear="-333.3333333333333" />
    <general name="winch_4" joint="winch_4" gear="-333.3333333333333" />
    <general name="winch_5" joint="winch_5" gear="-333.3333333333333" />
    <general name="winch_6" joint="winch_6" gear="-333.3333333333333" />
    <general name="winch_7" joint="winch_7" gear="-333.3333333333333" />
    <general name="winch_8" joint="winch_8" gear="-333.3333333333333" />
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
    <numeric name="cablesim_winch_radius" size="1" data="0.003" />
    <numeric name="cablesim_winch_inertia" size="1" data="0.001527" />
    <numeric name="cablesim_winch_damping" size="1" data="0" />
    <numeric name="cablesim_spool_offset" size="1" data="11.660833643055492" />
    <numeric name="cablesim_reference_length" size="8" data="5.143343989192708 4.904481515919794 5.020765804904575 4.9268608648647225 5.069482120486287 4.842684348388396 4.995559187603512 4.905943486336313" />
    <numeric name="cablesim_tension_min" size="8" data="0 0 0 0 0 0 0 0" />
    <numeric name="cablesim_tension_max" size="8" data="720 720 720 720 720 720 720 720" />
    <text name="cablesim_drive" data="slack_pulley" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="-3.17214829086563e-06 -1.950407990290925e-06 -1.7033521407390704e-07 -2.3907372758577852e-06 -3.5271860869905894e-06 -2.182972798901171e-06 -1.9895394005652398e-07 -2.123384580885204e-06 0 0 1.2 1 0 0 0" mquat="0.9864062016385422 0 0 0.16432530349591218 0.9867108768418912 0 0 0.1624858317574377 0.9860445330849432 0 0 -0.16648176708966153 0.9838528864332519 0 0 -0.17897904306638437 -0.16822879873276889 0 0 0.9857479755378297 -0.1669966119069985 0 0 0.9859574694740049 0.1645787190358643 0 0 0.9863639517138256 0.17757557170946212 0 0 0.9841071670971905" ctrl="0.09210706912137716 0.0584661217781682 0.004712015128972382 0.06094222106816523 0.09130379069792287 0.05776719229767105 0.00599602902914188 0.061962588588049414" />
  </keyframe>
</mujoco>
