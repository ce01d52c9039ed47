<?xml version="1.0"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- A test robot with every supported joint type in awkward places: a prismatic joint at the root and one
     mid-chain, a continuous joint with a skew unnormalized axis, tilted origins, fixed joints that rotate,
     two branches, and a mimic joint on the same path as the joint it copies. -->
<robot name="mixed">
  <link name="base"/>
  <link name="slider"/>
  <link name="upper"/>
  <link name="twist"/>
  <link name="bracket"/>
  <link name="extend"/>
  <link name="wrist"/>
  <link name="hand"/>
  <link name="side"/>
  <link name="side_tip"/>
  <joint name="slide" type="prismatic">
    <parent link="base"/>
    <child link="slider"/>
    <origin xyz="0.1 -0.2 0.05" rpy="0.1 0.2 -0.3"/>
    <axis xyz="1 1 0"/>
    <limit lower="-0.3" upper="0.4" velocity="1.0" effort="10"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="slider"/>
    <child link="upper"/>
    <origin xyz="0 0.1 0.3" rpy="0.5 -0.4 1.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="2.0" effort="10"/>
  </joint>
  <joint name="roll" type="continuous">
    <parent link="upper"/>
    <child link="twist"/>
    <origin xyz="0.35 0.02 -0.04" rpy="-0.3 0.7 0.2"/>
    <axis xyz="0 2 1"/>
  </joint>
  <joint name="bracket_joint" type="fixed">
    <parent link="twist"/>
    <child link="bracket"/>
    <origin xyz="0.05 0.05 0.1" rpy="1.0 0.3 -0.8"/>
  </joint>
  <joint name="telescope" type="prismatic">
    <parent link="bracket"/>
    <child link="extend"/>
    <origin xyz="0.2 0 0" rpy="0 0.4 0"/>
    <axis xyz="0.3 -0.2 1"/>
    <limit lower="0.0" upper="0.25" velocity="0.5" effort="10"/>
  </joint>
  <joint name="wrist_joint" type="revolute">
    <parent link="extend"/>
    <child link="wrist"/>
    <origin xyz="0.1 -0.05 0.15" rpy="0.2 -1.1 0.4"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" velocity="2.0" effort="10"/>
  </joint>
  <joint name="wrist_mimic" type="revolute">
    <parent link="wrist"/>
    <child link="hand"/>
    <origin xyz="0.08 0.03 0.02" rpy="-0.6 0.1 0.9"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" velocity="2.0" effort="10"/>
    <mimic joint="shoulder" multiplier="-0.7" offset="0.15"/>
  </joint>
  <joint name="side_joint" type="revolute">
    <parent link="upper"/>
    <child link="side"/>
    <origin xyz="0.1 -0.1 0.0" rpy="0 0 0.5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" velocity="2.0" effort="10"/>
  </joint>
  <joint name="side_tip_joint" type="fixed">
    <parent link="side"/>
    <child link="side_tip"/>
    <origin xyz="0.2 0 0" rpy="0.3 0 0"/>
  </joint>
</robot>
