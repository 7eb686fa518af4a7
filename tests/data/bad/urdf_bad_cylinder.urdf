<?xml version="1.0"?>
<robot name="arm">
  <link name="base_link"/>
  <link name="link1">
    <collision>
      <geometry><cylinder radius="0.05" length="-0.3"/></geometry>
    </collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
