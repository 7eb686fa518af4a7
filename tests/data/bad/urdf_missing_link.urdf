<?xml version="1.0"?>
<!-- joint j2 names a child link that is not defined -->
<robot name="arm">
  <link name="base_link"/>
  <link name="link1"/>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="link1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link9"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
