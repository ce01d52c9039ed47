<?xml version="1.0"?>
<!-- A free-flying base: fling's robots must be fixed-base. -->
<robot name="floating">
  <link name="world"/>
  <link name="body"/>
  <joint name="free_base" type="floating">
    <parent link="world"/>
    <child link="body"/>
  </joint>
</robot>
