<?xml version="1.0"?>
<!-- run with --base-link link1 --tip-link side: side hangs off base_link, not below link1 -->
<robot name="arm">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="side"/>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="link1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="js" type="revolute"><parent link="base_link"/><child link="side"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
