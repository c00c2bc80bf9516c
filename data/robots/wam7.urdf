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

  effort/velocity are required by the URDF schema; tableclear does not use them (values from
  the WAM's data sheet order of magnitude, not calibrated).
-->
<robot name="barrett_wam7">
  <link name="wam_base">
    <!-- base column, mount to J1 -->
    <collision><origin xyz="0 0 0.173" rpy="0 0 0"/><geometry><cylinder radius="0.12" length="0.346"/></geometry></collision>
  </link>
  <link name="wam_link1">
    <!-- shoulder housing around J1/J2 -->
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.12"/></geometry></collision>
  </link>
  <link name="wam_link2">
    <!-- shoulder pitch (J2/J3 meet here) -->
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.09"/></geometry></collision>
  </link>
  <link name="wam_link3">
    <!-- upper arm: 0.55 m along z to the elbow, 0.045 m out in x -->
    <collision><origin xyz="0 0 0.30" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>
  </link>
  <link name="wam_link4">
    <!-- elbow housing -->
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry></collision>
  </link>
  <link name="wam_link5">
    <!-- forearm: 0.30 m along z to the wrist -->
    <collision><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.22"/></geometry></collision>
  </link>
  <link name="wam_link6">
    <!-- wrist (J5/J6/J7 meet here) -->
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <link name="wam_link7">
    <!-- wrist roll body up to the tool plate -->
    <collision><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.06"/></geometry></collision>
  </link>
  <link name="wam_tool_plate">
    <!-- tool plate, then the two-finger gripper (geometry/gripper.hpp): palm up to the
         closing region, fingers open (70 mm) around the TCP 0.12 m out -->
    <collision><origin xyz="0 0 -0.005" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.01"/></geometry></collision>
    <collision><origin xyz="0 0 0.04875" rpy="0 0 0"/><geometry><box size="0.06 0.11 0.0975"/></geometry></collision>
    <collision><origin xyz="0 0.04 0.12" rpy="0 0 0"/><geometry><box size="0.03 0.01 0.045"/></geometry></collision>
    <collision><origin xyz="0 -0.04 0.12" rpy="0 0 0"/><geometry><box size="0.03 0.01 0.045"/></geometry></collision>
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
</robot>
