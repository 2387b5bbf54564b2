<!--
  Cable-direct-driven robot with passive SCARA support (Trevisani, Gallina & Williams, 2006).
  Unilateral-cable model (drive "slack_pulley"): the cables can go slack but not stretch (beyond the
  softness of the tendon limit). See README.md for every parameter, its source and the accuracy this
  variant costs against the rigid model (cddr_scara.xml).

  Frame {0} is the world frame, at the centroid of the 1.1 m x 0.7 m base rectangle; the robot moves
  in the plane z = 0. Cables are numbered counter-clockwise from A1 = (-L_B/2, -L_A/2), as in
  eqs. (2)-(4) of the paper: A2 = (L_B/2, -L_A/2), A3 = (L_B/2, L_A/2), A4 = (-L_B/2, L_A/2).
-->
<mujoco model="cddr_scara_slack">
  <compiler angle="radian" autolimits="true"/>

  <!-- RK4 at 1 ms, as the rigid model: between limit engagements the motion is smooth. The accuracy
       of this variant is set by the softness of the tendon limit (solreflimit below), not by the
       integrator. Gravity along -z does no work (every hinge and slide axis is horizontal). -->
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>

  <custom>
    <text name="cablesim_drive" data="slack_pulley"/>
    <text name="cablesim_task" data="planar_translational"/>
    <!-- Table I: r = 9e-3 m, J = 8e-4 kg m^2, c = 0.01 N m s -->
    <numeric name="cablesim_winch_radius" data="0.009"/>
    <numeric name="cablesim_winch_inertia" data="0.0008"/>
    <numeric name="cablesim_winch_damping" data="0.01"/>
    <!-- d0: spool-to-anchor distance at zero pay-out; more than the largest pay-out inside the
         rectangle (diagonal - L0 = 0.652 m), so a spool never reaches its anchor. -->
    <numeric name="cablesim_spool_offset" data="1.0"/>
    <!-- L0 = sqrt((L_A/2)^2 + (L_B/2)^2): every cable's length with the end-effector at {0} (eq. 1) -->
    <numeric name="cablesim_reference_length"
             data="0.6519202405202649 0.6519202405202649 0.6519202405202649 0.6519202405202649"/>
  </custom>

  <default>
    <!-- Cable i = spool_i -> anchor_i -> attachment_i. Its MuJoCo length is (d0 - s_i) + L_i, with s_i
         the cable paid out by pulley i [m]; the limit d0 + L0 caps it, so L_i <= L0 + s_i: the cable
         cannot stretch past the length the pulley has paid out, but may be shorter (slack). The limit
         force is the tension. timeconstant 2 ms = 2 dt, the stiffest MuJoCo advises at this step;
         critically damped so that engaging a slack cable does not bounce. No tendon armature or
         damping here: a slack cable must not drag the pulley, so they act on the spool joint. -->
    <default class="cable">
      <tendon limited="true" range="0 1.6519202405202649" solreflimit="0.002 1" width="0.003"
              rgba="0.9 0.6 0.1 1"/>
    </default>
    <!-- Pulley i as a slide of the spool site along the spool -> anchor line: s = -r beta [m paid out].
         Armature J/r^2 [kg] and damping c/r^2 [N s/m] are the pulley's inertia and friction. -->
    <default class="spool">
      <joint type="slide" armature="9.876543209876544" damping="123.45679012345681"/>
      <site type="cylinder" size="0.02 0.01" rgba="0.3 0.3 0.3 1"/>
    </default>
    <default class="anchor">
      <site type="sphere" size="0.012" rgba="0.8 0.1 0.1 1"/>
    </default>
    <default class="attachment">
      <site type="sphere" size="0.006" rgba="0.1 0.6 0.1 1"/>
    </default>
    <!-- Geometry for display only: no collisions, and the bodies take their mass from <inertial>. -->
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" density="0" rgba="0.6 0.6 0.65 1"/>
    </default>
    <!-- Pulley torque [N m] on spool i. gear = -1/r: a positive torque winds the cable in (pulls the
         spool away from its anchor). +-20 N m is the paper's torque limit (Sec. 6); the model
         saturates the command like the real motors, and the analytic model clamps identically. -->
    <motor ctrllimited="true" ctrlrange="-20 20" gear="-111.11111111111111"/>
  </default>

  <worldbody>
    <!-- Base rectangle (display) and the cable exit points A_i. -->
    <geom name="frame_side_12" class="visual" type="capsule" size="0.008"
          fromto="-0.55 -0.35 0  0.55 -0.35 0"/>
    <geom name="frame_side_23" class="visual" type="capsule" size="0.008"
          fromto="0.55 -0.35 0  0.55 0.35 0"/>
    <geom name="frame_side_34" class="visual" type="capsule" size="0.008"
          fromto="0.55 0.35 0  -0.55 0.35 0"/>
    <geom name="frame_side_41" class="visual" type="capsule" size="0.008"
          fromto="-0.55 0.35 0  -0.55 -0.35 0"/>
    <site name="anchor_1" class="anchor" pos="-0.55 -0.35 0"/>
    <site name="anchor_2" class="anchor" pos="0.55 -0.35 0"/>
    <site name="anchor_3" class="anchor" pos="0.55 0.35 0"/>
    <site name="anchor_4" class="anchor" pos="-0.55 0.35 0"/>
    <!-- Spools, d0 = 1 m outside each anchor along x; each slide axis points from the spool to its
         anchor, so positive winch_i pays cable out. The spool bodies are massless (the pulley
         inertia is the joint armature). -->
    <body name="spool_body_1" pos="-1.55 -0.35 0">
      <joint name="winch_1" class="spool" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
      <site name="spool_1" class="spool"/>
    </body>
    <body name="spool_body_2" pos="1.55 -0.35 0">
      <joint name="winch_2" class="spool" axis="-1 0 0"/>
      <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
      <site name="spool_2" class="spool"/>
    </body>
    <body name="spool_body_3" pos="1.55 0.35 0">
      <joint name="winch_3" class="spool" axis="-1 0 0"/>
      <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
      <site name="spool_3" class="spool"/>
    </body>
    <body name="spool_body_4" pos="-1.55 0.35 0">
      <joint name="winch_4" class="spool" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
      <site name="spool_4" class="spool"/>
    </body>
    <geom name="scara_base" class="visual" type="cylinder" size="0.03 0.03" pos="0 -0.35 -0.11"/>

    <!-- Passive 2R SCARA as a kinematic tree based at {1} = (0, -L_A/2), the midpoint of side A1A2.
         A tree is exact (no loop-closure constraint, hence no constraint softness). Links: uniform
         slender bars, z1 = z2 = 0.49 m, M = 4.2 kg, I = M z^2/12 = 0.084035 kg m^2 about the centre
         (Table I); the axial inertia 4.2 (w^2 + h^2)/12 is that of the w x h section and plays no
         role, since every hinge is about z. Joints are frictionless, as in the paper (Sec. 4.3).
         The bars are drawn below the plane of motion (link 1 lowest) so that they do not hide the
         cables; the dynamics keeps every centre of mass in the plane z = 0. -->
    <body name="scara_link_1" pos="0 -0.35 0">
      <joint name="scara_shoulder" type="hinge" axis="0 0 1"/>
      <inertial pos="0.245 0 0" mass="4.2" diaginertia="0.00422415 0.084035 0.084035"/>
      <geom name="scara_link_1_bar" class="visual" type="box" size="0.245 0.0315 0.02"
            pos="0.245 0 -0.09"/>
      <body name="scara_link_2" pos="0.49 0 0">
        <joint name="scara_elbow" type="hinge" axis="0 0 1"/>
        <inertial pos="0.245 0 0" mass="4.2" diaginertia="0.00422415 0.084035 0.084035"/>
        <geom name="scara_link_2_bar" class="visual" type="box" size="0.245 0.0315 0.02"
              pos="0.245 0 -0.045" rgba="0.5 0.5 0.6 1"/>
        <geom name="scara_elbow_pin" class="visual" type="cylinder" size="0.012 0.045"
              pos="0 0 -0.07"/>
        <!-- End-effector point carrying the 20 kg payload. The wrist hinge lets the cables translate it
             without twisting link 2: no torque acts on it (its centre of mass and all attachments lie
             on the hinge axis), so its tiny inertia leaves the SCARA and cable dynamics unchanged. -->
        <body name="platform" pos="0.49 0 0">
          <joint name="scara_wrist" type="hinge" axis="0 0 1"/>
          <inertial pos="0 0 0" mass="20" diaginertia="1e-4 1e-4 1e-4"/>
          <geom name="platform_payload" class="visual" type="sphere" size="0.03"
                rgba="0.2 0.3 0.8 1"/>
          <geom name="scara_wrist_pin" class="visual" type="cylinder" size="0.01 0.025"
                pos="0 0 -0.025"/>
          <site name="platform_center" type="sphere" size="0.004" rgba="1 1 1 1"/>
          <site name="attachment_1" class="attachment"/>
          <site name="attachment_2" class="attachment"/>
          <site name="attachment_3" class="attachment"/>
          <site name="attachment_4" class="attachment"/>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <spatial name="cable_1" class="cable">
      <site site="spool_1"/>
      <site site="anchor_1"/>
      <site site="attachment_1"/>
    </spatial>
    <spatial name="cable_2" class="cable">
      <site site="spool_2"/>
      <site site="anchor_2"/>
      <site site="attachment_2"/>
    </spatial>
    <spatial name="cable_3" class="cable">
      <site site="spool_3"/>
      <site site="anchor_3"/>
      <site site="attachment_3"/>
    </spatial>
    <spatial name="cable_4" class="cable">
      <site site="spool_4"/>
      <site site="anchor_4"/>
      <site site="attachment_4"/>
    </spatial>
  </tendon>

  <actuator>
    <motor name="winch_1" joint="winch_1"/>
    <motor name="winch_2" joint="winch_2"/>
    <motor name="winch_3" joint="winch_3"/>
    <motor name="winch_4" joint="winch_4"/>
  </actuator>

  <!-- Cable tension [N]: the force of the tendon limit, >= 0, zero while the cable is slack. -->
  <sensor>
    <tendonlimitfrc name="cable_1_tension" tendon="cable_1"/>
    <tendonlimitfrc name="cable_2_tension" tendon="cable_2"/>
    <tendonlimitfrc name="cable_3_tension" tendon="cable_3"/>
    <tendonlimitfrc name="cable_4_tension" tendon="cable_4"/>
  </sensor>

  <!-- End-effector at {0} (all pulley angles zero, eq. 1), SCARA on the "elbow right" branch
       (relative elbow angle +2.411 rad, elbow at x > 0), at rest. The wrist angle makes the platform
       frame parallel to the world frame. Zero pay-out: every cable exactly taut (L_i = L0). -->
  <keyframe>
    <key name="home" qpos="0 0 0 0 0.36520722129036676 2.4111782110090596 -2.7763854322994264"/>
  </keyframe>
</mujoco>
