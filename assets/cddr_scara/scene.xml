<!-- Scene for cddr_scara.xml: lights, a floor 0.3 m below the plane of motion (the SCARA hangs the
     payload above it) and the standard cameras. Nothing here takes part in the dynamics. -->
<mujoco model="cddr_scara_scene">
  <include file="cddr_scara.xml"/>

  <statistic center="0 0 0" extent="1.2"/>

  <visual>
    <headlight diffuse="0.5 0.5 0.5" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="-90" elevation="-45" offwidth="1280" offheight="720"/>
  </visual>

  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.35 0.45 0.55" rgb2="0 0 0"
             width="512" height="512"/>
    <texture name="floor_grid" type="2d" builtin="checker" rgb1="0.22 0.24 0.26" rgb2="0.3 0.32 0.34"
             mark="edge" markrgb="0.5 0.5 0.5" width="300" height="300"/>
    <material name="floor_grid" texture="floor_grid" texrepeat="8 8" texuniform="true"
              reflectance="0.1"/>
  </asset>

  <worldbody>
    <light name="key_light" pos="0 -1 3" dir="0 0.3 -1" directional="true" diffuse="0.6 0.6 0.6"/>
    <!-- Display only: nothing collides in this robot (every robot geom is class "visual"). -->
    <geom name="floor" type="plane" size="3 3 0.05" pos="0 0 -0.3" material="floor_grid"
          contype="0" conaffinity="0"/>
    <camera name="front" pos="0 -2.6 0.9" xyaxes="1 0 0 0 0.33 0.94"/>
    <camera name="top" pos="0 0 2.4" xyaxes="1 0 0 0 1 0"/>
    <camera name="iso" pos="1.7 -1.9 1.5" xyaxes="0.75 0.66 0 -0.37 0.42 0.83"/>
    <!-- Follows the end-effector from a fixed point above the frame. -->
    <camera name="track" mode="targetbody" target="platform" pos="0 -1.2 1.2"/>
  </worldbody>
</mujoco>
