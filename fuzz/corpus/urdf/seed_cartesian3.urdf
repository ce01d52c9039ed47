<?xml version="1.0"?>
<!-- A Cartesian (gantry) robot: three prismatic joints along x, y, z. Its tool point moves linearly with the
     joint values, so a point mass coupled to it has linear dynamics: the linear-quadratic test case of DDP. -->
<robot name="cartesian3">
  <link name="base"/>
  <link name="carriage_x"/>
  <link name="carriage_y"/>
  <link name="tool"/>
  <joint name="x" type="prismatic">
    <parent link="base"/>
    <child link="carriage_x"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-10" upper="10" velocity="100" effort="100"/>
  </joint>
  <joint name="y" type="prismatic">
    <parent link="carriage_x"/>
    <child link="carriage_y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-10" upper="10" velocity="100" effort="100"/>
  </joint>
  <joint name="z" type="prismatic">
    <parent link="carriage_y"/>
    <child link="tool"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-10" upper="10" velocity="100" effort="100"/>
  </joint>
</robot>
