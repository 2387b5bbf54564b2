<!--
  An eight-cable spatial robot with force-controlled cables (not one of the papers' robots): a
  3 x 2 x 2.4 m frame (half-dimensions 1.5 x 1.0 x 1.2 m) and a flat 0.3 x 0.2 x 0.1 m platform of
  8 kg. Drive "force", task "spatial". Cables 1-4 run from the top frame vertices to the top face's
  vertices with the same sign pattern (sx, sy, +1); cables 5-8 from the bottom frame vertices
  (sx, sy, -1) to the bottom face's vertex on the opposite x side (-sx, sy, -1): the crossing gives
  the cables a moment arm about y and z. Numbering as kntu_cdrpm: counter-clockwise from (+x, +y),
  top face first. See README.md for every parameter.
-->
<mujoco model="box_spatial">
  <compiler angle="radian" autolimits="true"/>

  <!-- RK4 at 1 ms: force-controlled rigid cables make a smooth ODE. Gravity -z. -->
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>

  <custom>
    <text name="cablesim_drive" data="force"/>
    <text name="cablesim_task" data="spatial"/>
  </custom>

  <default>
    <!-- Massless inextensible cable: no stiffness, damping or armature. -->
    <default class="cable">
      <tendon width="0.006" rgba="0.9 0.6 0.1 1"/>
    </default>
    <default class="anchor">
      <site type="sphere" size="0.03" rgba="0.8 0.1 0.1 1"/>
    </default>
    <default class="attachment">
      <site type="sphere" size="0.012" rgba="0.1 0.6 0.1 1"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" density="0" rgba="0.6 0.6 0.65 1"/>
    </default>
    <!-- ctrl = cable tension [N], gear -1 (it pulls), 0..800 N: ten times the platform's weight. -->
    <motor ctrllimited="true" ctrlrange="0 800" gear="-1"/>
  </default>

  <worldbody>
    <site name="anchor_1" class="anchor" pos="1.5 1.0 1.2"/>
    <site name="anchor_2" class="anchor" pos="-1.5 1.0 1.2"/>
    <site name="anchor_3" class="anchor" pos="-1.5 -1.0 1.2"/>
    <site name="anchor_4" class="anchor" pos="1.5 -1.0 1.2"/>
    <site name="anchor_5" class="anchor" pos="1.5 1.0 -1.2"/>
    <site name="anchor_6" class="anchor" pos="-1.5 1.0 -1.2"/>
    <site name="anchor_7" class="anchor" pos="-1.5 -1.0 -1.2"/>
    <site name="anchor_8" class="anchor" pos="1.5 -1.0 -1.2"/>
    <body name="platform" pos="0 0 0">
      <freejoint name="platform_free"/>
      <!-- 8 kg with an isotropic inertia 0.06 kg m^2 about its centre of mass at the body origin
           (a payload of spherical mass distribution on a light plate: the platform models of
           DecentralizedPD and the generic analytic plant both take the inertia tensor; isotropic
           keeps it independent of the principal axes). -->
      <inertial pos="0 0 0" mass="8" diaginertia="0.06 0.06 0.06"/>
      <geom name="platform_plate" class="visual" type="box" size="0.15 0.1 0.05" rgba="0.2 0.4 0.8 1"/>
      <site name="platform_center" type="sphere" size="0.01" rgba="1 1 1 1"/>
      <site name="attachment_1" class="attachment" pos="0.15 0.1 0.05"/>
      <site name="attachment_2" class="attachment" pos="-0.15 0.1 0.05"/>
      <site name="attachment_3" class="attachment" pos="-0.15 -0.1 0.05"/>
      <site name="attachment_4" class="attachment" pos="0.15 -0.1 0.05"/>
      <site name="attachment_5" class="attachment" pos="-0.15 0.1 -0.05"/>
      <site name="attachment_6" class="attachment" pos="0.15 0.1 -0.05"/>
      <site name="attachment_7" class="attachment" pos="0.15 -0.1 -0.05"/>
      <site name="attachment_8" class="attachment" pos="-0.15 -0.1 -0.05"/>
    </body>
  </worldbody>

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

  <!-- The platform at the frame's centroid, identity orientation, at rest. -->
  <keyframe>
    <key name="home" qpos="0 0 0 1 0 0 0"/>
  </keyframe>
</mujoco>
