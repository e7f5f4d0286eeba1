//! A small URDF that has every kind of joint the tree handles: revolute, continuous and
//! prismatic joints with rotated origins and axes, a fixed joint with a massive child, branches,
//! rotated inertials and a massless link.

#![allow(dead_code)]

pub const SMALL: &str = r#"<?xml version="1.0"?>
<robot name="small">
  <link name="trunk">
    <inertial>
      <origin xyz="0.01 -0.02 0.05" rpy="0.1 0.2 -0.3"/>
      <mass value="10"/>
      <inertia ixx="0.3" ixy="0.01" ixz="-0.02" iyy="0.25" iyz="0.015" izz="0.2"/>
    </inertial>
  </link>
  <link name="head">
    <inertial>
      <origin xyz="0 0 0.08"/>
      <mass value="1.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.008"/>
    </inertial>
  </link>
  <link name="thigh">
    <inertial>
      <origin xyz="0.0 0.01 -0.2" rpy="0.3 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.05" ixy="0.001" ixz="0" iyy="0.05" iyz="0.002" izz="0.01"/>
    </inertial>
  </link>
  <link name="shin">
    <inertial>
      <origin xyz="0.02 0 -0.15"/>
      <mass value="2"/>
      <inertia ixx="0.03" ixy="0" ixz="0.001" iyy="0.03" iyz="0" izz="0.006"/>
    </inertial>
  </link>
  <link name="foot">
    <inertial>
      <origin xyz="0.05 0 -0.03" rpy="0 0.1 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>
    </inertial>
    <collision>
      <origin xyz="0.05 0 -0.04"/>
      <geometry><box size="0.2 0.08 0.02"/></geometry>
    </collision>
  </link>
  <link name="sole"/>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 -0.12"/>
      <mass value="1.2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <link name="wrist">
    <inertial>
      <mass value="0.4"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="neck" type="fixed">
    <parent link="trunk"/>
    <child link="head"/>
    <origin xyz="0 0 0.3" rpy="0 0 0.4"/>
  </joint>
  <joint name="hip" type="revolute">
    <parent link="trunk"/>
    <child link="thigh"/>
    <origin xyz="0 -0.1 -0.1" rpy="0.2 -0.1 0.05"/>
    <axis xyz="0 1 0.2"/>
    <limit lower="-1.5" upper="1.5" effort="100" velocity="5"/>
  </joint>
  <joint name="knee" type="prismatic">
    <parent link="thigh"/>
    <child link="shin"/>
    <origin xyz="0 0 -0.4"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.1" upper="0.2" effort="500" velocity="1"/>
  </joint>
  <joint name="ankle" type="continuous">
    <parent link="shin"/>
    <child link="foot"/>
    <origin xyz="0 0 -0.35" rpy="0 0 0.3"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="sole_joint" type="fixed">
    <parent link="foot"/>
    <child link="sole"/>
    <origin xyz="0.05 0 -0.05"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="trunk"/>
    <child link="arm"/>
    <origin xyz="0.02 0.2 0.25" rpy="-0.3 0 0"/>
    <axis xyz="0.3 0.9 0.1"/>
    <limit lower="-3" upper="3" effort="50" velocity="5"/>
  </joint>
  <joint name="wrist_joint" type="revolute">
    <parent link="arm"/>
    <child link="wrist"/>
    <origin xyz="0 0 -0.25"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="5"/>
  </joint>
</robot>
"#;

/// Seeded test draws.
#[allow(unused_imports)]
pub use mcdcm_robot::rng::SplitMix64 as Rng;
