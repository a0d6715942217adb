<robot name="mimic">
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/><link name="h"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2"/></joint>
  <joint name="side" type="prismatic"><parent link="b"/><child link="h"/><axis xyz="1 0 0"/><limit lower="0" upper="0.04"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0.2 0 0" rpy="0.1 0 0"/><axis xyz="0 1 0"/><mimic joint="j1" multiplier="-1.5" offset="0.3"/></joint>
  <joint name="f" type="prismatic"><parent link="c"/><child link="d"/><axis xyz="0 0 1"/><limit lower="0" upper="0.04"/><mimic joint="side"/></joint>
</robot>
