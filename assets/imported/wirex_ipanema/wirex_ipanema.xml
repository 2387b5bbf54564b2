<!-- wirex_ipanema: built by `cablesim robot build` from robots/imported/wirex_ipanema.toml; see README.md. -->
<mujoco model="wirex_ipanema">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon width="0.016" rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.048 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.024 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.012 1" pos="-2 -1.5 1" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.012 1.5" pos="-2 0 0" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.012 2" pos="0 -1.5 0" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.012 1.5" pos="-2 0 2" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_5" class="visual" size="0.012 2" pos="0 -1.5 2" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_6" class="visual" size="0.012 1" pos="-2 1.5 1" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_7" class="visual" size="0.012 2" pos="0 1.5 0" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_8" class="visual" size="0.012 2" pos="0 1.5 2" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_9" class="visual" size="0.012 1" pos="2 -1.5 1" quat="0 1 0 0" type="capsule" />
    <geom name="frame_edge_10" class="visual" size="0.012 1.5" pos="2 0 0" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_11" class="visual" size="0.012 1.5" pos="2 0 2" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_12" class="visual" size="0.012 1" pos="2 1.5 1" quat="0 1 0 0" type="capsule" />
    <site name="anchor_1" class="anchor" pos="-2 1.5 2" />
    <site name="anchor_2" class="anchor" pos="2 1.5 2" />
    <site name="anchor_3" class="anchor" pos="2 -1.5 2" />
    <site name="anchor_4" class="anchor" pos="-2 -1.5 2" />
    <site name="anchor_5" class="anchor" pos="-2 1.5 0" />
    <site name="anchor_6" class="anchor" pos="2 1.5 0" />
    <site name="anchor_7" class="anchor" pos="2 -1.5 0" />
    <site name="anchor_8" class="anchor" pos="-2 -1.5 0" />
    <body name="swivel_1" pos="-2 1.5 2" mocap="true">
      <geom name="pulley_1" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_1" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_1" pos="-2 1.5 -3.9548704346192753" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_1" type="slide" armature="1.3742999999999999" />
      <site name="spool_1" size="0.032" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_2" pos="2 1.5 2" mocap="true">
      <geom name="pulley_2" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_2" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_2" pos="2 1.5 -3.9548704346192753" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_2" type="slide" armature="1.3742999999999999" />
      <site name="spool_2" size="0.032" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_3" pos="2 -1.5 2" mocap="true">
      <geom name="pulley_3" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_3" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_3" pos="2 -1.5 -3.9548704346192753" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_3" type="slide" armature="1.3742999999999999" />
      <site name="spool_3" size="0.032" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_4" pos="-2 -1.5 2" mocap="true">
      <geom name="pulley_4" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_4" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_4" pos="-2 -1.5 -3.9548704346192753" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_4" type="slide" armature="1.3742999999999999" />
      <site name="spool_4" size="0.032" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_5" pos="-2 1.5 0" mocap="true">
      <geom name="pulley_5" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_5" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_5" pos="-2 1.5 -5.954870434619275" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_5" type="slide" armature="1.3742999999999999" />
      <site name="spool_5" size="0.032" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_6" pos="2 1.5 0" mocap="true">
      <geom name="pulley_6" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_6" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_6" pos="2 1.5 -5.954870434619275" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_6" type="slide" armature="1.3742999999999999" />
      <site name="spool_6" size="0.032" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_7" pos="2 -1.5 0" mocap="true">
      <geom name="pulley_7" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_7" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_7" pos="2 -1.5 -5.954870434619275" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_7" type="slide" armature="1.3742999999999999" />
      <site name="spool_7" size="0.032" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="swivel_8" pos="-2 -1.5 0" mocap="true">
      <geom name="pulley_8" class="visual" size="0.1 0.015" pos="0.1 0 0" quat="0.707107 0.707107 0 0" type="cylinder" rgba="0.3 0.3 0.35 1" />
      <site name="pulley_side_8" size="0.001" pos="0.1 0 0.2" />
    </body>
    <body name="winch_8" pos="-2 -1.5 -5.954870434619275" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_8" type="slide" armature="1.3742999999999999" />
      <site name="spool_8" size="0.032" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="platform">
      <inertial pos="0 0 0" mass="25" diaginertia="14 14 14" />
      <joint name="platform_free" type="free" />
      <geom name="platform_body" class="visual" size="0.06 0.06 0.04" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.016" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" pos="-0.06 0.06 0" />
      <site name="attachment_2" class="attachment" pos="0.06 0.06 0" />
      <site name="attachment_3" class="attachment" pos="0.06 -0.06 0" />
      <site name="attachment_4" class="attachment" pos="-0.06 -0.06 0" />
      <site name="attachment_5" class="attachment" pos="-0.06 0.06 0" />
      <site name="attachment_6" class="attachment" pos="0.06 0.06 0" />
      <site name="attachment_7" class="attachment" pos="0.06 -0.06 0" />
      <site name="attachment_8" class="attachment" pos="-0.06 -0.06 0" />
    </body>
  </worldbody>
  <tendon>
    <spatial name="cable_1" class="cable" limited="true" range="0 8.677387495720648" solreflimit="0.002" springlength="-1">
      <site site="spool_1" />
      <geom geom="pulley_1" sidesite="pulley_side_1" />
      <site site="attachment_1" />
    </spatial>
    <spatial name="cable_2" class="cable" limited="true" range="0 8.677387495720648" solreflimit="0.002" springlength="-1">
      <site site="spool_2" />
      <geom geom="pulley_2" sidesite="pulley_side_2" />
      <site site="attachment_2" />
    </spatial>
    <spatial name="cable_3" class="cable" limited="true" range="0 8.677387495720648" solreflimit="0.002" springlength="-1">
      <site site="spool_3" />
      <geom geom="pulley_3" sidesite="pulley_side_3" />
      <site site="attachment_3" />
    </spatial>
    <spatial name="cable_4" class="cable" limited="true" range="0 8.677387495720648" solreflimit="0.002" springlength="-1">
      <site site="spool_4" />
      <geom geom="pulley_4" sidesite="pulley_side_4" />
      <site site="attachment_4" />
    </spatial>
    <spatial name="cable_5" class="cable" limited="true" range="0 8.595868748013872" solreflimit="0.002" springlength="-1">
      <site site="spool_5" />
      <geom geom="pulley_5" sidesite="pulley_side_5" />
      <site site="attachment_5" />
    </spatial>
    <spatial name="cable_6" class="cable" limited="true" range="0 8.595868748013872" solreflimit="0.002" springlength="-1">
      <site site="spool_6" />
      <geom geom="pulley_6" sidesite="pulley_side_6" />
      <site site="attachment_6" />
    </spatial>
    <spatial name="cable_7" class="cable" limited="true" range="0 8.595868748013872" solreflimit="0.002" springlength="-1">
      <site site="spool_7" />
      <geom geom="pulley_7" sidesite="pulley_side_7" />
      <site site="attachment_7" />
    </spatial>
    <spatial name="cable_8" class="cable" limited="true" range="0 8.595868748013872" solreflimit="0.002" springlength="-1">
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
    <numeric name="cablesim_spool_offset" size="1" data="5.954870434619275" />
    <numeric name="cablesim_reference_length" size="8" data="2.722517061101372 2.722517061101372 2.722517061101372 2.722517061101372 2.6409983133945967 2.6409983133945967 2.6409983133945967 2.6409983133945967" />
    <numeric name="cablesim_tension_min" size="8" data="0 0 0 0 0 0 0 0" />
    <numeric name="cablesim_tension_max" size="8" data="720 720 720 720 720 720 720 720" />
    <text name="cablesim_drive" data="slack_pulley" />
    <text name="cablesim_task" data="spatial" />
  </custom>
  <keyframe>
    <key name="home" qpos="-0.0001333304751262286 -0.0001023673159774584 -0.0001023673159774584 -0.00013333047512622924 -0.00010481646615718793 -9.388034296155675e-05 -9.388034296155675e-05 -0.00010481646615718793 0 0 1 1 0 0 0" mquat="0.949465699192302 0 0 -0.31387081109474513 -0.3138708110947451 0 0 0.949465699192302 0.3138708110947451 0 0 0.949465699192302 0.949465699192302 0 0 0.31387081109474513 0.949465699192302 0 0 -0.31387081109474513 -0.3138708110947451 0 0 0.949465699192302 0.3138708110947451 0 0 0.949465699192302 0.949465699192302 0 0 0.31387081109474513" ctrl="13.599583241516745 13.599583241516743 13.599583241516743 13.599583241516745 10.66962149227694 10.669621492276939 10.669621492276939 10.66962149227694" />
  </keyframe>
</mujoco>
