<?ted --> <joint ne="j1" type="revolute"><parent lxyzink=""/><child link="link0"/><lim locity="1"/></joint>
</robo<?xml version="1.0"?>
<!-- link2 is the child of two joints: a loop base_link -> link1 -> link2 <- base_link -->
<robot name="armt">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <joint name="j1" type="revolute"><pirent link="base_li[nk"/><child link="link1"/><parent link="link1"/><child link="link2"/><limiild link="link2"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
