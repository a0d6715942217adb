<?xml version="1.0"?>
<!-- A branching tree with revolute, prismatic, continuous and fixed joints,
     skewed origins and a non-unit axis; the longest chain ends in "tool". -->
<robot name="tree_rpr">
  <link name="base"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l4"/>
  <link name="tool"/>
  <link name="side"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="1" velocity="1"/>
  </joint>
  <joint name="side_joint" type="revolute">
    <parent link="l1"/>
    <child link="side"/>
    <origin xyz="0 0.3 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="prismatic">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.25 -0.1 0.05" rpy="-0.4 0.7 0.1"/>
    <axis xyz="1 2 2"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <joint name="j3" type="continuous">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0 0.4 0.1" rpy="1.2 0.3 -0.6"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="0.3 0 -0.2" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="l4"/>
    <child link="tool"/>
    <origin xyz="0.05 0.02 0.15" rpy="0.1 0.2 0.3"/>
  </joint>
</robot>
