<!-- Scene for tri_point.xml: a light and a floor below the robot. Nothing here takes part in the
     dynamics. -->
<mujoco model="tri_point_scene">
  <include file="tri_point.xml"/>

  <statistic center="0 0 0" extent="1.0"/>

  <worldbody>
    <light name="key_light" pos="0 -1 3" dir="0 0.3 -1" directional="true" diffuse="0.6 0.6 0.6"/>
    <geom name="floor" type="plane" size="3 3 0.05" pos="0 0 -0.1" rgba="0.3 0.32 0.34 1"
          contype="0" conaffinity="0"/>
  </worldbody>
</mujoco>
