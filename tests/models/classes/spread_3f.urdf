<?xml version="1.0"?>
<!-- A three-finger hand made for the tests: fingers a and b sit on one spread link that the
     palm turns about a tilted axis (joint spread, shared by both); finger c sits on the palm.
     Mimic joints: c_rot follows the shared spread joint (a coupling to a shared joint), c_dist
     follows c_prox (within a finger), b_dist follows a_dist (across fingers). Each tip's
     collision box is off its joints' axes. The mesh files do not exist. -->
<robot name="spread-3f">
  <link name="palm"><visual><geometry><mesh filename="package://nowhere/palm.stl"/></geometry></visual></link>
  <link name="spread_link"/>
  <link name="a1"/><link name="a2"/>
  <link name="a_tip"><collision><origin xyz="0.004 0.002 0.018"/><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
  <link name="b1"/><link name="b2"/>
  <link name="b_tip"><collision><origin xyz="0.003 -0.002 0.02"/><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
  <link name="c0"/><link name="c1"/><link name="c2"/>
  <link name="c_tip"><collision><origin xyz="-0.004 0.003 0.021"/><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
  <link name="camera"/>
  <joint name="camera_mount" type="fixed"><parent link="palm"/><child link="camera"/><origin xyz="0 0 0.01"/></joint>
  <joint name="spread" type="revolute">
    <parent link="palm"/><child link="spread_link"/><origin xyz="0.01 0.035 0.02" rpy="0.2 -0.1 0"/>
    <axis xyz="0 0 1"/><limit lower="-0.6" upper="0.6" effort="1" velocity="1"/>
  </joint>
  <joint name="a_prox" type="revolute">
    <parent link="spread_link"/><child link="a1"/><origin xyz="0.025 0.01 0.03" rpy="0 0 0.3"/>
    <axis xyz="1 0 0"/><limit lower="-0.3" upper="1.4" effort="1" velocity="1"/>
  </joint>
  <joint name="a_dist" type="revolute">
    <parent link="a1"/><child link="a2"/><origin xyz="0 0.004 0.045"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <joint name="a_tip_mount" type="fixed"><parent link="a2"/><child link="a_tip"/><origin xyz="0 0 0.035"/></joint>
  <joint name="b_prox" type="revolute">
    <parent link="spread_link"/><child link="b1"/><origin xyz="-0.025 0.01 0.03" rpy="0 0 -0.25"/>
    <axis xyz="1 0 0"/><limit lower="-0.3" upper="1.4" effort="1" velocity="1"/>
  </joint>
  <joint name="b_dist" type="revolute">
    <parent link="b1"/><child link="b2"/><origin xyz="0 -0.003 0.045"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="1.5" effort="1" velocity="1"/>
    <mimic joint="a_dist" multiplier="1" offset="0"/>
  </joint>
  <joint name="b_tip_mount" type="fixed"><parent link="b2"/><child link="b_tip"/><origin xyz="0 0 0.035"/></joint>
  <joint name="c_rot" type="revolute">
    <parent link="palm"/><child link="c0"/><origin xyz="0 -0.04 0.02" rpy="0 0 3.14159265"/>
    <axis xyz="0 0 1"/><limit lower="-0.8" upper="0.8" effort="1" velocity="1"/>
    <mimic joint="spread" multiplier="-1.5" offset="0"/>
  </joint>
  <joint name="c_prox" type="revolute">
    <parent link="c0"/><child link="c1"/><origin xyz="0 0.005 0.03"/>
    <axis xyz="1 0 0"/><limit lower="-0.3" upper="1.4" effort="1" velocity="1"/>
  </joint>
  <joint name="c_dist" type="revolute">
    <parent link="c1"/><child link="c2"/><origin xyz="0 0 0.045"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="1.5" effort="1" velocity="1"/>
    <mimic joint="c_prox" multiplier="0.8" offset="0.1"/>
  </joint>
  <joint name="c_tip_mount" type="fixed"><parent link="c2"/><child link="c_tip"/><origin xyz="0 0 0.035"/></joint>
</robot>
