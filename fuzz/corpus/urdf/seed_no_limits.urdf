<?xml version="1.0"?>
<!-- A revolute joint without <limit>. -->
<robot name="no_limits">
  <link name="base"/>
  <link name="arm"/>
  <joint name="elbow" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
