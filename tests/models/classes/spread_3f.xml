<!-- A three-finger hand made for the tests, in MJCF: fingers a and b sit on a link that two
     joints of their own carry from the palm (spread about the palm's z, then tilt about an
     axis that does not meet it), shared by both; finger c sits on the palm. Joint equalities:
     c_rot follows spread (a coupling to a shared joint), b_dist follows a_dist (across fingers). -->
<mujoco model="spread-3f-mjcf">
  <compiler angle="radian"/>
  <default>
    <default class="flex"><joint type="hinge" axis="1 0 0" range="-0.3 1.4"/></default>
  </default>
  <worldbody>
    <body name="palm" pos="0 0 0.1">
      <body name="spread_link" pos="0.01 0.035 0.02">
        <joint name="spread" type="hinge" axis="0 0 1" range="-0.6 0.6"/>
        <body name="tilt_link" pos="0.004 0.012 0.015">
          <joint name="tilt" type="hinge" axis="0 1 0.2" range="-0.4 0.4"/>
          <body name="a1" pos="0.025 0.01 0.03" euler="0 0 0.3">
            <joint name="a_prox" class="flex"/>
            <body name="a2" pos="0 0.004 0.045">
              <joint name="a_dist" class="flex"/>
              <body name="a_tip" pos="0 0 0.035"><geom name="a_pad" type="sphere" size="0.006" pos="0.004 0.002 0.018"/></body>
            </body>
          </body>
          <body name="b1" pos="-0.025 0.01 0.03" euler="0 0 -0.25">
            <joint name="b_prox" class="flex"/>
            <body name="b2" pos="0 -0.003 0.045">
              <joint name="b_dist" class="flex"/>
              <body name="b_tip" pos="0 0 0.035"><geom name="b_pad" type="sphere" size="0.006" pos="0.003 -0.002 0.02"/></body>
            </body>
          </body>
        </body>
      </body>
      <body name="c0" pos="0 -0.04 0.02" euler="0 0 3.14159265">
        <joint name="c_rot" type="hinge" axis="0 0 1" range="-0.8 0.8"/>
        <body name="c1" pos="0 0.005 0.03">
          <joint name="c_prox" class="flex"/>
          <body name="c2" pos="0 0 0.045">
            <joint name="c_dist" class="flex"/>
            <body name="c_tip" pos="0 0 0.035"><geom name="c_pad" type="sphere" size="0.006" pos="-0.004 0.003 0.021"/></body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint joint1="c_rot" joint2="spread" polycoef="0 -1.5 0 0 0"/>
    <joint joint1="b_dist" joint2="a_dist" polycoef="0 1 0 0 0"/>
  </equality>
</mujoco>
