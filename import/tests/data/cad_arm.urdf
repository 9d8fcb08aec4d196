<?xml version="1.0" encoding="utf-8"?>
<!-- Written by hand in the style of a CAD exporter (SolidWorks to URDF Exporter): a three-link
     planar arm with mesh visuals, full inertia tensors with products of inertia, rpy
     rotations on joints and inertials, five-significant-figure numbers, a base_link that
     has mass, joint limits, <transmission> and <gazebo> elements, and no tip frame.
     The arm moves in the base's x-z plane: every joint turns about the base's y axis. -->
<robot
  name="cad_arm">
  <link
    name="base_link">
    <inertial>
      <origin
        xyz="-0.0012 0.00031 0.026"
        rpy="0 0 0" />
      <mass
        value="2.1044" />
      <inertia
        ixx="0.0041"
        ixy="1.2E-06"
        ixz="-3.4E-05"
        iyy="0.0046"
        iyz="2.1E-07"
        izz="0.0057" />
    </inertial>
    <visual>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://cad_arm/meshes/base_link.STL" />
      </geometry>
      <material
        name="">
        <color
          rgba="0.79216 0.81961 0.92941 1" />
      </material>
    </visual>
    <collision>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://cad_arm/meshes/base_link.STL" />
      </geometry>
    </collision>
  </link>
  <link
    name="link_1">
    <inertial>
      <origin
        xyz="0.14122 -2.1E-06 0.0083"
        rpy="0 0 0" />
      <mass
        value="0.61832" />
      <inertia
        ixx="0.00061"
        ixy="-2.1E-05"
        ixz="1.3E-06"
        iyy="0.0089"
        iyz="-3.2E-07"
        izz="0.0087" />
    </inertial>
    <visual>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://cad_arm/meshes/link_1.STL" />
      </geometry>
      <material
        name="">
        <color
          rgba="1 1 1 1" />
      </material>
    </visual>
    <collision>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://cad_arm/meshes/link_1.STL" />
      </geometry>
    </collision>
  </link>
  <joint
    name="joint_1"
    type="revolute">
    <origin
      xyz="0.04 0 0.0525"
      rpy="1.5708 0 0" />
    <parent
      link="base_link" />
    <child
      link="link_1" />
    <axis
      xyz="0 0 -1" />
    <limit
      lower="-2.618"
      upper="2.618"
      effort="12"
      velocity="3.1416" />
  </joint>
  <link
    name="link_2">
    <inertial>
      <origin
        xyz="-0.11 4.6E-06 -0.0021"
        rpy="0.5 0 0" />
      <mass
        value="0.41207" />
      <inertia
        ixx="0.00031"
        ixy="1.7E-06"
        ixz="-4.4E-06"
        iyy="0.0052"
        iyz="0.00023"
        izz="0.0049" />
    </inertial>
    <visual>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://cad_arm/meshes/link_2.STL" />
      </geometry>
      <material
        name="">
        <color
          rgba="1 1 1 1" />
      </material>
    </visual>
    <collision>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://cad_arm/meshes/link_2.STL" />
      </geometry>
    </collision>
  </link>
  <joint
    name="joint_2"
    type="revolute">
    <origin
      xyz="0.3 0 0.015"
      rpy="0 0 3.1416" />
    <parent
      link="link_1" />
    <child
      link="link_2" />
    <axis
      xyz="0 0 1" />
    <limit
      lower="-2.0944"
      upper="2.0944"
      effort="8"
      velocity="3.1416" />
    <dynamics
      damping="0"
      friction="0" />
  </joint>
  <link
    name="link_3">
    <inertial>
      <origin
        xyz="-0.085 1.1E-05 0"
        rpy="1.5708 0 0" />
      <mass
        value="0.17735" />
      <inertia
        ixx="0.00012"
        ixy="-3E-07"
        ixz="2.2E-06"
        iyy="0.0016"
        iyz="1.5E-07"
        izz="0.00158" />
    </inertial>
    <visual>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://cad_arm/meshes/link_3.STL" />
      </geometry>
      <material
        name="">
        <color
          rgba="0.29804 0.29804 0.29804 1" />
      </material>
    </visual>
    <collision>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="package://cad_arm/meshes/link_3.STL" />
      </geometry>
    </collision>
  </link>
  <joint
    name="joint_3"
    type="revolute">
    <origin
      xyz="-0.25 0 0"
      rpy="3.1416 0 0" />
    <parent
      link="link_2" />
    <child
      link="link_3" />
    <axis
      xyz="0 0 1" />
    <limit
      lower="-2.0944"
      upper="2.0944"
      effort="4"
      velocity="6.2832" />
  </joint>
  <transmission
    name="joint_1_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint
      name="joint_1">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator
      name="joint_1_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission
    name="joint_2_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint
      name="joint_2">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator
      name="joint_2_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission
    name="joint_3_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint
      name="joint_3">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator
      name="joint_3_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <gazebo>
    <plugin
      name="gazebo_ros_control"
      filename="libgazebo_ros_control.so">
      <robotNamespace>/cad_arm</robotNamespace>
    </plugin>
  </gazebo>
</robot>
