<!-- A three-finger hand made for the tests, in MJCF, whose look needs files that do not exist:
     a skybox, a 2-D and a cube texture, materials that name them (one through a default class),
     and a mesh for the palm. Finger a spreads about x, then flexes twice about y; fingers b and c
     flex twice about y, c's axes turned 0.4 rad about z. Each fingertip carries a sphere pad off
     its joints' axes. Lines naming a texture, material or mesh can be dropped to leave a model
     MuJoCo loads as it is (the tests' reference). -->
<mujoco model="textures-hand">
  <compiler angle="radian"/>
  <asset>
    <texture name="sky" type="skybox" file="missing_sky.png"/>
    <texture name="skin_tex" type="2d" file="missing_skin.png"/>
    <texture name="nail_tex" type="cube" file="missing_nail.png"/>
    <material name="skin" texture="skin_tex" rgba="0.8 0.7 0.6 1"/>
    <material name="nail" texture="nail_tex"/>
    <mesh name="palm_mesh" file="missing_palm.obj"/>
  </asset>
  <default>
    <default class="flex"><joint type="hinge" axis="0 1 0" range="-0.2 1.3"/></default>
    <default class="pad"><geom type="sphere" size="0.006" material="nail"/></default>
  </default>
  <worldbody>
    <body name="palm" pos="0 0 0.1">
      <geom type="mesh" mesh="palm_mesh" material="skin"/>
      <body name="a0" pos="0.035 0 0.04">
        <joint name="a_spread" type="hinge" axis="1 0 0" range="-0.4 0.4"/>
        <geom type="capsule" size="0.008" fromto="0 0 0 0 0 0.03" material="skin"/>
        <body name="a1" pos="0 0 0.03">
          <joint name="a_prox" class="flex"/>
          <body name="a2" pos="0 0 0.045">
            <joint name="a_dist" class="flex"/>
            <body name="a_tip" pos="0 0 0.03"><geom name="a_pad" class="pad" pos="0.006 0 0.003"/></body>
          </body>
        </body>
      </body>
      <body name="b1" pos="-0.01 0.03 0.05">
        <joint name="b_prox" class="flex"/>
        <body name="b2" pos="0 0 0.05">
          <joint name="b_dist" class="flex"/>
          <body name="b_tip" pos="0 0 0.035"><geom name="b_pad" class="pad" pos="0.006 0 0.002"/></body>
        </body>
      </body>
      <body name="c1" pos="-0.03 -0.03 0.045" euler="0 0 0.4">
        <joint name="c_prox" class="flex"/>
        <body name="c2" pos="0 0 0.05">
          <joint name="c_dist" class="flex"/>
          <body name="c_tip" pos="0 0 0.035"><geom name="c_pad" class="pad" pos="0.006 0 0.002"/></body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="a_spread_motor" joint="a_spread"/>
    <motor name="a_prox_motor" joint="a_prox"/>
    <motor name="a_dist_motor" joint="a_dist"/>
    <motor name="b_prox_motor" joint="b_prox"/>
    <motor name="b_dist_motor" joint="b_dist"/>
    <motor name="c_prox_motor" joint="c_prox"/>
    <motor name="c_dist_motor" joint="c_dist"/>
  </actuator>
</mujoco>
