<!-- Scene for the planar elastic-cable robot: world, light, floor and cameras around the robot.
     y is "up" for this robot (gravity 0 -9.81 0), so the floor is a plane normal to +y. -->
<mujoco model="planar_elastic_scene">
  <include file="planar_elastic.xml"/>

  <statistic center="0 0 0" extent="8"/>

  <visual>
    <headlight diffuse="0.4 0.4 0.4" ambient="0.2 0.2 0.2" specular="0 0 0"/>
    <global offwidth="1280" offheight="720"/>
  </visual>

  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.35 0.5 0.7" rgb2="0 0 0"
             width="512" height="512"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.25 0.3 0.35" rgb2="0.18 0.22 0.26"
             width="512" height="512" mark="edge" markrgb="0.5 0.5 0.5"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1"/>
  </asset>

  <worldbody>
    <!-- light from the viewer's side (+z) and above (+y), since the robot faces +z -->
    <light name="key" pos="0 12 15" dir="0 -0.6 -0.8" directional="true" diffuse="0.7 0.7 0.7"/>
    <!-- floor 1 m below the frame's bottom edge (y = -5); zaxis turns the plane's normal to +y.
         It only frames the view: nothing in the robot collides (visual geoms have contype 0). -->
    <geom name="floor" type="plane" pos="0 -6 0" zaxis="0 1 0" size="12 12 0.1" material="grid"
          contype="0" conaffinity="0"/>
    <!-- front: looks along -z at the plane of motion, image up = +y -->
    <camera name="front" pos="0 0 22" xyaxes="1 0 0 0 1 0"/>
    <!-- top: looks down along -y onto the frame's top edge -->
    <camera name="top" pos="0 18 0" xyaxes="1 0 0 0 0 -1"/>
    <!-- iso: from the front, right and above, aimed at the frame centre -->
    <camera name="iso" pos="14 9 18" xyaxes="0.7894 0 -0.6139 -0.2254 0.9302 -0.2898"/>
  </worldbody>
</mujoco>
