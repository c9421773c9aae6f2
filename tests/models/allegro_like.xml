<!-- An Allegro-like right hand made for the tests, in MJCF: the kinematics of the real
     Allegro hand's URDF (tests/models/real/allegro_hand_right.urdf: its joint origins,
     axes and limits, in metres and radians), with capsules for links and a site at each
     fingertip. Index, middle and ring fingers: an abduction joint about the finger's own z,
     then three flexion joints about y; the thumb: four joints. Each body without a geom in
     the URDF has a small one here, so that MuJoCo compiles the model. -->
<mujoco model="allegro-like right hand">
  <compiler angle="radian" eulerseq="XYZ"/>
  <default>
    <joint type="hinge" limited="true"/>
    <geom type="capsule" size="0.009" rgba="0.2 0.2 0.2 1"/>
  </default>
  <worldbody>
    <body name="palm">
      <geom type="box" size="0.0204 0.0565 0.0475" pos="-0.0093 0 -0.0475"/>
      <body name="index_base" pos="0 0.0435 -0.001542" euler="-0.08726646255 0 0">
        <joint name="index_abd" axis="0 0 1" range="-0.47 0.47"/>
        <geom fromto="0 0 0 0 0 0.0164"/>
        <body name="index_prox" pos="0 0 0.0164">
          <joint name="index_1" axis="0 1 0" range="-0.196 1.61"/>
          <geom fromto="0 0 0 0 0 0.054"/>
          <body name="index_mid" pos="0 0 0.054">
            <joint name="index_2" axis="0 1 0" range="-0.174 1.709"/>
            <geom fromto="0 0 0 0 0 0.0384"/>
            <body name="index_dist" pos="0 0 0.0384">
              <joint name="index_3" axis="0 1 0" range="-0.227 1.618"/>
              <geom fromto="0 0 0 0 0 0.0267"/>
              <body name="index_tip" pos="0 0 0.0387"><geom type="sphere" size="0.012"/><site name="index_pad"/></body>
            </body>
          </body>
        </body>
      </body>
      <body name="middle_base" pos="0 0 0.0007">
        <joint name="middle_abd" axis="0 0 1" range="-0.47 0.47"/>
        <geom fromto="0 0 0 0 0 0.0164"/>
        <body name="middle_prox" pos="0 0 0.0164">
          <joint name="middle_1" axis="0 1 0" range="-0.196 1.61"/>
          <geom fromto="0 0 0 0 0 0.054"/>
          <body name="middle_mid" pos="0 0 0.054">
            <joint name="middle_2" axis="0 1 0" range="-0.174 1.709"/>
            <geom fromto="0 0 0 0 0 0.0384"/>
            <body name="middle_dist" pos="0 0 0.0384">
              <joint name="middle_3" axis="0 1 0" range="-0.227 1.618"/>
              <geom fromto="0 0 0 0 0 0.0267"/>
              <body name="middle_tip" pos="0 0 0.0387"><geom type="sphere" size="0.012"/><site name="middle_pad"/></body>
            </body>
          </body>
        </body>
      </body>
      <body name="ring_base" pos="0 -0.0435 -0.001542" euler="0.08726646255 0 0">
        <joint name="ring_abd" axis="0 0 1" range="-0.47 0.47"/>
        <geom fromto="0 0 0 0 0 0.0164"/>
        <body name="ring_prox" pos="0 0 0.0164">
          <joint name="ring_1" axis="0 1 0" range="-0.196 1.61"/>
          <geom fromto="0 0 0 0 0 0.054"/>
          <body name="ring_mid" pos="0 0 0.054">
            <joint name="ring_2" axis="0 1 0" range="-0.174 1.709"/>
            <geom fromto="0 0 0 0 0 0.0384"/>
            <body name="ring_dist" pos="0 0 0.0384">
              <joint name="ring_3" axis="0 1 0" range="-0.227 1.618"/>
              <geom fromto="0 0 0 0 0 0.0267"/>
              <body name="ring_tip" pos="0 0 0.0387"><geom type="sphere" size="0.012"/><site name="ring_pad"/></body>
            </body>
          </body>
        </body>
      </body>
      <body name="thumb_base" pos="-0.0182 0.019333 -0.045987" euler="0 -1.65806278845 -1.5707963259">
        <joint name="thumb_rot" axis="-1 0 0" range="0.263 1.396"/>
        <geom fromto="0 0 0 -0.027 0.005 0.0399"/>
        <body name="thumb_prox" pos="-0.027 0.005 0.0399">
          <joint name="thumb_1" axis="0 0 1" range="-0.105 1.163"/>
          <geom fromto="0 0 0 0 0 0.0177"/>
          <body name="thumb_mid" pos="0 0 0.0177">
            <joint name="thumb_2" axis="0 1 0" range="-0.189 1.644"/>
            <geom fromto="0 0 0 0 0 0.0514"/>
            <body name="thumb_dist" pos="0 0 0.0514">
              <joint name="thumb_3" axis="0 1 0" range="-0.162 1.719"/>
              <geom fromto="0 0 0 0 0 0.0423"/>
              <body name="thumb_tip" pos="0 0 0.0423"><geom type="sphere" size="0.012"/><site name="thumb_pad"/></body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
