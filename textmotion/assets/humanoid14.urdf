<?xml version="1.0"?>
<!-- textmotion humanoid14: 14 revolute joints, pelvis root. x forward, y left, z up; SI units.
     Generated from simple shapes; inertias are those of the solid shapes (box, cylinder, sphere). -->
<robot name="humanoid14">
  <material name="body"><color rgba="0.75 0.78 0.82 1"/></material>
  <material name="left"><color rgba="0.25 0.55 0.85 1"/></material>
  <material name="right"><color rgba="0.85 0.35 0.30 1"/></material>
  <link name="pelvis">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="7"/><inertia ixx="0.0478333" ixy="0" ixz="0" iyy="0.0273" iyz="0" izz="0.0583333"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.18 0.26 0.12"/></geometry><material name="body"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.18 0.26 0.12"/></geometry></collision>
  </link>
  <link name="torso">
    <inertial><origin xyz="0 0 0.2" rpy="0 0 0"/><mass value="14"/><inertia ixx="0.242667" ixy="0" ixz="0" iyy="0.189" iyz="0" izz="0.129267"/></inertial>
    <visual><origin xyz="0 0 0.2" rpy="0 0 0"/><geometry><box size="0.18 0.28 0.36"/></geometry><material name="body"/></visual>
    <collision><origin xyz="0 0 0.2" rpy="0 0 0"/><geometry><box size="0.18 0.28 0.36"/></geometry></collision>
  </link>
  <link name="head">
    <inertial><origin xyz="0 0 0.13" rpy="0 0 0"/><mass value="4"/><inertia ixx="0.016" ixy="0" ixz="0" iyy="0.016" iyz="0" izz="0.016"/></inertial>
    <visual><origin xyz="0 0 0.13" rpy="0 0 0"/><geometry><sphere radius="0.1"/></geometry><material name="body"/></visual>
    <collision><origin xyz="0 0 0.13" rpy="0 0 0"/><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
  <link name="l_thigh">
    <inertial><origin xyz="0 0 -0.17" rpy="0 0 0"/><mass value="4.5"/><inertia ixx="0.0378" ixy="0" ixz="0" iyy="0.0378" iyz="0" izz="0.0081"/></inertial>
    <visual><origin xyz="0 0 -0.17" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.3"/></geometry><material name="left"/></visual>
    <collision><origin xyz="0 0 -0.17" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.3"/></geometry></collision>
  </link>
  <link name="l_shank">
    <inertial><origin xyz="0 0 -0.17" rpy="0 0 0"/><mass value="3"/><inertia ixx="0.024375" ixy="0" ixz="0" iyy="0.024375" iyz="0" izz="0.00375"/></inertial>
    <visual><origin xyz="0 0 -0.17" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.3"/></geometry><material name="left"/></visual>
    <collision><origin xyz="0 0 -0.17" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
  </link>
  <link name="l_foot">
    <inertial><origin xyz="0.04 0 -0.035" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.00104167" ixy="0" ixz="0" iyy="0.00424167" iyz="0" izz="0.00486667"/></inertial>
    <visual><origin xyz="0.04 0 -0.035" rpy="0 0 0"/><geometry><box size="0.22 0.1 0.05"/></geometry><material name="left"/></visual>
    <collision><origin xyz="0.04 0 -0.035" rpy="0 0 0"/><geometry><box size="0.22 0.1 0.05"/></geometry></collision>
  </link>
  <link name="l_shoulder">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.2"/><inertia ixx="0.000128" ixy="0" ixz="0" iyy="0.000128" iyz="0" izz="0.000128"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="left"/></visual>
  </link>
  <link name="l_upper_arm">
    <inertial><origin xyz="0 0 -0.13" rpy="0 0 0"/><mass value="1.8"/><inertia ixx="0.00798" ixy="0" ixz="0" iyy="0.00798" iyz="0" izz="0.00144"/></inertial>
    <visual><origin xyz="0 0 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.22"/></geometry><material name="left"/></visual>
    <collision><origin xyz="0 0 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.22"/></geometry></collision>
  </link>
  <link name="l_forearm">
    <inertial><origin xyz="0 0 -0.13" rpy="0 0 0"/><mass value="1.3"/><inertia ixx="0.00564146" ixy="0" ixz="0" iyy="0.00564146" iyz="0" izz="0.00079625"/></inertial>
    <visual><origin xyz="0 0 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.22"/></geometry><material name="left"/></visual>
    <collision><origin xyz="0 0 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.22"/></geometry></collision>
  </link>
  <link name="r_thigh">
    <inertial><origin xyz="0 0 -0.17" rpy="0 0 0"/><mass value="4.5"/><inertia ixx="0.0378" ixy="0" ixz="0" iyy="0.0378" iyz="0" izz="0.0081"/></inertial>
    <visual><origin xyz="0 0 -0.17" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.3"/></geometry><material name="right"/></visual>
    <collision><origin xyz="0 0 -0.17" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.3"/></geometry></collision>
  </link>
  <link name="r_shank">
    <inertial><origin xyz="0 0 -0.17" rpy="0 0 0"/><mass value="3"/><inertia ixx="0.024375" ixy="0" ixz="0" iyy="0.024375" iyz="0" izz="0.00375"/></inertial>
    <visual><origin xyz="0 0 -0.17" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.3"/></geometry><material name="right"/></visual>
    <collision><origin xyz="0 0 -0.17" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
  </link>
  <link name="r_foot">
    <inertial><origin xyz="0.04 0 -0.035" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.00104167" ixy="0" ixz="0" iyy="0.00424167" iyz="0" izz="0.00486667"/></inertial>
    <visual><origin xyz="0.04 0 -0.035" rpy="0 0 0"/><geometry><box size="0.22 0.1 0.05"/></geometry><material name="right"/></visual>
    <collision><origin xyz="0.04 0 -0.035" rpy="0 0 0"/><geometry><box size="0.22 0.1 0.05"/></geometry></collision>
  </link>
  <link name="r_shoulder">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.2"/><inertia ixx="0.000128" ixy="0" ixz="0" iyy="0.000128" iyz="0" izz="0.000128"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="right"/></visual>
  </link>
  <link name="r_upper_arm">
    <inertial><origin xyz="0 0 -0.13" rpy="0 0 0"/><mass value="1.8"/><inertia ixx="0.00798" ixy="0" ixz="0" iyy="0.00798" iyz="0" izz="0.00144"/></inertial>
    <visual><origin xyz="0 0 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.22"/></geometry><material name="right"/></visual>
    <collision><origin xyz="0 0 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.22"/></geometry></collision>
  </link>
  <link name="r_forearm">
    <inertial><origin xyz="0 0 -0.13" rpy="0 0 0"/><mass value="1.3"/><inertia ixx="0.00564146" ixy="0" ixz="0" iyy="0.00564146" iyz="0" izz="0.00079625"/></inertial>
    <visual><origin xyz="0 0 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.22"/></geometry><material name="right"/></visual>
    <collision><origin xyz="0 0 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.035" length="0.22"/></geometry></collision>
  </link>
  <joint name="waist_yaw" type="revolute"><parent link="pelvis"/><child link="torso"/><origin xyz="0 0 0.06" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-0.785398" upper="0.785398" effort="80" velocity="4"/><dynamics damping="0.5" friction="0.0"/></joint>
  <joint name="l_hip_pitch" type="revolute"><parent link="pelvis"/><child link="l_thigh"/><origin xyz="0 0.09 -0.05" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit lower="-0.5" upper="1.2" effort="150" velocity="8"/><dynamics damping="0.5" friction="0.0"/></joint>
  <joint name="l_knee_pitch" type="revolute"><parent link="l_thigh"/><child link="l_shank"/><origin xyz="0 0 -0.34" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="2" effort="150" velocity="10"/><dynamics damping="0.5" friction="0.0"/></joint>
  <joint name="l_ankle_pitch" type="revolute"><parent link="l_shank"/><child link="l_foot"/><origin xyz="0 0 -0.34" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit lower="-0.8" upper="0.5" effort="60" velocity="8"/><dynamics damping="0.5" friction="0.0"/></joint>
  <joint name="r_hip_pitch" type="revolute"><parent link="pelvis"/><child link="r_thigh"/><origin xyz="0 -0.09 -0.05" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit lower="-0.5" upper="1.2" effort="150" velocity="8"/><dynamics damping="0.5" friction="0.0"/></joint>
  <joint name="r_knee_pitch" type="revolute"><parent link="r_thigh"/><child link="r_shank"/><origin xyz="0 0 -0.34" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="2" effort="150" velocity="10"/><dynamics damping="0.5" friction="0.0"/></joint>
  <joint name="r_ankle_pitch" type="revolute"><parent link="r_shank"/><child link="r_foot"/><origin xyz="0 0 -0.34" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit lower="-0.8" upper="0.5" effort="60" velocity="8"/><dynamics damping="0.5" friction="0.0"/></joint>
  <joint name="l_shoulder_pitch" type="revolute"><parent link="torso"/><child link="l_shoulder"/><origin xyz="0 0.195 0.34" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="40" velocity="8"/><dynamics damping="0.5" friction="0.0"/></joint>
  <joint name="l_shoulder_yaw" type="revolute"><parent link="l_shoulder"/><child link="l_upper_arm"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1.5" upper="1.5" effort="25" velocity="8"/><dynamics damping="0.5" friction="0.0"/></joint>
  <joint name="l_elbow_pitch" type="revolute"><parent link="l_upper_arm"/><child link="l_forearm"/><origin xyz="0 0 -0.26" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit lower="0" upper="2.5" effort="25" velocity="10"/><dynamics damping="0.5" friction="0.0"/></joint>
  <joint name="r_shoulder_pitch" type="revolute"><parent link="torso"/><child link="r_shoulder"/><origin xyz="0 -0.195 0.34" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="40" velocity="8"/><dynamics damping="0.5" friction="0.0"/></joint>
  <joint name="r_shoulder_yaw" type="revolute"><parent link="r_shoulder"/><child link="r_upper_arm"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 -1"/><limit lower="-1.5" upper="1.5" effort="25" velocity="8"/><dynamics damping="0.5" friction="0.0"/></joint>
  <joint name="r_elbow_pitch" type="revolute"><parent link="r_upper_arm"/><child link="r_forearm"/><origin xyz="0 0 -0.26" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit lower="0" upper="2.5" effort="25" velocity="10"/><dynamics damping="0.5" friction="0.0"/></joint>
  <joint name="neck_pitch" type="revolute"><parent link="torso"/><child link="head"/><origin xyz="0 0 0.42" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-0.8" upper="0.8" effort="15" velocity="6"/><dynamics damping="0.5" friction="0.0"/></joint>
</robot>
