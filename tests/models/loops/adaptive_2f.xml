<!-- A two-sided adaptive gripper made for the tests, in MJCF, its joints about axes parallel to
     the palm's y. Side r is a four-bar: palm, r_prox (joint r_prox), r_dist (joint r_dist, the
     fingertip's link) and the crank r_crank, whose end a `connect` pins to r_dist. Side l is a
     five-bar: the crank l_crank carries a link l_link (joint l_link) pinned to l_dist. A joint
     equality moves the two cranks together (l_crank = r_crank) and one actuator pulls a fixed
     tendon over both cranks: one motor closes both sides. -->
<mujoco model="adaptive-2f">
  <compiler angle="radian"/>
  <default>
    <default class="pin"><joint type="hinge" axis="0 1 0"/></default>
  </default>
  <worldbody>
    <body name="palm">
      <geom type="box" size="0.05 0.02 0.02"/>
      <body name="r_prox" pos="0.02 0 0.03">
        <joint name="r_prox" class="pin" range="-0.4 0.8"/>
        <body name="r_dist" pos="0 0 0.05">
          <joint name="r_dist" class="pin" range="-0.6 0.9"/>
          <body name="r_tip" pos="0 0 0.03"><site name="r_pad" pos="0.004 0 0.002"/></body>
        </body>
      </body>
      <body name="r_crank" pos="0.04 0 0.03">
        <joint name="r_crank" class="pin" range="-0.5 0.7"/>
      </body>
      <body name="l_prox" pos="-0.02 0 0.03" euler="0 0 3.14159265">
        <joint name="l_prox" class="pin" range="-0.4 0.8"/>
        <body name="l_dist" pos="0 0 0.05">
          <joint name="l_dist" class="pin" range="-0.6 0.9"/>
          <body name="l_tip" pos="0 0 0.03"><site name="l_pad" pos="0.004 0 0.001"/></body>
        </body>
      </body>
      <body name="l_crank" pos="-0.04 0 0.03" euler="0 0 3.14159265">
        <joint name="l_crank" class="pin" range="-0.5 0.7"/>
        <body name="l_link" pos="0 0 0.03">
          <joint name="l_link" class="pin" range="-0.9 0.9"/>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="r_pin" body1="r_dist" body2="r_crank" anchor="0.01 0 0.012"/>
    <connect name="l_pin" body1="l_dist" body2="l_link" anchor="0.01 0 0.012"/>
    <joint name="sides" joint1="l_crank" joint2="r_crank" polycoef="0 1 0 0 0"/>
  </equality>
  <tendon>
    <fixed name="close"><joint joint="r_crank" coef="0.5"/><joint joint="l_crank" coef="0.5"/></fixed>
  </tendon>
  <actuator><position name="grip" tendon="close" kp="10"/></actuator>
  <!-- a key that does not close the loops (r_prox, r_dist, r_crank, l_prox, l_dist, l_crank, l_link) -->
  <keyframe><key name="half" qpos="0.1 -0.2 -0.05 0.1 -0.2 -0.05 0.1"/></keyframe>
</mujoco>
