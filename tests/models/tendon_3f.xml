<!-- A three-finger hand made for the tests and the tutorial, in MJCF, with actuators as the
     Shadow hand has them: fingers ff and mf each have a spread joint (j4), a proximal flexion
     joint (j3) and two distal flexion joints (j2, j1) that one actuator drives through a fixed
     tendon over both (the tendon is pulled, not held: its joints stay free), so a finger has
     four joints and three actuators; the thumb has three joints, each with its own actuator.
     Each fingertip carries a pad geom off its joints' axes. The palm's mesh file does not exist. -->
<mujoco model="tendon-3f">
  <compiler angle="radian"/>
  <asset><mesh name="palm_mesh" file="missing_palm.stl"/></asset>
  <default>
    <default class="spread"><joint type="hinge" axis="0 1 0" range="-0.35 0.35"/></default>
    <default class="flex"><joint type="hinge" axis="1 0 0" range="-0.2 1.5"/></default>
    <default class="pad"><geom type="sphere" size="0.007"/></default>
  </default>
  <worldbody>
    <body name="palm" pos="0 0 0.1">
      <geom type="mesh" mesh="palm_mesh"/>
      <body name="ff_knuckle" pos="0.033 0 0.09">
        <joint name="ff_j4" class="spread"/>
        <body name="ff_proximal">
          <joint name="ff_j3" class="flex"/>
          <body name="ff_middle" pos="0 0 0.045">
            <joint name="ff_j2" class="flex"/>
            <body name="ff_distal" pos="0 0 0.025">
              <joint name="ff_j1" class="flex"/>
              <body name="ff_tip" pos="0 0 0.026"><geom name="ff_pad" class="pad" pos="0 -0.006 0.002"/></body>
            </body>
          </body>
        </body>
      </body>
      <body name="mf_knuckle" pos="0.011 0 0.095">
        <joint name="mf_j4" class="spread"/>
        <body name="mf_proximal">
          <joint name="mf_j3" class="flex"/>
          <body name="mf_middle" pos="0 0 0.05">
            <joint name="mf_j2" class="flex"/>
            <body name="mf_distal" pos="0 0 0.025">
              <joint name="mf_j1" class="flex"/>
              <body name="mf_tip" pos="0 0 0.026"><geom name="mf_pad" class="pad" pos="0 -0.006 0.002"/></body>
            </body>
          </body>
        </body>
      </body>
      <body name="th_base" pos="-0.03 -0.01 0.03" euler="0 -0.6 0.4">
        <joint name="th_j3" type="hinge" axis="0 0 1" range="-1 1"/>
        <body name="th_proximal" pos="0 0 0.038">
          <joint name="th_j2" type="hinge" axis="0 1 0" range="-0.5 0.9"/>
          <body name="th_distal" pos="0 0 0.032">
            <joint name="th_j1" type="hinge" axis="0 1 0" range="-0.3 1.4"/>
            <body name="th_tip" pos="0 0 0.028"><geom name="th_pad" class="pad" pos="0.006 0 0.002"/></body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="ff_t0"><joint joint="ff_j2" coef="1"/><joint joint="ff_j1" coef="1"/></fixed>
    <fixed name="mf_t0"><joint joint="mf_j2" coef="1"/><joint joint="mf_j1" coef="1"/></fixed>
  </tendon>
  <actuator>
    <position name="ff_a4" joint="ff_j4" kp="1"/>
    <position name="ff_a3" joint="ff_j3" kp="1"/>
    <position name="ff_a0" tendon="ff_t0" kp="1"/>
    <position name="mf_a4" joint="mf_j4" kp="1"/>
    <position name="mf_a3" joint="mf_j3" kp="1"/>
    <position name="mf_a0" tendon="mf_t0" kp="1"/>
    <position name="th_a3" joint="th_j3" kp="1"/>
    <position name="th_a2" joint="th_j2" kp="1"/>
    <position name="th_a1" joint="th_j1" kp="1"/>
  </actuator>
</mujoco>
