<!-- KNTU CDRPM in a lit world: the robot (kntu_cdrpm.xml) plus light, floor and cameras. -->
<mujoco model="kntu_cdrpm_scene">
  <include file="kntu_cdrpm.xml"/>

  <statistic center="0 0 0" extent="3"/>

  <visual>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
    <global offwidth="1280" offheight="720"/>
  </visual>

  <asset>
    <texture name="floor_grid" type="2d" builtin="checker" width="512" height="512"
             rgb1="0.25 0.28 0.32" rgb2="0.32 0.35 0.4"/>
    <material name="floor_material" texture="floor_grid" texrepeat="8 8" reflectance="0.1"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 6" dir="0 0 -1" directional="true" diffuse="0.6 0.6 0.6"/>
    <!-- The floor sits at the frame's base, z = -f_h = -2 m, below every point the platform reaches
         inside the frame. It takes part in no dynamics: every robot geom has contype = 0. -->
    <geom name="floor" type="plane" pos="0 0 -2" size="4 4 0.05" material="floor_material"/>

    <!-- front: the paper's front view (Fig. 4), looking along +y at the x-z plane. -->
    <camera name="front" pos="0 -7.5 0" xyaxes="1 0 0  0 0 1" fovy="45"/>
    <!-- top: looking down -z, x to the right, y up the image. -->
    <camera name="top" pos="0 0 9" xyaxes="1 0 0  0 1 0" fovy="45"/>
    <!-- iso: an oblique view of the whole frame. -->
    <camera name="iso" pos="5.5 -6.5 4.5" xyaxes="0.763 0.646 0  -0.31 0.366 0.877" fovy="45"/>
    <!-- track: fixed position, always aimed at the platform. -->
    <camera name="track" pos="2.5 -3.0 1.0" mode="targetbody" target="platform" fovy="40"/>
  </worldbody>
</mujoco>
