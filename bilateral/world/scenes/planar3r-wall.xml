<mujoco model="planar3r-wall">
  <!-- bilateral built-in world planar3r-wall: the paper's planar 3R arm (the links of the
       built-in robot planar3r, bilateral/robots/models/planar3r.xml, uniform rods) in a
       horizontal plane, a force/torque sensor at its tool point, a wall 5 cm ahead of the
       tool at the home pose (0.3, 1.4, -0.9) rad and a round post beside it. docs/world.md. -->
  <compiler angle="radian" autolimits="true"/>
  <!-- the loop sets timestep = simulation.dt / simulation.substeps; RK4 as the compiled plant -->
  <option timestep="0.000125" integrator="RK4" gravity="0 0 -9.81" cone="elliptic"/>
  <default>
    <joint damping="0" armature="0" stiffness="0" frictionloss="0"/>
    <!-- the links are drawn, never touch anything: only the tool and the fixtures collide -->
    <geom contype="0" conaffinity="0" density="0"/>
    <default class="fixture">
      <geom contype="1" conaffinity="1" friction="0.3 0.005 0.0001" solref="0.004 1"
            solimp="0.95 0.99 0.001"/>
    </default>
  </default>
  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="joint1" type="hinge" axis="0 0 1"/>
      <inertial pos="0.4 0 0" mass="1.0" diaginertia="0.053333333333333344 0.053333333333333344 0.053333333333333344"/>
      <geom type="capsule" fromto="0 0 0 0.8 0 0" size="0.02"/>
      <body name="link2" pos="0.8 0 0">
        <joint name="joint2" type="hinge" axis="0 0 1"/>
        <inertial pos="0.4 0 0" mass="1.0" diaginertia="0.053333333333333344 0.053333333333333344 0.053333333333333344"/>
        <geom type="capsule" fromto="0 0 0 0.8 0 0" size="0.02"/>
        <body name="link3" pos="0.8 0 0">
          <joint name="joint3" type="hinge" axis="0 0 1"/>
          <inertial pos="0.15 0 0" mass="1.0" diaginertia="0.0075 0.0075 0.0075"/>
          <geom type="capsule" fromto="0 0 0 0.29 0 0" size="0.015"/>
          <!-- the tool: a massless ball welded at the tip, carrying the sensor's site -->
          <body name="tool" pos="0.3 0 0">
            <site name="ee" pos="0 0 0" size="0.005"/>
            <geom name="tip" type="sphere" size="0.01" contype="1" conaffinity="1"
                  friction="0.3 0.005 0.0001"/>
          </body>
        </body>
      </body>
    </body>
    <!-- the wall: its face at x = 0.9302 m, 5 cm (plus the tip's radius) ahead of the tool at home -->
    <geom name="wall" class="fixture" type="box" pos="0.9802 1.0 0" size="0.05 0.6 0.1"/>
    <!-- a post 10 cm beside the home pose, along -y -->
    <geom name="post" class="fixture" type="cylinder" pos="0.87 1.11 0" size="0.025 0.1"/>
  </worldbody>
  <sensor>
    <force name="ee_force" site="ee"/>
    <torque name="ee_torque" site="ee"/>
  </sensor>
</mujoco>
