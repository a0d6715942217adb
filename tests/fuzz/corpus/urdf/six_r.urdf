<?xml version="1.0"?>
<!-- A 6R arm with a spherical wrist (a generic industrial layout, our own
     dimensions) for the IK tests. -->
<robot name="six_r">
  <link name="base"/><link name="a1"/><link name="a2"/><link name="a3"/>
  <link name="a4"/><link name="a5"/><link name="a6"/><link name="flange"/>
  <joint name="q1" type="revolute"><parent link="base"/><child link="a1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1" effort="1" velocity="1"/></joint>
  <joint name="q2" type="revolute"><parent link="a1"/><child link="a2"/>
    <origin xyz="0.05 0 0.1"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="q3" type="revolute"><parent link="a2"/><child link="a3"/>
    <origin xyz="0 0 0.45"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="1" velocity="1"/></joint>
  <joint name="q4" type="revolute"><parent link="a3"/><child link="a4"/>
    <origin xyz="0.1 0 0.05"/><axis xyz="1 0 0"/><limit lower="-3.1" upper="3.1" effort="1" velocity="1"/></joint>
  <joint name="q5" type="revolute"><parent link="a4"/><child link="a5"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="q6" type="revolute"><parent link="a5"/><child link="a6"/>
    <origin xyz="0.08 0 0"/><axis xyz="1 0 0"/><limit lower="-3.1" upper="3.1" effort="1" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="a6"/><child link="flange"/>
    <origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/></joint>
</robot>
