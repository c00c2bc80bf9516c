<?xml version="1.0"?>
<!--
  7-DoF Barrett WAM: kinematics written from libbarrett's wam7w standard-DH table
  (T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)):

     i   a (m)    alpha     d (m)    limits (rad)
     1   0        -pi/2     0        [-2.6,    2.6]
     2   0         pi/2     0        [-1.985,  1.985]
     3   0.045    -pi/2     0.55     [-2.8,    2.8]
     4  -0.045     pi/2     0        [-0.9,    3.14159]
     5   0        -pi/2     0.30     [-4.55,   1.25]
     6   0         pi/2     0        [-1.5707, 1.5707]
     7   0         0        0.0609   [-3.0,    3.0]

  Mapping to URDF: wam_link<i> is DH frame i-1 rotated by q_i about its z, so joint i's origin is
  the fixed part of row i-1, Tz(d) Tx(a) Rx(alpha) (xyz = [a, 0, d], rpy = [alpha, 0, 0]), and its
  axis is +z. J1 sits 0.346 m above wam_base (the mount). wam_tool_plate is DH frame 7: its +z
  points out of the plate. At q = 0 the arm stands straight up and the plate is 1.2569 m above
  the mount. The gripper's tool centre point (0.12 m further along the plate's +z) is not a link
  here: RobotModel::barrettWam() adds it as the tool offset.

  Collision shapes (what motion planning checks the arm with): one primitive or a few per link,
  sized from the WAM's published dimensions where there are some (0.346 m to J1, the 0.55 m
  upper arm with its 0.045 m elbow offset, the 0.30 m forearm, the 0.0609 m wrist to plate) and
  with radii estimated to enclose the housings (not measured on a real arm: check against
  yours). The gripper on the plate is the thesis's two-finger gripper, open.

  Inertials (what the simulator moves): link masses from Barrett's published WAM inertial
  specifications rounded (link 1 10.77 kg, 2 3.87, 3 1.80, 4 + 5 (elbow and forearm) 2.50
  split 1.20 / 1.30, 6 0.42, 7 0.07 kg), each centred in the link's collision shape with the
  inertia of that solid shape: the right order of magnitude, not Barrett's centres of mass
  (whose frames differ from these). The gripper's are the simulator's (0.3 kg palm, 0.05 kg
  fingers).

  effort is each joint's torque limit (N m) and velocity its speed limit (rad/s): the data
  sheet's order of magnitude, not calibrated. The simulator clamps its joint torques to effort;
  the motion timing keeps to velocity.
-->
<robot name="barrett_wam7">
  <link name="wam_base">
    <!-- base column, mount to J1 -->
    <collision><origin xyz="0 0 0.173" rpy="0 0 0"/><geometry><cylinder radius="0.12" length="0.346"/></geometry></collision>
  </link>
  <link name="wam_link1">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="10.77"/><inertia ixx="0.0620352" ixy="0" ixz="0" iyy="0.0620352" iyz="0" izz="0.0620352"/></inertial>
    <!-- shoulder housing around J1/J2 -->
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.12"/></geometry></collision>
  </link>
  <link name="wam_link2">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="3.87"/><inertia ixx="0.0125388" ixy="0" ixz="0" iyy="0.0125388" iyz="0" izz="0.0125388"/></inertial>
    <!-- shoulder pitch (J2/J3 meet here) -->
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.09"/></geometry></collision>
  </link>
  <link name="wam_link3">
    <inertial><origin xyz="0 0 0.3" rpy="0 0 0"/><mass value="1.8"/><inertia ixx="0.025125" ixy="0" ixz="0" iyy="0.025125" iyz="0" izz="0.00225"/></inertial>
    <!-- upper arm: 0.55 m along z to the elbow, 0.045 m out in x -->
    <collision><origin xyz="0 0 0.30" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>
  </link>
  <link name="wam_link4">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.2"/><inertia ixx="0.002352" ixy="0" ixz="0" iyy="0.002352" iyz="0" izz="0.002352"/></inertial>
    <!-- elbow housing -->
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry></collision>
  </link>
  <link name="wam_link5">
    <inertial><origin xyz="0 0 0.15" rpy="0 0 0"/><mass value="1.3"/><inertia ixx="0.00590146" ixy="0" ixz="0" iyy="0.00590146" iyz="0" izz="0.00131625"/></inertial>
    <!-- forearm: 0.30 m along z to the wrist -->
    <collision><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.22"/></geometry></collision>
  </link>
  <link name="wam_link6">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.42"/><inertia ixx="0.0006048" ixy="0" ixz="0" iyy="0.0006048" iyz="0" izz="0.0006048"/></inertial>
    <!-- wrist (J5/J6/J7 meet here) -->
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <link name="wam_link7">
    <inertial><origin xyz="0 0 0.03" rpy="0 0 0"/><mass value="0.07"/><inertia ixx="5.64375e-05" ixy="0" ixz="0" iyy="5.64375e-05" iyz="0" izz="7.0875e-05"/></inertial>
    <!-- wrist roll body up to the tool plate -->
    <collision><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.06"/></geometry></collision>
  </link>
  <link name="wam_tool_plate">
    <!-- tool plate -->
    <collision><origin xyz="0 0 -0.005" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.01"/></geometry></collision>
  </link>
  <!-- The two-finger gripper (geometry/gripper.hpp), fixed below the tool plate: tool links
       (RobotModel::linkGeometry) that motion planning checks and the simulator replaces with
       its actuated gripper. Sized as geometry::GripperParams' defaults (fingers 0.06 deep,
       0.03 thick, 0.045 long; 0.13 m across the palm), the palm reaching from the plate to the
       closing region, the fingers open (70 mm gap) around the TCP 0.12 m out. -->
  <link name="gripper_palm">
    <inertial><origin xyz="0 0 0.04875" rpy="0 0 0"/><mass value="0.3"/><inertia ixx="0.000540156" ixy="0" ixz="0" iyy="0.000327656" iyz="0" izz="0.0003925"/></inertial>
    <collision><origin xyz="0 0 0.04875" rpy="0 0 0"/><geometry><box size="0.06 0.13 0.0975"/></geometry></collision>
  </link>
  <link name="gripper_finger_left">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="8.85417e-06" ixy="0" ixz="0" iyy="1.21875e-05" iyz="0" izz="4.16667e-06"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.06 0.03 0.045"/></geometry></collision>
  </link>
  <link name="gripper_finger_right">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="8.85417e-06" ixy="0" ixz="0" iyy="1.21875e-05" iyz="0" izz="4.16667e-06"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.06 0.03 0.045"/></geometry></collision>
  </link>

  <joint name="wam_j1" type="revolute">
    <parent link="wam_base"/>
    <child link="wam_link1"/>
    <origin xyz="0 0 0.346" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="60" velocity="2.0"/>
  </joint>
  <joint name="wam_j2" type="revolute">
    <parent link="wam_link1"/>
    <child link="wam_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.985" upper="1.985" effort="60" velocity="2.0"/>
  </joint>
  <joint name="wam_j3" type="revolute">
    <parent link="wam_link2"/>
    <child link="wam_link3"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="45" velocity="2.0"/>
  </joint>
  <joint name="wam_j4" type="revolute">
    <parent link="wam_link3"/>
    <child link="wam_link4"/>
    <origin xyz="0.045 0 0.55" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.14159" effort="30" velocity="2.0"/>
  </joint>
  <joint name="wam_j5" type="revolute">
    <parent link="wam_link4"/>
    <child link="wam_link5"/>
    <origin xyz="-0.045 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.55" upper="1.25" effort="10" velocity="2.5"/>
  </joint>
  <joint name="wam_j6" type="revolute">
    <parent link="wam_link5"/>
    <child link="wam_link6"/>
    <origin xyz="0 0 0.3" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707" upper="1.5707" effort="10" velocity="2.5"/>
  </joint>
  <joint name="wam_j7" type="revolute">
    <parent link="wam_link6"/>
    <child link="wam_link7"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="3" velocity="3.0"/>
  </joint>
  <joint name="wam_tool_plate_joint" type="fixed">
    <parent link="wam_link7"/>
    <child link="wam_tool_plate"/>
    <origin xyz="0 0 0.0609" rpy="0 0 0"/>
  </joint>
  <joint name="gripper_palm_joint" type="fixed">
    <parent link="wam_tool_plate"/>
    <child link="gripper_palm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="gripper_finger_left_joint" type="fixed">
    <parent link="gripper_palm"/>
    <child link="gripper_finger_left"/>
    <origin xyz="0 0.05 0.12" rpy="0 0 0"/>
  </joint>
  <joint name="gripper_finger_right_joint" type="fixed">
    <parent link="gripper_palm"/>
    <child link="gripper_finger_right"/>
    <origin xyz="0 -0.05 0.12" rpy="0 0 0"/>
  </joint>
</robot>
