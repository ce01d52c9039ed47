<?xml version="1.0"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- ABB YuMi IRB 14000, kinematics only (no meshes, inertias or dynamics), written for fling from the
     numbers of github.com/OrebroUniversity/yumi (yumi_description, commit fb7f57df) as collected in
     the project's YuMi kinematics note. Units: m, rad, rad/s. Every revolute axis is local z.
     Joint limits and speeds are ABB's IRB 14000 ranges (deg * pi / 180). Effort values are placeholders.
     See README.md for the choices made. -->
<robot name="yumi">
  <link name="world"/>
  <!-- The 0.1 m lift of the source's setup; yumi_body is the physical robot base. -->
  <link name="yumi_base_link"/>
  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="yumi_base_link"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <link name="yumi_body"/>
  <joint name="yumi_base_link_to_body" type="fixed">
    <parent link="yumi_base_link"/>
    <child link="yumi_body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- ===== Left (+y) arm (suffix _l). Physical order from the body: joints 1, 2, 7, 3, 4, 5, 6. ===== -->
  <link name="yumi_link_1_l"/>
  <link name="yumi_link_2_l"/>
  <link name="yumi_link_3_l"/>
  <link name="yumi_link_4_l"/>
  <link name="yumi_link_5_l"/>
  <link name="yumi_link_6_l"/>
  <link name="yumi_link_7_l"/>
  <joint name="yumi_joint_1_l" type="revolute">
    <parent link="yumi_body"/>
    <child link="yumi_link_1_l"/>
    <origin xyz="0.05355 0.0725 0.41492" rpy="0.9781 -0.5716 2.3180"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.940879789610445" upper="2.940879789610445" velocity="3.141592653589793" effort="300"/>
  </joint>
  <joint name="yumi_joint_2_l" type="revolute">
    <parent link="yumi_link_1_l"/>
    <child link="yumi_link_2_l"/>
    <origin xyz="0.03 0 0.1" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.504547476611863" upper="0.7592182246175333" velocity="3.141592653589793" effort="300"/>
  </joint>
  <joint name="yumi_joint_7_l" type="revolute">
    <parent link="yumi_link_2_l"/>
    <child link="yumi_link_3_l"/>
    <origin xyz="-0.03 0.17283 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.940879789610445" upper="2.940879789610445" velocity="3.141592653589793" effort="300"/>
  </joint>
  <!-- elbow offset -0.04188 m as published in source A (ABB: 40.5 mm), see README.md -->
  <joint name="yumi_joint_3_l" type="revolute">
    <parent link="yumi_link_3_l"/>
    <child link="yumi_link_4_l"/>
    <origin xyz="-0.04188 0 0.07873" rpy="1.5707963267948966 -1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.155481626212997" upper="1.3962634015954636" velocity="3.141592653589793" effort="300"/>
  </joint>
  <joint name="yumi_joint_4_l" type="revolute">
    <parent link="yumi_link_4_l"/>
    <child link="yumi_link_5_l"/>
    <origin xyz="0.0405 0.16461 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-5.061454830783555" upper="5.061454830783555" velocity="6.981317007977318" effort="300"/>
  </joint>
  <joint name="yumi_joint_5_l" type="revolute">
    <parent link="yumi_link_5_l"/>
    <child link="yumi_link_6_l"/>
    <origin xyz="-0.027 0 0.10039" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.53588974175501" upper="2.4085543677521746" velocity="6.981317007977318" effort="300"/>
  </joint>
  <joint name="yumi_joint_6_l" type="revolute">
    <parent link="yumi_link_6_l"/>
    <child link="yumi_link_7_l"/>
    <origin xyz="0.027 0.029 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.9968039870670142" upper="3.9968039870670142" velocity="6.981317007977318" effort="300"/>
  </joint>
  <!-- Servo gripper. gripper_l_base is the ABB mounting flange (tool0). -->
  <link name="gripper_l_base"/>
  <joint name="yumi_link_7_l_joint" type="fixed">
    <parent link="yumi_link_7_l"/>
    <child link="gripper_l_base"/>
    <origin xyz="0 0 0.007" rpy="0 0 3.141592653589793"/>
  </joint>
  <!-- Fingers: each value is the finger's distance from the centre plane (opening = 2 q). Effort and
       velocity are placeholders of the source. Not controlled by default in fling's scenes. -->
  <link name="gripper_l_finger_r"/>
  <joint name="gripper_l_joint" type="prismatic">
    <parent link="gripper_l_base"/>
    <child link="gripper_l_finger_r"/>
    <origin xyz="0 -0.0065 0.0837" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.025" velocity="2" effort="20"/>
  </joint>
  <link name="gripper_l_finger_l"/>
  <joint name="gripper_l_joint_m" type="prismatic">
    <parent link="gripper_l_base"/>
    <child link="gripper_l_finger_l"/>
    <origin xyz="0 0.0065 0.0837" rpy="0 0 3.141592653589793"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.025" velocity="2" effort="20"/>
    <mimic joint="gripper_l_joint" multiplier="1" offset="0"/>
  </joint>
  <!-- Tool centre point: on the gripper axis between the finger pads, 6 mm behind the fingertips. -->
  <link name="yumi_tcp_l"/>
  <joint name="yumi_tcp_l_joint" type="fixed">
    <parent link="gripper_l_base"/>
    <child link="yumi_tcp_l"/>
    <origin xyz="0 0 0.130" rpy="0 0 0"/>
  </joint>

  <!-- ===== Right (-y) arm (suffix _r). Physical order from the body: joints 1, 2, 7, 3, 4, 5, 6. ===== -->
  <link name="yumi_link_1_r"/>
  <link name="yumi_link_2_r"/>
  <link name="yumi_link_3_r"/>
  <link name="yumi_link_4_r"/>
  <link name="yumi_link_5_r"/>
  <link name="yumi_link_6_r"/>
  <link name="yumi_link_7_r"/>
  <joint name="yumi_joint_1_r" type="revolute">
    <parent link="yumi_body"/>
    <child link="yumi_link_1_r"/>
    <origin xyz="0.05355 -0.0725 0.41492" rpy="-0.9795 -0.5682 -2.3155"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.940879789610445" upper="2.940879789610445" velocity="3.141592653589793" effort="300"/>
  </joint>
  <joint name="yumi_joint_2_r" type="revolute">
    <parent link="yumi_link_1_r"/>
    <child link="yumi_link_2_r"/>
    <origin xyz="0.03 0 0.1" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.504547476611863" upper="0.7592182246175333" velocity="3.141592653589793" effort="300"/>
  </joint>
  <joint name="yumi_joint_7_r" type="revolute">
    <parent link="yumi_link_2_r"/>
    <child link="yumi_link_3_r"/>
    <origin xyz="-0.03 0.17283 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.940879789610445" upper="2.940879789610445" velocity="3.141592653589793" effort="300"/>
  </joint>
  <!-- elbow offset -0.04188 m as published in source A (ABB: 40.5 mm), see README.md -->
  <joint name="yumi_joint_3_r" type="revolute">
    <parent link="yumi_link_3_r"/>
    <child link="yumi_link_4_r"/>
    <origin xyz="-0.04188 0 0.07873" rpy="1.5707963267948966 -1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.155481626212997" upper="1.3962634015954636" velocity="3.141592653589793" effort="300"/>
  </joint>
  <joint name="yumi_joint_4_r" type="revolute">
    <parent link="yumi_link_4_r"/>
    <child link="yumi_link_5_r"/>
    <origin xyz="0.0405 0.16461 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-5.061454830783555" upper="5.061454830783555" velocity="6.981317007977318" effort="300"/>
  </joint>
  <joint name="yumi_joint_5_r" type="revolute">
    <parent link="yumi_link_5_r"/>
    <child link="yumi_link_6_r"/>
    <origin xyz="-0.027 0 0.10039" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.53588974175501" upper="2.4085543677521746" velocity="6.981317007977318" effort="300"/>
  </joint>
  <joint name="yumi_joint_6_r" type="revolute">
    <parent link="yumi_link_6_r"/>
    <child link="yumi_link_7_r"/>
    <origin xyz="0.027 0.029 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.9968039870670142" upper="3.9968039870670142" velocity="6.981317007977318" effort="300"/>
  </joint>
  <!-- Servo gripper. gripper_r_base is the ABB mounting flange (tool0). -->
  <link name="gripper_r_base"/>
  <joint name="yumi_link_7_r_joint" type="fixed">
    <parent link="yumi_link_7_r"/>
    <child link="gripper_r_base"/>
    <origin xyz="0 0 0.007" rpy="0 0 3.141592653589793"/>
  </joint>
  <!-- Fingers: each value is the finger's distance from the centre plane (opening = 2 q). Effort and
       velocity are placeholders of the source. Not controlled by default in fling's scenes. -->
  <link name="gripper_r_finger_r"/>
  <joint name="gripper_r_joint" type="prismatic">
    <parent link="gripper_r_base"/>
    <child link="gripper_r_finger_r"/>
    <origin xyz="0 -0.0065 0.0837" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.025" velocity="2" effort="20"/>
  </joint>
  <link name="gripper_r_finger_l"/>
  <joint name="gripper_r_joint_m" type="prismatic">
    <parent link="gripper_r_base"/>
    <child link="gripper_r_finger_l"/>
    <origin xyz="0 0.0065 0.0837" rpy="0 0 3.141592653589793"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.025" velocity="2" effort="20"/>
    <mimic joint="gripper_r_joint" multiplier="1" offset="0"/>
  </joint>
  <!-- Tool centre point: on the gripper axis between the finger pads, 6 mm behind the fingertips. -->
  <link name="yumi_tcp_r"/>
  <joint name="yumi_tcp_r_joint" type="fixed">
    <parent link="gripper_r_base"/>
    <child link="yumi_tcp_r"/>
    <origin xyz="0 0 0.130" rpy="0 0 0"/>
  </joint>
</robot>
