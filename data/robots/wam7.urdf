<?xml version="1.0"?>
<!--
  7-DoF Barrett WAM, kinematics only, written from libbarrett's wam7w standard-DH table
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

  effort/velocity are required by the URDF schema; tableclear does not use them (values from
  the WAM's data sheet order of magnitude, not calibrated).
-->
<robot name="barrett_wam7">
  <link name="wam_base"/>
  <link name="wam_link1"/>
  <link name="wam_link2"/>
  <link name="wam_link3"/>
  <link name="wam_link4"/>
  <link name="wam_link5"/>
  <link name="wam_link6"/>
  <link name="wam_link7"/>
  <link name="wam_tool_plate"/>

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
