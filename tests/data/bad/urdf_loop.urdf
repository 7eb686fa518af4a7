<?xml version="1.0"?>
<!-- link2 is the child of two joints: a loop base_link -> link1 -> link2 <- base_link -->
<robot name="arm">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="link1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="base_link"/><child link="link2"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
