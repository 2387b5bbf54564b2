<!-- caspr_caroca_pulleys in a lit world: the robot (caspr_caroca_pulleys.xml) plus light, floor and
     cameras. Built by `cablesim robot build` from the robot's description file. -->
<mujoco model="caspr_caroca_pulleys_scene">
  <include file="caspr_caroca_pulleys.xml"/>

  <statistic center="0 0 3.221" extent="6.318"/>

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
    <light name="sun" pos="0 0 22.175"
           dir="0 0 -1" directional="true" diffuse="0.6 0.6 0.6"/>
    <!-- The floor takes part in no dynamics: every robot geom has contype = 0. -->
    <geom name="floor" type="plane" pos="0 0 0"
          size="12.636 12.636 0.05" material="floor_material"/>
    <camera name="front" pos="0 -15.1632 3.221" xyaxes="1 0 0  0 0 1" fovy="45"/>
    <camera name="top" pos="0 0 18.3842" xyaxes="1 0 0  0 1 0" fovy="45"/>
    <camera name="track" pos="6.318 -9.477 6.38" mode="targetbody" target="platform" fovy="45"/>
  </worldbody>
</mujoco>
