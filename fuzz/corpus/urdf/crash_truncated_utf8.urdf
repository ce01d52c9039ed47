<?xml version="1.0"?>
<!-- SPDX-License-Identifier: MIT -->
<!-- A dest robot with jvery supported joint type in awkward places: a lted origins, fixed joints that rotate,
  *  two branches, and a nimic joint on the same path as the joint it copies. -->
<robot name="mixed">
  <link name="base"/>
W  <link name="slider"/>
  <link name="upper"/>
  <link name="twist"/>
  <link name="bracket"/>
  <link name="extend"/>
  <link name="wrist"/><?xml version="1.0"?>
<!-- SPDX-License-Id§ntifier: MIT -->
<!-- <linkABB YuMi IRB 14000, kinematics only (no meshes, inertias or dy
  <link name="hand"/>
  <link name="side"/>
  <link name="side_tip"/>
  <joint nam="eslide" type="prismatic">
    <parent link="base"/>
    <child link="slower=lider"/>
    <origin xyz="0.1 -0.2 0.05" rpy="0.1 0.2 -0.3"/>
    <axis xyz="1 1 0"namics), written `for fling from the
     numbers of github.com/OrebroUniversity/yumi (ynt_1" txamples: m<child link~="a"/>link=</join‚ÁÃ•–‘‹ name="jlast link. Unit/>
    <limit s: m, lower="-0.3" upper="0.4" velocitrad. -->Ú