<?xml version="1.0"?>
<!--
  VCUUV, the Draper Laboratory robotic tuna of the 1998 MIT thesis "Modeling and Control of
  a Fish-Like Vehicle", written by hand from thesis Table 2.2 (the numbers of
  geometry/vcuuv.toml) converted exactly to SI: 1 lbm = 0.45359237 kg, 1 in = 0.0254 m,
  1 lbm*in^2 = 2.926396534292e-4 kg*m^2.

  The forebody's frame has x forward, y to port and z up. It sits at the bridge (joint 1)
  and does not yaw in the thesis's model. The tail runs aft, along -x, and every joint turns
  about z. The thesis gives only the inertia about the vertical axis through the centroid
  (izz). ixx and iyy are written as 0: they are not in the thesis, and a planar import does
  not read them. The thesis gives no joint limits, so the joints are continuous.
-->
<robot name="VCUUV">
  <link name="forebody"/>

  <!-- Link 1: 58.6 lbm, 787.0 lbm*in^2, 11.45 in long, centroid 5.01 in aft of joint 1. -->
  <joint name="joint_1" type="continuous">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="forebody"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link_1">
    <inertial>
      <origin xyz="-0.127254 0 0" rpy="0 0 0"/>
      <mass value="26.580512882"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.2303074072487804"/>
    </inertial>
  </link>

  <!-- Link 2: 18.2 lbm, 185.0 lbm*in^2, 11.20 in long, centroid 4.18 in aft of joint 2. -->
  <joint name="joint_2" type="continuous">
    <origin xyz="-0.29083 0 0" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link_2">
    <inertial>
      <origin xyz="-0.106172 0 0" rpy="0 0 0"/>
      <mass value="8.255381134"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.054138335884402"/>
    </inertial>
  </link>

  <!-- Link 3: 4.32 lbm, 44.0 lbm*in^2, 10.33 in long, centroid 4.47 in aft of joint 3. -->
  <joint name="joint_3" type="continuous">
    <origin xyz="-0.28448 0 0" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="link_3"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link_3">
    <inertial>
      <origin xyz="-0.113538 0 0" rpy="0 0 0"/>
      <mass value="1.9595190384"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.0128761447508848"/>
    </inertial>
  </link>

  <!-- Link 4, the caudal fin: 1.69 lbm, 8.00 lbm*in^2, 15.50 in long, centroid 4.72 in aft
       of joint 4. -->
  <joint name="joint_4" type="continuous">
    <origin xyz="-0.262382 0 0" rpy="0 0 0"/>
    <parent link="link_3"/>
    <child link="caudal_fin"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="caudal_fin">
    <inertial>
      <origin xyz="-0.119888 0 0" rpy="0 0 0"/>
      <mass value="0.7665711053"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.0023411172274336"/>
    </inertial>
  </link>

  <!-- The fin's trailing edge, 15.50 in aft of joint 4: the tip of the linkage. -->
  <joint name="fin_tip_joint" type="fixed">
    <origin xyz="-0.3937 0 0" rpy="0 0 0"/>
    <parent link="caudal_fin"/>
    <child link="fin_tip"/>
  </joint>
  <link name="fin_tip"/>
</robot>
