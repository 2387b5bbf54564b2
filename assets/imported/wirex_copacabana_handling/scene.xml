<!-- wirex_copacabana_handling in a lit world: the robot (wirex_copacabana_handling.xml) plus light, floor and
     cameras. Built by `cablesim robot build` from the robot's description file. -->
<mujoco model="wirex_copacabana_handling_scene">
  <include file="wirex_copacabana_handling.xml"/>

  <statistic center="-0.0471415 0.398756 1.17619" extent="4.35419"/>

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
    <light name="sun" pos="-0.0471415 0.398756 15.9297"
           dir="0 0 -1" directional="true" diffuse="0.6 0.6 0.6"/>
    <!-- The floor takes part in no dynamics: every robot geom has contype = 0. -->
    <geom name="floor" type="plane" pos="-0.0471415 0.398756 -0.514734"
          size="8.70839 8.70839 0.05" material="floor_material"/>
    <camera name="front" pos="-0.0471415 -10.0513 1.17619" xyaxes="1 0 0  0 0 1" fovy="45"/>
    <camera name="top" pos="-0.0471415 0.398756 13.3172" xyaxes="1 0 0  0 1 0" fovy="45"/>
    <camera name="track" pos="4.30705 -6.13253 3.35329" mode="targetbody" target="platform" fovy="45"/>
  </worldbody>
</mujoco>
