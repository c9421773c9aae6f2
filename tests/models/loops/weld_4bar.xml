<!-- A two-finger hand made for the tests, in MJCF, its joints about axes parallel to the palm's y.
     Finger a is a four-bar closed by a weld: the crank a_crank carries a rod a_rod on a hinge at
     its end, and a `weld` makes the rod one with a_dist (a rigid coupler); finger b is a serial RR
     chain. Motors on a_crank, b_prox and b_dist. -->
<mujoco model="weld-4bar">
  <compiler angle="radian"/>
  <default>
    <default class="pin"><joint type="hinge" axis="0 1 0"/></default>
  </default>
  <worldbody>
    <body name="palm">
      <body name="a_prox" pos="0.02 0 0.03">
        <joint name="a_prox" class="pin" range="-0.4 0.8"/>
        <body name="a_dist" pos="0 0 0.05">
          <joint name="a_dist" class="pin" range="-0.7 0.9"/>
          <body name="a_tip" pos="0 0 0.03"><site name="a_pad" pos="0.004 0 0.002"/></body>
        </body>
      </body>
      <body name="a_crank" pos="0.045 0 0.03">
        <joint name="a_crank" class="pin" range="-0.6 0.7"/>
        <body name="a_rod" pos="-0.012 0 0.058">
          <joint name="a_rod" class="pin" range="-1 1"/>
        </body>
      </body>
      <body name="b_prox" pos="-0.02 0 0.03" euler="0 0 3.14159265">
        <joint name="b_prox" class="pin" range="-0.4 0.8"/>
        <body name="b_dist" pos="0 0 0.05">
          <joint name="b_dist" class="pin" range="-0.6 0.9"/>
          <body name="b_tip" pos="0 0 0.03"><site name="b_pad" pos="0.004 0 0.001"/></body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="rigid_coupler" body1="a_dist" body2="a_rod"/>
  </equality>
  <actuator>
    <motor name="m_crank" joint="a_crank"/>
    <motor name="m_bprox" joint="b_prox"/>
    <motor name="m_bdist" joint="b_dist"/>
  </actuator>
</mujoco>
