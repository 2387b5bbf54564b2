<!--
  Planar cable robot with four elastic cables driven by winches
  (M. A. Khosravi, H. D. Taghirad, "Dynamic analysis and control of cable driven robots with elastic
  cables", Trans. CSME 35(4), 2011). Parameters and open choices: README.md next to this file.

  Axes: the platform moves in the world x-y plane and y is "up" for this robot, so gravity acts in
  the plane of motion (the paper's G(x)). Set model.opt.gravity to zero for a horizontal robot.
  Units: SI (m, kg, s, N, N·m, rad).
-->
<mujoco model="planar_elastic">
  <compiler angle="radian" autolimits="true"/>

  <!-- RK4 at 1 ms: fourth order, so the slowest-to-fastest modes of this robot (periods of seconds)
       are integrated to ~1e-9 m against the equations of the paper; first-order Euler or
       implicitfast would leave ~1e-4 m (README, "Integrator"). -->
  <option timestep="0.001" integrator="RK4" gravity="0 -9.81 0"/>

  <custom>
    <text name="cablesim_drive" data="elastic_winch"/>
    <text name="cablesim_task" data="planar"/>
    <!-- paper §4: r = 0.1 m, Im = 40 kg·m², D = 15 N·m·s -->
    <numeric name="cablesim_winch_radius" data="0.1"/>
    <numeric name="cablesim_winch_inertia" data="40"/>
    <numeric name="cablesim_winch_damping" data="15"/>
    <!-- d0 = 8 m exceeds the largest pay-out that can still stretch a cable inside the frame
         (frame diagonal 14.14 m minus L0 6.80 m = 7.34 m), so the spool segment stays positive -->
    <numeric name="cablesim_spool_offset" data="8"/>
    <!-- L0: cable length with the platform at the frame centre, phi = 0 (paper eq. 4: q = 0 there) -->
    <numeric name="cablesim_reference_length"
             data="6.800357469108905 6.800357469108905 6.800357469108905 6.800357469108905"/>
  </custom>

  <default>
    <!-- Cables: K = 100 N/m (paper §4). Only passive stiffness with a two-value springlength
         "0 d0+L0_i" (a deadband), so the cable pulls when stretched and carries nothing when slack.
         No tendon damping: it would also act while slack, i.e. push. -->
    <default class="cable">
      <tendon stiffness="100" damping="0" width="0.02" rgba="0.95 0.6 0.1 1"/>
    </default>
    <default class="anchor">
      <site type="sphere" size="0.08" rgba="0.8 0.1 0.1 1"/>
    </default>
    <default class="attachment">
      <site type="sphere" size="0.03" rgba="0.1 0.3 0.9 1"/>
    </default>
    <!-- Geoms for looks only: no contacts, no mass (masses come from <inertial>). -->
    <default class="visual">
      <geom contype="0" conaffinity="0" mass="0" group="1" rgba="0.6 0.6 0.65 1"/>
    </default>
    <!-- Winch spool slide, in metres of cable paid out s = r q. The motor inertia and friction are
         reflected onto the slide: armature Im/r² = 4000 kg, damping D/r² = 1500 N·s/m, so that
         (Im/r²) s'' + (D/r²) s' - tau = u/r, i.e. paper eq. 14 times 1/r. -->
    <default class="winch">
      <joint type="slide" axis="0 0 1" armature="4000" damping="1500"/>
      <site type="sphere" size="0.05" rgba="0.2 0.7 0.2 1"/>
    </default>
  </default>

  <worldbody>
    <!-- Frame: a 10 m x 10 m square; anchors A_i at the corners, numbered counter-clockwise from
         the bottom left (y up). The paper gives no geometry; README explains the choice. -->
    <geom name="frame_bottom" class="visual" type="capsule" size="0.05" fromto="-5 -5 0 5 -5 0"/>
    <geom name="frame_right" class="visual" type="capsule" size="0.05" fromto="5 -5 0 5 5 0"/>
    <geom name="frame_top" class="visual" type="capsule" size="0.05" fromto="5 5 0 -5 5 0"/>
    <geom name="frame_left" class="visual" type="capsule" size="0.05" fromto="-5 5 0 -5 -5 0"/>
    <site name="anchor_1" class="anchor" pos="-5 -5 0"/>
    <site name="anchor_2" class="anchor" pos="5 -5 0"/>
    <site name="anchor_3" class="anchor" pos="5 5 0"/>
    <site name="anchor_4" class="anchor" pos="-5 5 0"/>

    <!-- Platform: m = 50 kg, Iz = 20 kg·m² (paper §4), centre of mass at the body origin, so the
         mass matrix is diag(m, m, Iz) and the platform has no Coriolis terms. Ixx, Iyy play no part
         (no rotation about x or y); they are set only to make a valid inertia. -->
    <body name="platform">
      <joint name="platform_x" type="slide" axis="1 0 0"/>
      <joint name="platform_y" type="slide" axis="0 1 0"/>
      <joint name="platform_yaw" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="50" diaginertia="12 12 20"/>
      <site name="platform_center" pos="0 0 0" size="0.02"/>
      <!-- a bar whose corners are the attachments: R_B = 0.3 m, theta_B = 200°, 340°, 20°, 160°
           (25° off each diagonal, alternately), so consecutive cables have moments of opposite
           sign and the four wrenches span the plane's wrench space with positive tensions -->
      <geom name="platform_bar" class="visual" type="box" size="0.2819077862357725 0.1026060429977006 0.03"
            rgba="0.25 0.35 0.8 1"/>
      <site name="attachment_1" class="attachment" pos="-0.2819077862357725 -0.1026060429977006 0"/>
      <site name="attachment_2" class="attachment" pos="0.2819077862357725 -0.1026060429977006 0"/>
      <site name="attachment_3" class="attachment" pos="0.2819077862357725 0.1026060429977006 0"/>
      <site name="attachment_4" class="attachment" pos="-0.2819077862357725 0.1026060429977006 0"/>
      <!-- A camera in the platform body: MJCF cannot add an element to a body of an included
           file, so the tracking camera lives here rather than in scene.xml. -->
      <camera name="track" mode="trackcom" pos="0 0 6" xyaxes="1 0 0 0 1 0"/>
    </body>

    <!-- Winches sit behind the frame plane: spool_i starts d0 = 8 m behind anchor_i and slides
         towards it by the pay-out s, so the spool->anchor segment of cable_i is d0 - s long.
         The slide is collinear with that segment (required for the tendon to see exactly -s), and
         perpendicular to gravity; gravcomp cancels the weight of the placeholder mass anyway, in
         case gravity is turned to another direction. The tiny mass only satisfies the compiler;
         the slide's inertia is the armature. -->
    <body name="winch_1" pos="-5 -5 -8" gravcomp="1">
      <joint name="winch_1" class="winch"/>
      <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
      <site name="spool_1" class="winch"/>
      <geom name="spool_1" class="visual" type="cylinder" size="0.15 0.05" rgba="0.2 0.7 0.2 1"/>
    </body>
    <body name="winch_2" pos="5 -5 -8" gravcomp="1">
      <joint name="winch_2" class="winch"/>
      <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
      <site name="spool_2" class="winch"/>
      <geom name="spool_2" class="visual" type="cylinder" size="0.15 0.05" rgba="0.2 0.7 0.2 1"/>
    </body>
    <body name="winch_3" pos="5 5 -8" gravcomp="1">
      <joint name="winch_3" class="winch"/>
      <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
      <site name="spool_3" class="winch"/>
      <geom name="spool_3" class="visual" type="cylinder" size="0.15 0.05" rgba="0.2 0.7 0.2 1"/>
    </body>
    <body name="winch_4" pos="-5 5 -8" gravcomp="1">
      <joint name="winch_4" class="winch"/>
      <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>
      <site name="spool_4" class="winch"/>
      <geom name="spool_4" class="visual" type="cylinder" size="0.15 0.05" rgba="0.2 0.7 0.2 1"/>
    </body>
  </worldbody>

  <tendon>
    <!-- Length = (d0 - s) + L1 and the spring is slack below d0 + L0, so the tension is
         K max(0, L1 - L2) with L2 = L0 + s = L0 + r q (paper eqs. 4, 9, 13). -->
    <spatial name="cable_1" class="cable" springlength="0 14.800357469108905">
      <site site="spool_1"/>
      <site site="anchor_1"/>
      <site site="attachment_1"/>
    </spatial>
    <spatial name="cable_2" class="cable" springlength="0 14.800357469108905">
      <site site="spool_2"/>
      <site site="anchor_2"/>
      <site site="attachment_2"/>
    </spatial>
    <spatial name="cable_3" class="cable" springlength="0 14.800357469108905">
      <site site="spool_3"/>
      <site site="anchor_3"/>
      <site site="attachment_3"/>
    </spatial>
    <spatial name="cable_4" class="cable" springlength="0 14.800357469108905">
      <site site="spool_4"/>
      <site site="anchor_4"/>
      <site site="attachment_4"/>
    </spatial>
  </tendon>

  <actuator>
    <!-- ctrl = motor torque u [N·m]; gear 1/r = 10 turns it into the slide force u/r [N].
         Positive u pays cable out (paper eq. 14: Im q'' + D q' - r tau = u). The paper sets no
         torque limit, so ctrl is unbounded. -->
    <motor name="winch_1" joint="winch_1" gear="10"/>
    <motor name="winch_2" joint="winch_2" gear="10"/>
    <motor name="winch_3" joint="winch_3" gear="10"/>
    <motor name="winch_4" joint="winch_4" gear="10"/>
  </actuator>

  <keyframe>
    <!-- Static equilibrium for L2 = [2, 1, 3, 4] m (the paper's initial set-point) under gravity:
         pose (x, y, phi) = (0.42999, -2.33542 m, 0.019760 rad); winch pay-outs s = L2 - L0;
         ctrl = holding torques u = -r tau with tau = (374.97, 399.63, 540.47, 488.13) N.
         qpos order: platform_x, platform_y, platform_yaw, winch_1..4. -->
    <key name="home"
         qpos="0.4299935439485704 -2.3354189201803037 0.01976009751227765
               -4.800357469108905 -5.800357469108905 -3.8003574691089046 -2.8003574691089046"
         ctrl="-37.49742641078189 -39.96325664453968 -54.04699904217631 -48.812703116139964"/>
  </keyframe>
</mujoco>
