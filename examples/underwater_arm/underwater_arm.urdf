<?xml version="1.0"?>
<!-- A 3-link underwater arm moving in a vertical plane: joints about y, links along x at
     zero angles (horizontal), each link a PVC-housed aluminium tube (cylinder along x)
     with its motor housing fixed at the distal end, effort and velocity limits and joint
     friction. URDF has no water: `fishdyn import` writes the links and the gravity, and
     the displaced volumes of the links (for buoyancy) are added to the geometry file by
     hand from the collision cylinders (examples/underwater_arm/README.md). -->
<robot name="underwater_arm">
  <link name="base_link">
    <visual><geometry><box size="0.2 0.2 0.1"/></geometry></visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="40" velocity="2"/>
    <dynamics damping="0.2" friction="0.5"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0016" ixy="0" ixz="0" iyy="0.0275" iyz="0" izz="0.0275"/>
    </inertial>
    <collision>
      <origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.4"/></geometry>
    </collision>
  </link>
  <joint name="upper_housing_joint" type="fixed">
    <parent link="upper_arm"/>
    <child link="upper_housing"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
  </joint>
  <link name="upper_housing">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.0008"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_housing"/>
    <child link="forearm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="3"/>
    <dynamics damping="0.1" friction="0.3"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0094" iyz="0" izz="0.0094"/>
    </inertial>
    <collision>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.035" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="forearm"/>
    <child link="hand"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="8" velocity="4"/>
    <dynamics damping="0.05" friction="0.1"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0.08 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0012"/>
    </inertial>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.06 0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.06 0.06"/></geometry>
    </collision>
  </link>
</robot>
