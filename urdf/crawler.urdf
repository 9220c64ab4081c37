<?xml version="1.0"?>
<!--
  The tracked rescue robot of Fujita, "3D Sensing and Mapping for a Tracked Mobile Robot
  with a Movable Laser Range Finder" (sec. III), with its arm-type sensor movable unit and
  a Hokuyo URG-04LX. One description for the simulator and the robot-side kinematics.

  Frames (ROS: x forward, y left, z up; metres, radians, kilograms):
    base_link   centre of the footprint, on the plane of the track bottoms
    body_top    centre of the body's upper surface (160 mm above base_link)
    imu_link    the 3-axis accelerometer on the body's main board
    laser       the URG-04LX scan origin: x = step 384 (front), z = scan-plane normal

  Envelope: 400 mm long x 330 mm wide; 160 mm to the upper surface; with the sensor folded
  onto the upper surface (its 70 mm case resting on it) the robot is 230 mm high, as in the
  paper. At zero joint angles the arm stands straight up and the sensor is flat with its
  scan origin 340 mm above the upper surface (20 mm shoulder bracket + 2 x 160 mm links;
  the wrist yoke pivots the sensor about its scan origin, as pan-tilt yokes for 2D LRFs do,
  so a tilt sweep keeps the scan origin fixed).

  Masses are estimates for a robot of this class, stated per part below; inertias are the
  solid-box formulas I = m/12 (b^2 + c^2) about each part's centre of mass.
-->
<robot name="crawler">
  <material name="chassis_grey"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="rubber_black"><color rgba="0.08 0.08 0.08 1"/></material>
  <material name="aluminium"><color rgba="0.80 0.80 0.82 1"/></material>
  <material name="hokuyo_orange"><color rgba="0.95 0.45 0.10 1"/></material>

  <!-- Chassis between the tracks: 400 x 210 x 130 mm, 30 mm ground clearance.
       5.0 kg: aluminium frame (1.5), two geared DC motors (1.2), battery (1.2),
       SH-2 and H8 boards, Bluetooth adapters, wiring and the shoulder servo (1.1). -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.090" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.025417" ixy="0" ixz="0" iyy="0.073708" iyz="0" izz="0.085042"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <geometry><box size="0.40 0.21 0.13"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <geometry><box size="0.40 0.21 0.13"/></geometry>
    </collision>
  </link>

  <!-- A crawler: rubber blocks on a chain over three sprockets, 400 mm long, 60 mm wide,
       140 mm high, modelled as a stadium (a 260 mm box between two 70 mm-radius end
       sprockets) so that it rolls onto edges instead of catching on them.
       1.2 kg: rubber blocks (0.5), chain (0.4), three sprockets and axles (0.3).
       Inertia of the 400 x 60 x 140 mm envelope. -->
  <link name="left_track">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00232" ixy="0" ixz="0" iyy="0.01796" iyz="0" izz="0.01636"/>
    </inertial>
    <visual>
      <geometry><box size="0.26 0.06 0.14"/></geometry>
      <material name="rubber_black"/>
    </visual>
    <visual>
      <origin xyz="0.13 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.07" length="0.06"/></geometry>
      <material name="rubber_black"/>
    </visual>
    <visual>
      <origin xyz="-0.13 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.07" length="0.06"/></geometry>
      <material name="rubber_black"/>
    </visual>
    <collision>
      <geometry><box size="0.26 0.06 0.14"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.13 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.07" length="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.13 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.07" length="0.06"/></geometry>
    </collision>
  </link>
  <joint name="left_track_mount" type="fixed">
    <parent link="base_link"/>
    <child link="left_track"/>
    <origin xyz="0 0.135 0.07" rpy="0 0 0"/>
  </joint>

  <link name="right_track">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00232" ixy="0" ixz="0" iyy="0.01796" iyz="0" izz="0.01636"/>
    </inertial>
    <visual>
      <geometry><box size="0.26 0.06 0.14"/></geometry>
      <material name="rubber_black"/>
    </visual>
    <visual>
      <origin xyz="0.13 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.07" length="0.06"/></geometry>
      <material name="rubber_black"/>
    </visual>
    <visual>
      <origin xyz="-0.13 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.07" length="0.06"/></geometry>
      <material name="rubber_black"/>
    </visual>
    <collision>
      <geometry><box size="0.26 0.06 0.14"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.13 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.07" length="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.13 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.07" length="0.06"/></geometry>
    </collision>
  </link>
  <joint name="right_track_mount" type="fixed">
    <parent link="base_link"/>
    <child link="right_track"/>
    <origin xyz="0 -0.135 0.07" rpy="0 0 0"/>
  </joint>

  <!-- The body's upper surface: sensor heights are measured from here. -->
  <link name="body_top"/>
  <joint name="body_top_mount" type="fixed">
    <parent link="base_link"/>
    <child link="body_top"/>
    <origin xyz="0 0 0.16" rpy="0 0 0"/>
  </joint>

  <!-- The 3-axis accelerometer on the main board, axes aligned with base_link. -->
  <link name="imu_link"/>
  <joint name="imu_mount" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="-0.05 0 0.10" rpy="0 0 0"/>
  </joint>

  <!-- Arm. Three revolute joints about the robot's lateral (y) axis; positive angles lean
       the arm forward and pitch the sensor nose-down. Servos: high-torque 270-degree RC
       servos (about 2.5 N m stall at 7.4 V, 0.2 s per 60 degrees = 5.2 rad/s no-load);
       holding the sensor at full horizontal reach needs about 1.2 N m at the shoulder. -->
  <joint name="shoulder_pitch" type="revolute">
    <parent link="base_link"/>
    <child link="upper_arm"/>
    <!-- on the front of the upper surface, 20 mm bracket -->
    <origin xyz="0.14 0 0.18" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3562" upper="2.3562" effort="2.5" velocity="5.2"/>
    <dynamics damping="0.02" friction="0.0"/>
  </joint>

  <!-- 160 mm aluminium channel (0.10 kg) carrying the two elbow servos (2 x 0.06 kg)
       at its far end: 0.22 kg, centre of mass 110 mm up the link. -->
  <link name="upper_arm">
    <inertial>
      <origin xyz="0 0 0.11" rpy="0 0 0"/>
      <mass value="0.22"/>
      <inertia ixx="0.00063983" ixy="0" ixz="0" iyy="0.00061050" iyz="0" izz="0.00006233"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.05 0.18"/></geometry>
      <material name="aluminium"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.05 0.18"/></geometry>
    </collision>
  </link>

  <!-- The elbow is two RC servos in series (paper sec. III-B: "to make the sensor flat
       easily when folded"), so it turns further than one servo: +-170 deg, which lets the
       arm fold the sensor down onto the upper surface and lift it straight up above the
       shoulder. -->
  <joint name="elbow_pitch" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0 0 0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9671" upper="2.9671" effort="2.5" velocity="5.2"/>
    <dynamics damping="0.02" friction="0.0"/>
  </joint>

  <!-- 160 mm channel (0.10 kg) with the wrist servo and the sensor yoke (0.06 kg) at its
       far end: 0.16 kg, centre of mass 100 mm up the link. -->
  <link name="forearm">
    <inertial>
      <origin xyz="0 0 0.10" rpy="0 0 0"/>
      <mass value="0.16"/>
      <inertia ixx="0.00037467" ixy="0" ixz="0" iyy="0.00035333" iyz="0" izz="0.00004533"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.05 0.16"/></geometry>
      <material name="aluminium"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.05 0.16"/></geometry>
    </collision>
  </link>

  <joint name="wrist_pitch" type="revolute">
    <parent link="forearm"/>
    <child link="laser"/>
    <origin xyz="0 0 0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3562" upper="2.3562" effort="1.0" velocity="5.2"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>

  <!-- Hokuyo URG-04LX: 50 x 50 x 70 mm, 160 g (datasheet). The frame is the scan origin,
       which sits 20 mm below the top of the case. -->
  <link name="laser">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.16"/>
      <inertia ixx="0.00009867" ixy="0" ixz="0" iyy="0.00009867" iyz="0" izz="0.00006667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.07"/></geometry>
      <material name="hokuyo_orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.07"/></geometry>
    </collision>
  </link>
</robot>
