<!-- A two-finger hand made for the tests, in MJCF, whose fingertip pads are rotated in their
     tip bodies: finger a's box pad is turned so that its face normal (the box's z axis) lies along
     its last joint's axis, finger b's at a generic angle. A contact type that needs a normal
     takes it from the pad's frame. -->
<mujoco model="pads-2f">
  <compiler angle="radian"/>
  <worldbody>
    <body name="palm">
      <body name="a1" pos="0.03 0.01 0.05">
        <joint name="a_prox" type="hinge" axis="1 0 0" range="-0.5 0.5"/>
        <geom name="a_link" type="capsule" size="0.005" fromto="0 0 0 0 0 0.04"/>
        <body name="a_tip" pos="0 0 0.04">
          <joint name="a_dist" type="hinge" axis="0 1 0" range="-0.2 1.2"/>
          <geom name="a_pad" type="box" size="0.008 0.008 0.002" pos="0.01 0 0.03" euler="1.5707963267948966 0 0"/>
        </body>
      </body>
      <body name="b1" pos="-0.03 0 0.05">
        <joint name="b_prox" type="hinge" axis="1 0 0" range="-0.5 0.5"/>
        <geom name="b_link" type="capsule" size="0.005" fromto="0 0 0 0 0 0.04"/>
        <body name="b_tip" pos="0 0 0.04">
          <joint name="b_dist" type="hinge" axis="0 1 0" range="-0.2 1.2"/>
          <geom name="b_pad" type="box" size="0.008 0.008 0.002" pos="0 0.004 0.03" euler="0.5 0.7 0.9"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
