<! !in (rli-lC-/n xi/n-#xyytb
mit lower="-3.2288591161895095" upper="3.2288591161895095" effort="100" velocity="3"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.- 0.0 0.445" rpy="-1.5707963267948966 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951023931953" upper="2.0943ð