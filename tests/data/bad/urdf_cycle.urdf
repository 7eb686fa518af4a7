<?xml version="1.0"?>
<!-- link1 -> link2 -> link1: a cycle of joints (urdfdom would leak the links it ties together) -->
<robot name="arm">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <joint name="j1" type="revolute"><parent link="link2"/><child link="link1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
