<?xml version="1.0"?>
<robot name="arm">
  <link name="base_link"/>
  <link name="link1"/>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="link1"/>
    <limit lower="-1e300" upper="1e300" effort="1" velocity="1"/></joint>
</robot>
