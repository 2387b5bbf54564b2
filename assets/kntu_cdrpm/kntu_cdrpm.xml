<!--
  KNTU cable-driven redundant parallel manipulator (CDRPM): a cube platform held by eight
  force-controlled cables inside a rectangular frame (seed paper 002, Table I). Drive "force";
  see README.md for every parameter and its source.

  The world frame is the paper's frame A: origin O at the centroid of the fixed frame, z up. The
  platform frame B has its origin G at the cube's centroid. Cable i runs from the frame vertex A_i
  to the platform vertex B_i with the same sign pattern (sx, sy, sz):
      A_i = (sx f_a, sy f_b, sz f_h),  B_i = (sx C, sy C, sz C),  f_a = 1, f_b = 1.5, f_h = 2, C = 0.1 m.
  Numbering: cables 1-4 on the top face (sz = +1), 5-8 on the bottom face (sz = -1), each face
  counter-clockwise seen from above starting at (+x, +y):
      1 (+,+,+)  2 (-,+,+)  3 (-,-,+)  4 (+,-,+)  5 (+,+,-)  6 (-,+,-)  7 (-,-,-)  8 (+,-,-)
  so cable i + 4 lies directly below cable i.
-->
<mujoco model="kntu_cdrpm">
  <compiler angle="radian" autolimits="true"/>

  <!-- RK4 at 1 ms. With force-controlled rigid cables the platform is a smooth ODE (no contacts, no
       constraints, no stiff springs). Its fastest motion is the rotational oscillation under the
       cable tensions, ~58 rad/s at 100 N per cable (~110 steps per period; RK4 is stable to
       omega dt < 2.8, i.e. up to ~8000 N per cable): RK4's error (omega dt)^4 ~ 1e-5 of the
       motion keeps the 2 s agreement with the analytic model near 1e-8 rad and 1e-11 m, far
       below 1e-6; Euler and implicitfast are first order and miss it. 1 ms is also the control
       period: tensions are held over one step (zero-order hold). Gravity -z: the paper's
       free-fall, oscillation and closed-loop tests have it on. -->
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>

  <custom>
    <text name="cablesim_drive" data="force"/>
    <text name="cablesim_task" data="spatial"/>
    <!-- Table I: rho = 0.007 kg/m, the cable's mass per unit length (read by CableInertia) -->
    <numeric name="cablesim_cable_density" data="0.007"/>
  </custom>

  <default>
    <!-- Massless inextensible cable: no stiffness, damping or armature. The cable's own inertia is
         the rod model of cablesim.cable_inertia, applied at run time. -->
    <default class="cable">
      <tendon width="0.006" rgba="0.9 0.6 0.1 1"/>
    </default>
    <default class="anchor">
      <site type="sphere" size="0.03" rgba="0.8 0.1 0.1 1"/>
    </default>
    <default class="attachment">
      <site type="sphere" size="0.012" rgba="0.1 0.6 0.1 1"/>
    </default>
    <!-- Geometry for display only: no collisions, and the bodies take their mass from <inertial>. -->
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" density="0" rgba="0.6 0.6 0.65 1"/>
    </default>
    <!-- ctrl = cable tension [N]. gear = -1: a positive command pulls (shortens the tendon).
         0..1000 N: a cable cannot push; 1000 N is 20 times the platform's weight, a generous winch
         rating that never binds in the paper's tests (all 100 N). No actuatorfrcrange on the tendons:
         it would clamp the scalar force before the gear sign (with gear -1 it would have to be
         "0 Tmax"), and the ctrlrange already bounds it. -->
    <motor ctrllimited="true" ctrlrange="0 1000" gear="-1"/>
  </default>

  <worldbody>
    <!-- Fixed frame edges (display): a 2 x 3 x 4 m box, half-dimensions f_a x f_b x f_h. -->
    <geom name="frame_edge_12" class="visual" type="capsule" size="0.015" fromto="1 1.5 2  -1 1.5 2"/>
    <geom name="frame_edge_23" class="visual" type="capsule" size="0.015" fromto="-1 1.5 2  -1 -1.5 2"/>
    <geom name="frame_edge_34" class="visual" type="capsule" size="0.015" fromto="-1 -1.5 2  1 -1.5 2"/>
    <geom name="frame_edge_41" class="visual" type="capsule" size="0.015" fromto="1 -1.5 2  1 1.5 2"/>
    <geom name="frame_edge_56" class="visual" type="capsule" size="0.015" fromto="1 1.5 -2  -1 1.5 -2"/>
    <geom name="frame_edge_67" class="visual" type="capsule" size="0.015" fromto="-1 1.5 -2  -1 -1.5 -2"/>
    <geom name="frame_edge_78" class="visual" type="capsule" size="0.015" fromto="-1 -1.5 -2  1 -1.5 -2"/>
    <geom name="frame_edge_85" class="visual" type="capsule" size="0.015" fromto="1 -1.5 -2  1 1.5 -2"/>
    <geom name="frame_edge_15" class="visual" type="capsule" size="0.015" fromto="1 1.5 2  1 1.5 -2"/>
    <geom name="frame_edge_26" class="visual" type="capsule" size="0.015" fromto="-1 1.5 2  -1 1.5 -2"/>
    <geom name="frame_edge_37" class="visual" type="capsule" size="0.015" fromto="-1 -1.5 2  -1 -1.5 -2"/>
    <geom name="frame_edge_48" class="visual" type="capsule" size="0.015" fromto="1 -1.5 2  1 -1.5 -2"/>

    <!-- Cable exit points A_i: the frame vertices (the paper's a_i). -->
    <site name="anchor_1" class="anchor" pos="1 1.5 2"/>
    <site name="anchor_2" class="anchor" pos="-1 1.5 2"/>
    <site name="anchor_3" class="anchor" pos="-1 -1.5 2"/>
    <site name="anchor_4" class="anchor" pos="1 -1.5 2"/>
    <site name="anchor_5" class="anchor" pos="1 1.5 -2"/>
    <site name="anchor_6" class="anchor" pos="-1 1.5 -2"/>
    <site name="anchor_7" class="anchor" pos="-1 -1.5 -2"/>
    <site name="anchor_8" class="anchor" pos="1 -1.5 -2"/>

    <!-- Moving platform: its body frame is the paper's frame B (origin G at the centroid). -->
    <body name="platform" pos="0 0 0">
      <freejoint name="platform_free"/>
      <!-- Table I: M = 5 kg, I = 0.033 kg m^2 about each axis (a solid 0.2 m cube of 5 kg has
           M (2C)^2 / 6 = 0.0333 kg m^2). Centre of mass at G. -->
      <inertial pos="0 0 0" mass="5" diaginertia="0.033 0.033 0.033"/>
      <geom name="platform_cube" class="visual" type="box" size="0.1 0.1 0.1" rgba="0.2 0.4 0.8 1"/>
      <site name="platform_center" type="sphere" size="0.01" rgba="1 1 1 1"/>

      <!-- Cable attachment points B_i: the cube's vertices (the paper's b_i in frame B). -->
      <site name="attachment_1" class="attachment" pos="0.1 0.1 0.1"/>
      <site name="attachment_2" class="attachment" pos="-0.1 0.1 0.1"/>
      <site name="attachment_3" class="attachment" pos="-0.1 -0.1 0.1"/>
      <site name="attachment_4" class="attachment" pos="0.1 -0.1 0.1"/>
      <site name="attachment_5" class="attachment" pos="0.1 0.1 -0.1"/>
      <site name="attachment_6" class="attachment" pos="-0.1 0.1 -0.1"/>
      <site name="attachment_7" class="attachment" pos="-0.1 -0.1 -0.1"/>
      <site name="attachment_8" class="attachment" pos="0.1 -0.1 -0.1"/>

      <!-- Cable-mass carriers: point masses welded at B_i. The rod model of cable i is a point mass
           rho L_i / 3 at B_i plus velocity-dependent forces (cablesim.cable_inertia); the mass
           changes with L_i, so CableInertia writes it before each step. Without CableInertia they
           weigh nothing (mass 0, no geom) and the cables are massless. The explicit zero-mass
           inertial puts each carrier's centre of mass on B_i (without one, MuJoCo 4.0.1 places the
           inertial frame of a massless body off its origin). gravcomp = 1 cancels
           their weight: the paper neglects the cables' weight, and CableInertia applies the rod's
           own weight explicitly when asked to. -->
      <body name="cable_mass_1" pos="0.1 0.1 0.1" gravcomp="1">
        <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
      </body>
      <body name="cable_mass_2" pos="-0.1 0.1 0.1" gravcomp="1">
        <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
      </body>
      <body name="cable_mass_3" pos="-0.1 -0.1 0.1" gravcomp="1">
        <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
      </body>
      <body name="cable_mass_4" pos="0.1 -0.1 0.1" gravcomp="1">
        <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
      </body>
      <body name="cable_mass_5" pos="0.1 0.1 -0.1" gravcomp="1">
        <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
      </body>
      <body name="cable_mass_6" pos="-0.1 0.1 -0.1" gravcomp="1">
        <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
      </body>
      <body name="cable_mass_7" pos="-0.1 -0.1 -0.1" gravcomp="1">
        <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
      </body>
      <body name="cable_mass_8" pos="0.1 -0.1 -0.1" gravcomp="1">
        <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
      </body>
    </body>
  </worldbody>

  <!-- Straight cables A_i -> B_i: the tendon length is the paper's L_i (eq. 3). -->
  <tendon>
    <spatial name="cable_1" class="cable"><site site="anchor_1"/><site site="attachment_1"/></spatial>
    <spatial name="cable_2" class="cable"><site site="anchor_2"/><site site="attachment_2"/></spatial>
    <spatial name="cable_3" class="cable"><site site="anchor_3"/><site site="attachment_3"/></spatial>
    <spatial name="cable_4" class="cable"><site site="anchor_4"/><site site="attachment_4"/></spatial>
    <spatial name="cable_5" class="cable"><site site="anchor_5"/><site site="attachment_5"/></spatial>
    <spatial name="cable_6" class="cable"><site site="anchor_6"/><site site="attachment_6"/></spatial>
    <spatial name="cable_7" class="cable"><site site="anchor_7"/><site site="attachment_7"/></spatial>
    <spatial name="cable_8" class="cable"><site site="anchor_8"/><site site="attachment_8"/></spatial>
  </tendon>

  <!-- Force-controlled cables: ctrl = tension tau_i [N] (the paper's tau_Ai, eq. 29). -->
  <actuator>
    <motor name="cable_1" tendon="cable_1"/>
    <motor name="cable_2" tendon="cable_2"/>
    <motor name="cable_3" tendon="cable_3"/>
    <motor name="cable_4" tendon="cable_4"/>
    <motor name="cable_5" tendon="cable_5"/>
    <motor name="cable_6" tendon="cable_6"/>
    <motor name="cable_7" tendon="cable_7"/>
    <motor name="cable_8" tendon="cable_8"/>
  </actuator>

  <!-- home: the platform at the frame's centroid, identity orientation, at rest; the symmetric pose
       of the paper's static-balance test. -->
  <keyframe>
    <key name="home" qpos="0 0 0 1 0 0 0" qvel="0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
