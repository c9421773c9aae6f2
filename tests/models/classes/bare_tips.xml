<!-- A two-finger hand made for the tests, in MJCF, like a model whose fingertip meshes are
     stripped: each finger's distal body is its tip, with its last joint at the body's origin.
     Finger a's tip has a mesh geom at its origin (on that joint's axis) and a pad geom off it;
     finger b's tip has nothing but its frame, so its only contact point is on the axis. -->
<mujoco model="bare-tips">
  <compiler angle="radian"/>
  <asset><mesh name="tip_mesh" file="missing_tip.stl"/></asset>
  <default>
    <default class="flex"><joint type="hinge" axis="0 1 0" range="-0.3 1.4"/></default>
  </default>
  <worldbody>
    <body name="palm">
      <body name="a1" pos="0.03 0.02 0.05">
        <joint name="a_prox" type="hinge" axis="1 0 0" range="-0.4 0.4"/>
        <body name="a2" pos="0 0 0.001">
          <joint name="a_mid" class="flex"/>
          <body name="a_tip" pos="0 0 0.05">
            <joint name="a_dist" class="flex"/>
            <geom type="mesh" mesh="tip_mesh"/>
            <geom name="a_pad" type="sphere" size="0.008" pos="0.006 0 0.02"/>
          </body>
        </body>
      </body>
      <body name="b1" pos="-0.03 0 0.05">
        <joint name="b_prox" type="hinge" axis="1 0 0" range="-0.4 0.4"/>
        <body name="b2" pos="0 0 0.001">
          <joint name="b_mid" class="flex"/>
          <body name="b_tip" pos="0 0 0.05">
            <joint name="b_dist" class="flex"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
