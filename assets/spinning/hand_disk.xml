<!-- The thesis' two-finger planar hand spinning a disk (seed 001, ch. 1.4), for MuJoCo 2.2.

     Every physical parameter of the task lives in this file; the code reads the geometry back
     from the compiled model (hst::spin::SpinModel), so changing a length here changes the
     kinematics the controller uses. SI units throughout.

     frames: world z up; the fingers and the disk move in the z = 0 plane. The disk hinge axis is
     -z, so a positive disk angle is clockwise seen from the top camera (the thesis' spin
     direction). Finger joint angles are counter-clockwise about +z: q1 is link 1's absolute angle
     from +x, q2 is link 2 relative to link 1 (thesis eq. 2.22). Finger 1 is the left finger,
     finger 2 the right one (thesis Fig. 3.3). -->
<mujoco model="hst_hand_disk">
  <compiler angle="radian" texturedir="."/>

  <!-- 1 kHz like the thesis' LabVIEW real-time loop. The elliptic cone with a high impratio keeps
       the rolling fingertip contacts from creeping. -->
  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="10" gravity="0 0 -9.81"/>

  <visual>
    <!-- the top camera's off-screen frame; no multisampling keeps read-back fast and the marker
         edges as sharp as a real global-shutter camera would see them -->
    <global offwidth="640" offheight="480"/>
    <quality offsamples="0" shadowsize="2048"/>
    <headlight ambient="0.45 0.45 0.45" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
  </visual>

  <asset>
    <!-- ArUco DICT_4X4_50 id 0 with a one-cell white quiet zone; regenerate with
         `skilltrainer-cli spin marker --out assets/spinning/aruco_4x4_50_id0.png` -->
    <texture name="aruco" type="2d" file="aruco_4x4_50_id0.png"/>
    <material name="aruco" texture="aruco" rgba="1 1 1 1" specular="0" shininess="0"/>
    <material name="disk" rgba="0.96 0.96 0.96 1" specular="0.1"/>
    <material name="link" rgba="0.55 0.56 0.62 1" specular="0.3"/>
    <material name="tip" rgba="0.95 0.45 0.1 1" specular="0.3"/>
    <material name="base" rgba="0.35 0.36 0.42 1"/>
    <material name="table" rgba="0.32 0.33 0.38 1"/>
  </asset>

  <default>
    <!-- fingers: light aluminium-like links driven by geared torque motors -->
    <joint type="hinge" axis="0 0 1" damping="0.02" armature="0.001"/>
    <geom contype="0" conaffinity="0" density="2700"/>
    <motor ctrllimited="true" ctrlrange="-3 3" gear="1"/>
    <default class="link">
      <geom type="capsule" size="0.008" material="link"/>
    </default>
    <!-- the fingertips are the only geoms that touch the disk -->
    <default class="tip">
      <geom type="sphere" size="0.012" material="tip" contype="2" conaffinity="1" condim="3"
            friction="1.0 0.005 0.0001" solref="0.004 1" solimp="0.95 0.99 0.001"/>
      <site type="sphere" size="0.0135" rgba="0 0 0 0"/>
    </default>
  </default>

  <worldbody>
    <light name="top" pos="0 -0.1 1.2" dir="0 0.08 -1" diffuse="0.6 0.6 0.6" castshadow="true"/>
    <geom name="table" type="box" pos="0 0 -0.03" size="0.32 0.24 0.005" material="table"/>

    <!-- the top camera of the thesis' setup: 0.5 m above the disk, image up = world +y -->
    <camera name="top" pos="0 -0.02 0.5" xyaxes="1 0 0 0 1 0" fovy="45"/>

    <!-- the disk on its table bearing: I_zz = 0.057 kg m^2 (thesis ch. 1.4.1); only I_zz matters
         on a fixed hinge. The bearing's viscous damping is here, its Coulomb friction is a
         run-time parameter (SpinParams::bearing_friction_Nm). Collision is an analytic sphere of
         the disk radius (the tips meet it at its equator); the cylinder is only drawn. -->
    <body name="disk" pos="0 0 0">
      <joint name="disk" type="hinge" axis="0 0 -1" damping="0.002" armature="0" frictionloss="0"/>
      <inertial pos="0 0 0" mass="2" diaginertia="0.0285 0.0285 0.057"/>
      <geom name="disk_visual" type="cylinder" size="0.1 0.012" material="disk"/>
      <geom name="disk_collision" type="sphere" size="0.1" contype="1" conaffinity="2" group="3"
            rgba="0 0 0 0"/>
      <!-- the ArUco tag on top; at disk angle 0 it is upright in the top camera's image -->
      <geom name="marker" type="box" pos="0 0 0.0125" size="0.06 0.06 0.0005" material="aruco"/>
    </body>

    <!-- finger 1 (left): base at (-0.17, -0.08), elbow pointing outwards (to -x) -->
    <body name="f1_base" pos="-0.17 -0.08 0">
      <geom type="cylinder" pos="0 0 -0.012" size="0.014 0.014" material="base"/>
      <joint name="f1_j1"/>
      <geom class="link" fromto="0 0 0 0.1 0 0"/>
      <body name="f1_link2" pos="0.1 0 0">
        <joint name="f1_j2"/>
        <geom class="link" fromto="0 0 0 0.1 0 0"/>
        <body name="f1_tip" pos="0.1 0 0">
          <geom name="f1_tip" class="tip"/>
          <site name="f1_tip" class="tip"/>
        </body>
      </body>
    </body>

    <!-- finger 2 (right): base at (+0.17, -0.08), elbow pointing outwards (to +x) -->
    <body name="f2_base" pos="0.17 -0.08 0">
      <geom type="cylinder" pos="0 0 -0.012" size="0.014 0.014" material="base"/>
      <joint name="f2_j1"/>
      <geom class="link" fromto="0 0 0 0.1 0 0"/>
      <body name="f2_link2" pos="0.1 0 0">
        <joint name="f2_j2"/>
        <geom class="link" fromto="0 0 0 0.1 0 0"/>
        <body name="f2_tip" pos="0.1 0 0">
          <geom name="f2_tip" class="tip"/>
          <site name="f2_tip" class="tip"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="f1_j1" joint="f1_j1"/>
    <motor name="f1_j2" joint="f1_j2"/>
    <motor name="f2_j1" joint="f2_j1"/>
    <motor name="f2_j2" joint="f2_j2"/>
  </actuator>

  <!-- what the controller may read: encoders, tachometers, fingertip touch and 3-axis force
       (in the tip site's frame, which turns with link 2); the disk's angle and speed are for
       evaluation and the truth vision back-end only -->
  <sensor>
    <jointpos name="f1_j1_pos" joint="f1_j1"/>
    <jointpos name="f1_j2_pos" joint="f1_j2"/>
    <jointpos name="f2_j1_pos" joint="f2_j1"/>
    <jointpos name="f2_j2_pos" joint="f2_j2"/>
    <jointvel name="f1_j1_vel" joint="f1_j1"/>
    <jointvel name="f1_j2_vel" joint="f1_j2"/>
    <jointvel name="f2_j1_vel" joint="f2_j1"/>
    <jointvel name="f2_j2_vel" joint="f2_j2"/>
    <touch name="f1_touch" site="f1_tip"/>
    <touch name="f2_touch" site="f2_tip"/>
    <force name="f1_force" site="f1_tip"/>
    <force name="f2_force" site="f2_tip"/>
    <jointpos name="disk_angle" joint="disk"/>
    <jointvel name="disk_speed" joint="disk"/>
  </sensor>
</mujoco>
