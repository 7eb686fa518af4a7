<?xml version="1.0"?>
<!-- Denso VM-6083 with the collision solids of denso_vm6083.urdf as STL meshes (scenes/meshes/denso/, paths relative to this file; cylinders as 48-sided prisms around them). Written by scripts/denso_urdf.py. -->
<robot name="denso_vm6083">
  <link name="base_link"/>
  <link name="link1">
    <collision name="turret">
      <origin xyz="0.0 0.0 0.2875" rpy="0.0 0.0 0.0"/>
      <geometry><mesh filename="meshes/denso/turret.stl"/></geometry>
    </collision>
    <collision name="shoulder">
      <origin xyz="0.09 0.0 0.475"/>
      <geometry><mesh filename="meshes/denso/shoulder.stl"/></geometry>
    </collision>
  </link>
  <link name="link2">
    <collision name="upper_arm">
      <origin xyz="0.1925 0.0 0.0" rpy="0.0 1.5707963267948966 0.0"/>
      <geometry><mesh filename="meshes/denso/upper_arm.stl"/></geometry>
    </collision>
  </link>
  <link name="link3">
    <collision name="elbow">
      <origin xyz="-0.05 0.0 0.0"/>
      <geometry><mesh filename="meshes/denso/elbow.stl"/></geometry>
    </collision>
    <collision name="forearm">
      <origin xyz="-0.1 -0.2225 0.0" rpy="1.5707963267948966 0.0 0.0"/>
      <geometry><mesh filename="meshes/denso/forearm.stl"/></geometry>
    </collision>
  </link>
  <link name="link4"/>
  <link name="link5">
    <collision name="wrist">
      <origin xyz="0.0 -0.045 0.0" rpy="1.5707963267948966 0.0 0.0"/>
      <geometry><mesh filename="meshes/denso/wrist.stl"/></geometry>
    </collision>
  </link>
  <link name="link6"/>
  <link name="flange">
    <collision name="nozzle">
      <origin xyz="0.0 0.0 0.075" rpy="0.0 0.0 0.0"/>
      <geometry><mesh filename="meshes/denso/nozzle.stl"/></geometry>
    </collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100" velocity="3"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.18 0.0 0.475" rpy="-1.5707963267948966 -1.5707963267948966 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="2.356194490192345" effort="100" velocity="3"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.385 0.0 0.0" rpy="0.0 0.0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.17453292519943295" upper="2.8797932657906435" effort="100" velocity="3"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="-0.1 0.0 0.0" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.2288591161895095" upper="3.2288591161895095" effort="100" velocity="3"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.0 0.0 0.445" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="100" velocity="3"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.0 0.0 0.0" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="100" velocity="3"/>
  </joint>
  <joint name="flange_joint" type="fixed">
    <parent link="link6"/>
    <child link="flange"/>
    <origin xyz="0.0 0.0 0.09" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
