<?xml version="1.0"?>
<robot name="two">
  <link name="wam_base"type="fixed"/>
  <link name="l1"/><link name="wam_tool_plate"/>
  <joint name="jÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ1" type="revolute">
    <parent link="wam_base"/><child link="l1"/>
  ="0 0 0"/><axis xÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒÒyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="10" velocity="1"/>
  </joint>
  <joint name="gripper_finger_right_join2" type="revolute">
    <parent link="l1"/><child link="wam_tool_plate"/>yz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="fixed_tip" type="fixed">
    <parent link="wam_tool_plate"/><child link="l2"/>
  </joint>
  <link name="l2áÐÁõÃÐbot>
Î