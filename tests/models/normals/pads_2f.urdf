<?xml version="1.0"?>
<!-- A two-finger hand made for the tests, in URDF, whose fingertip pads are rotated in their
     tip links: finger a's box pad (its collision origin's rpy) is turned so that its face normal,
     the box's z axis, lies along its last joint's axis; finger b's at a generic angle, on a finger
     whose base is turned about the palm's z. A contact type that needs a normal takes it from the
     collision origin's frame. -->
<robot name="pads-2f">
  <link name="palm"/>
  <link name="a1"/>
  <link name="a_tip">
    <collision><origin xyz="0.01 0 0.03" rpy="1.5707963267948966 0 0"/><geometry><box size="0.016 0.016 0.004"/></geometry></collision>
  </link>
  <link name="b1"/>
  <link name="b_tip">
    <collision><origin xyz="0 0.004 0.03" rpy="0.5 0.7 0.9"/><geometry><box size="0.016 0.016 0.004"/></geometry></collision>
  </link>
  <joint name="a_prox" type="revolute">
    <parent link="palm"/><child link="a1"/><origin xyz="0.03 0.01 0.05"/>
    <axis xyz="1 0 0"/><limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <joint name="a_dist" type="revolute">
    <parent link="a1"/><child link="a_tip"/><origin xyz="0 0 0.04"/>
    <axis xyz="0 1 0"/><limit lower="-0.2" upper="1.2" effort="1" velocity="1"/>
  </joint>
  <joint name="b_prox" type="revolute">
    <parent link="palm"/><child link="b1"/><origin xyz="-0.03 0 0.05" rpy="0 0 0.4"/>
    <axis xyz="1 0 0"/><limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <joint name="b_dist" type="revolute">
    <parent link="b1"/><child link="b_tip"/><origin xyz="0 0 0.04"/>
    <axis xyz="0 1 0"/><limit lower="-0.2" upper="1.2" effort="1" velocity="1"/>
  </joint>
</robot>
