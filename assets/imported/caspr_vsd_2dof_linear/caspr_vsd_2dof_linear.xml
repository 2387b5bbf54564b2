<!-- caspr_vsd_2dof_linear: built by `cablesim robot build` from robots/imported/caspr_vsd_2dof_linear.toml; see README.md. -->
<mujoco model="caspr_vsd_2dof_linear">
  <compiler angle="radian" />
  <option timestep="0.001" integrator="RK4" />
  <size nkey="1" />
  <default>
    <default class="cable">
      <tendon rgba="0.9 0.6 0.1 1" />
    </default>
    <default class="anchor">
      <site size="0.009 0 0" rgba="0.8 0.1 0.1 1" />
    </default>
    <default class="attachment">
      <site size="0.0045 0 0" rgba="0.1 0.6 0.1 1" />
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 1" density="0" />
    </default>
  </default>
  <worldbody>
    <geom name="frame_edge_1" class="visual" size="0.00225 0.375" pos="0 0.375 0" quat="0.707107 0.707107 0 0" type="capsule" />
    <geom name="frame_edge_2" class="visual" size="0.00225 0.235" pos="0.235 0 0" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_3" class="visual" size="0.00225 0.235" pos="0.235 0.75 0" quat="0.707107 0 -0.707107 0" type="capsule" />
    <geom name="frame_edge_4" class="visual" size="0.00225 0.375" pos="0.47 0.375 0" quat="0.707107 0.707107 0 0" type="capsule" />
    <site name="anchor_1" class="anchor" />
    <site name="anchor_2" class="anchor" pos="0.47 0 0" />
    <site name="anchor_3" class="anchor" pos="0.47 0.75 0" />
    <site name="anchor_4" class="anchor" pos="0 0.75 0" />
    <body name="winch_1" pos="-0.5098260594521776 -0.8135522225300706 0" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_1" type="slide" armature="0.25" damping="2.5" axis="0.5310141260290345 0.8473629670676083 -0" />
      <site name="spool_1" size="0.006" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="winch_2" pos="0.9798260594521776 -0.8135522225300706 0" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_2" type="slide" armature="0.25" damping="2.5" axis="-0.5310141260290345 0.8473629670676083 -0" />
      <site name="spool_2" size="0.006" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="winch_3" pos="0.9798260594521776 1.5635522225300706 0" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_3" type="slide" armature="0.25" damping="2.5" axis="-0.5310141260290345 -0.8473629670676083 -0" />
      <site name="spool_3" size="0.006" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="winch_4" pos="-0.5098260594521776 1.5635522225300706 0" gravcomp="1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12" />
      <joint name="winch_4" type="slide" armature="0.25" damping="2.5" axis="0.5310141260290345 -0.8473629670676083 -0" />
      <site name="spool_4" size="0.006" rgba="0.2 0.7 0.2 1" />
    </body>
    <body name="platform">
      <inertial pos="0 0 0" mass="1" diaginertia="0.004 0.004 0.004" />
      <joint name="platform_x" type="slide" axis="1 0 0" />
      <joint name="platform_y" type="slide" axis="0 1 0" />
      <geom name="platform_body" class="visual" size="0.0075 0.0075 0.0075" type="box" rgba="0.2 0.4 0.8 1" />
      <site name="platform_center" size="0.003" rgba="1 1 1 1" />
      <site name="attachment_1" class="attachment" />
      <site name="attachment_2" class="attachment" />
      <site name="attachment_3" class="attachment" />
      <site name="attachment_4" class="attachment" />
    </body>
  </worldbody>
  <tendon>
    <spatial name="cable_1" class="cable" stiffness="13000" springlength="0 1.4026482968015288">
      <site site="spool_1" />
      <site site="anchor_1" />
      <site site="attachment_1" />
    </spatial>
    <spatial name="cable_2" class="cable" stiffness="13000" springlength="0 1.4026482968015288">
      <site site="spool_2" />
      <site site="anchor_2" />
      <site site="attachment_2" />
    </spatial>
    <spatial name="cable_3" class="cable" stiffness="13000" springlength="0 1.4026482968015288">
      <site site="spool_3" />
      <site site="anchor_3" />
      <site site="attachment_3" />
    </spatial>
    <spatial name="cable_4" class="cable" stiffness="13000" springlength="0 1.4026482968015288">
      <site site="spool_4" />
      <site site="anchor_4" />
      <site site="attachment_4" />
    </spatial>
  </tendon>
  <actuator>
    <general name="winch_1" joint="winch_1" gear="50" />
    <general name="winch_2" joint="winch_2" gear="50" />
    <general name="winch_3" joint="winch_3" gear="50" />
    <general name="winch_4" joint="winch_4" gear="50" />
  </actuator>
  <custom>
    <numeric name="cablesim_winch_radius" size="1" data="0.02" />
    <numeric name="cablesim_winch_inertia" size="1" data="0.0001" />
    <numeric name="cablesim_winch_damping" size="1" data="0.001" />
    <numeric name="cablesim_spool_offset" size="1" data="0.9600988645343524" />
    <numeric name="cablesim_reference_length" size="4" data="0.44254943226717625 0.44254943226717625 0.44254943226717625 0.44254943226717625" />
    <numeric name="cablesim_tension_min" size="4" data="3 3 3 3" />
    <numeric name="cablesim_tension_max" size="4" data="80 80 80 80" />
    <text name="cablesim_drive" data="elastic_winch" />
    <text name="cablesim_task" data="planar_translational" />
  </custom>
  <keyframe>
    <key name="home" qpos="-0.003192307692307692 -0.003192307692307692 -0.003192307692307692 -0.003192307692307692 0.235 0.375" ctrl="-0.8300000000000001 -0.8300000000000001 -0.8300000000000001 -0.8300000000000001" />
  </keyframe>
</mujoco>
