<!-- A three-finger hand made for the tests, in MJCF, that needs what import must do without:
     an actuator plugin declared in <extension> (simulation code), mesh geoms whose files do not
     exist (the fingertips' meshes keep their positions), a material naming a texture whose file
     does not exist, and a height field. Fingers a and b flex about y (two joints each); finger
     c spreads about x, then flexes about y. Lines naming a plugin, mesh, texture, material or
     height field can be dropped to leave a model MuJoCo loads as it is (the tests' reference). -->
<mujoco model="plugin-hand">
  <compiler angle="radian"/>
  <extension>
    <plugin plugin="acme.servo_pid">
      <instance name="servo"><config key="kp" value="40"/></instance>
    </plugin>
  </extension>
  <asset>
    <texture name="skin_tex" type="2d" file="missing_skin.png"/>
    <material name="skin" texture="skin_tex" rgba="0.8 0.7 0.6 1"/>
    <mesh name="tip_mesh" file="missing_tip.stl"/>
    <hfield name="ground" file="missing_ground.png" size="1 1 0.1 0.1"/>
  </asset>
  <default>
    <default class="flex"><joint type="hinge" axis="0 1 0" range="-0.3 1.4"/></default>
  </default>
  <worldbody>
    <geom type="hfield" hfield="ground"/>
    <body name="palm" pos="0 0 0.1">
      <body name="a1" pos="0.04 0.02 0.05">
        <joint name="a_prox" class="flex"/>
        <body name="a2" pos="0 0 0.05">
          <joint name="a_dist" class="flex"/>
          <body name="a_tip" pos="0 0 0.04">
            <geom type="mesh" mesh="tip_mesh" pos="0.008 0 0.012" material="skin"/>
          </body>
        </body>
      </body>
      <body name="b1" pos="0.04 -0.02 0.05">
        <joint name="b_prox" class="flex"/>
        <body name="b2" pos="0 0 0.05">
          <joint name="b_dist" class="flex"/>
          <body name="b_tip" pos="0 0 0.04">
            <geom type="mesh" mesh="tip_mesh" pos="0.008 0 0.012" material="skin"/>
          </body>
        </body>
      </body>
      <body name="c1" pos="-0.04 0 0.03">
        <joint name="c_spread" type="hinge" axis="1 0 0" range="-0.5 0.5"/>
        <body name="c2" pos="0 0 0.02">
          <joint name="c_flex" class="flex"/>
          <body name="c_tip" pos="0 0 0.05">
            <geom type="mesh" mesh="tip_mesh" pos="-0.008 0 0.012" material="skin"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <plugin joint="a_prox" plugin="acme.servo_pid" instance="servo"/>
    <motor name="a_dist_motor" joint="a_dist"/>
    <motor name="b_prox_motor" joint="b_prox"/>
    <motor name="b_dist_motor" joint="b_dist"/>
    <motor name="c_spread_motor" joint="c_spread"/>
    <motor name="c_flex_motor" joint="c_flex"/>
  </actuator>
</mujoco>
