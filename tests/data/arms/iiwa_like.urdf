<?xml version="1.0"?>
<!-- A KUKA-iiwa-like arm: seven revolute joints alternating z / y axes (link offsets and limits
     of the LBR iiwa 14 R820 rounded), cylinder visuals, one sphere collision element per link
     (spheres: urdf). Test data for N-joint pose, path and job code; not a datasheet model. -->
<robot name="iiwa_like">
  <link name="base_link">
    <visual><geometry><cylinder radius="0.06" length="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0.08"/><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
  <link name="link_1">
    <visual><geometry><cylinder radius="0.06" length="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0.10"/><geometry><sphere radius="0.09"/></geometry></collision>
  </link>
  <joint name="a1" type="revolute">
    <parent link="base_link"/><child link="link_1"/>
    <origin xyz="0 0 0.1575" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" effort="100" velocity="1.5"/>
  </joint>
  <link name="link_2">
    <visual><geometry><cylinder radius="0.06" length="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0.10"/><geometry><sphere radius="0.08"/></geometry></collision>
  </link>
  <joint name="a2" type="revolute">
    <parent link="link_1"/><child link="link_2"/>
    <origin xyz="0 0 0.2025" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="2.094395" effort="100" velocity="1.5"/>
  </joint>
  <link name="link_3">
    <visual><geometry><cylinder radius="0.06" length="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0.10"/><geometry><sphere radius="0.075"/></geometry></collision>
  </link>
  <joint name="a3" type="revolute">
    <parent link="link_2"/><child link="link_3"/>
    <origin xyz="0 0 0.2045" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" effort="100" velocity="1.5"/>
  </joint>
  <link name="link_4">
    <visual><geometry><cylinder radius="0.06" length="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0.09"/><geometry><sphere radius="0.07"/></geometry></collision>
  </link>
  <joint name="a4" type="revolute">
    <parent link="link_3"/><child link="link_4"/>
    <origin xyz="0 0 0.2155" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-2.094395" upper="2.094395" effort="100" velocity="1.5"/>
  </joint>
  <link name="link_5">
    <visual><geometry><cylinder radius="0.06" length="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0.10"/><geometry><sphere radius="0.065"/></geometry></collision>
  </link>
  <joint name="a5" type="revolute">
    <parent link="link_4"/><child link="link_5"/>
    <origin xyz="0 0 0.1845" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" effort="100" velocity="1.5"/>
  </joint>
  <link name="link_6">
    <visual><geometry><cylinder radius="0.06" length="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0.0"/><geometry><sphere radius="0.065"/></geometry></collision>
  </link>
  <joint name="a6" type="revolute">
    <parent link="link_5"/><child link="link_6"/>
    <origin xyz="0 0 0.2155" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="2.094395" effort="100" velocity="1.5"/>
  </joint>
  <link name="link_7">
    <visual><geometry><cylinder radius="0.06" length="0.2"/></geometry></visual>
  </link>
  <joint name="a7" type="revolute">
    <parent link="link_6"/><child link="link_7"/>
    <origin xyz="0 0 0.081" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.054326" upper="3.054326" effort="100" velocity="1.5"/>
  </joint>
  <link name="flange">
    <visual><geometry><cylinder radius="0.06" length="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0.11"/><geometry><sphere radius="0.044"/></geometry></collision>
  </link>
  <joint name="ee" type="fixed"><parent link="link_7"/><child link="flange"/><origin xyz="0 0 0.045"/></joint>
</robot>
