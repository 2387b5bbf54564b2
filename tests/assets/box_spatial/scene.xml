<!-- Scene for box_spatial.xml: a light and a floor below the robot. Nothing here takes part in the
     dynamics. -->
<mujoco model="box_spatial_scene">
  <include file="box_spatial.xml"/>

  <statistic center="0 0 0" extent="2.0"/>

  <worldbody>
    <light name="key_light" pos="0 -1 3" dir="0 0.3 -1" directional="true" diffuse="0.6 0.6 0.6"/>
    <geom name="floor" type="plane" size="3 3 0.05" pos="0 0 -1.3" rgba="0.3 0.32 0.34 1"
          contype="0" conaffinity="0"/>
  </worldbody>
</mujoco>
