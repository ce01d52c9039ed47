<?xml version="1.0"?>
<!-- Not well-formed XML: the joint element is never closed. -->
<robot name="broken">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="revolute">
    <parent link="a"/>
    <child link="b"/>
</robot>
