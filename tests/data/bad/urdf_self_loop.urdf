<?xml version="1.0"?>
<!-- a prismatic joint whose child is its own parent (found by fuzz_urdf: urdfdom leaked the self-linked link) -->
<robot name="arm">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="link1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="link1"/><child link="link1"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
