<?xml version="1.0"?>
<!-- two links without a parent joint -->
<robot name="arm">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="floating_part"/>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="link1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
