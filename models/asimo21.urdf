<?xml version="1.0"?>
<!--
  asimo21: the 21-DoF ASIMO-like whole-body model of Gienger, Janssen and Goerick, "Exploiting task
  intervals for whole body robot control", Section II.A and Fig. 1.

  Conventions: x forward, y left, z up in the initial configuration; pan, roll and tilt are rotations
  about z, x and y. All joints turn positively about a positive principal axis of their parent frame,
  so the signs are the right-hand rule (e.g. a negative shoulder pitch or elbow angle brings the arm
  forward, a positive head tilt looks down). The right-arm limits are the left ones mirrored.

  The state vector (the order in which wbik numbers the coordinates):
    heel_x heel_y heel_rz | ub_x ub_y ub_z ub_roll ub_tilt ub_pan | head_pan head_tilt |
    l_shoulder_pitch l_shoulder_roll l_shoulder_yaw l_elbow l_wrist | r_... (same five)
  The legs are not modelled joint by joint: as in the paper the pelvis (upper_body) moves relative
  to the heel frame with three translations and three rotations, which the legs realise.

  Lengths, masses and limits follow ASIMO's published figures where they exist (height 1.30 m, mass
  about 50 kg, shoulder width about 0.4 m) and human proportions elsewhere; docs/model.md gives each
  choice and its reason, and the zero points q0 recommended for the joint-limit cost.
-->
<robot name="asimo21">

  <!-- Colours of the visual elements. The <visual> elements only draw the robot (e.g. in
       viewer/); they change neither the kinematics nor the inertia. -->
  <material name="body"><color rgba="0.90 0.90 0.88 1"/></material>
  <material name="joint"><color rgba="0.38 0.40 0.45 1"/></material>
  <material name="visor"><color rgba="0.08 0.08 0.10 1"/></material>
  <material name="bottle"><color rgba="0.15 0.55 0.25 0.9"/></material>
  <material name="glass"><color rgba="0.55 0.75 1.00 0.5"/></material>

  <!-- ================================================================== heel frame on the world -->
  <!-- The heel frame is centred between the feet on the heel edge (paper II.A). Its planar motion
       is what walking produces; +-5 m is a work area, not a mechanical stop. -->
  <link name="world"/>
  <link name="heel_x_link"/>
  <link name="heel_y_link"/>
  <joint name="heel_x" type="prismatic">
    <parent link="world"/>
    <child link="heel_x_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-5.0" upper="5.0" velocity="1.0" effort="1000"/>
  </joint>
  <joint name="heel_y" type="prismatic">
    <parent link="heel_x_link"/>
    <child link="heel_y_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-5.0" upper="5.0" velocity="1.0" effort="1000"/>
  </joint>
  <!-- Turning on the spot is unbounded in reality; +-pi keeps every joint limited without losing
       any heading. -->
  <joint name="heel_rz" type="revolute">
    <parent link="heel_y_link"/>
    <child link="heel"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" velocity="1.5" effort="1000"/>
  </joint>
  <!-- Feet and shanks (9 kg): they stay (nearly) where the heel frame is while the pelvis moves, so
       their mass is lumped into the heel link, centred above the ankles. -->
  <link name="heel">
    <inertial>
      <origin xyz="0.06 0 0.17" rpy="0 0 0"/>
      <mass value="9.0"/>
      <inertia ixx="0.16350" ixy="0" ixz="0" iyy="0.12300" iyz="0" izz="0.11310"/>
    </inertial>
    <!-- Visual only (no effect on kinematics or inertia): the two feet. -->
    <visual>
      <origin xyz="0.08 0.09 0.02" rpy="0 0 0"/>
      <geometry><box size="0.22 0.1 0.04"/></geometry>
      <material name="joint"/>
    </visual>
    <visual>
      <origin xyz="0.08 -0.09 0.02" rpy="0 0 0"/>
      <geometry><box size="0.22 0.1 0.04"/></geometry>
      <material name="joint"/>
    </visual>
  </link>

  <!-- ========================================================= upper body relative to the heel -->
  <!-- The pelvis centre (hip-joint height) stands 0.65 m above the ground with the knees slightly
       bent, ASIMO's normal stance, and 0.06 m in front of the heel edge, above the ankles. -->
  <link name="ub_x_link"/>
  <link name="ub_y_link"/>
  <link name="ub_z_link"/>
  <link name="ub_roll_link"/>
  <link name="ub_tilt_link"/>
  <!-- +-0.1 m: how far the pelvis can shift over the feet while standing (the balance controller
       owns these two coordinates in the pouring scenario). -->
  <joint name="ub_x" type="prismatic">
    <parent link="heel"/>
    <child link="ub_x_link"/>
    <origin xyz="0.06 0 0.65" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" velocity="0.5" effort="1000"/>
  </joint>
  <joint name="ub_y" type="prismatic">
    <parent link="ub_x_link"/>
    <child link="ub_y_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.1" velocity="0.5" effort="1000"/>
  </joint>
  <!-- Asymmetric: bending the knees lowers the pelvis by up to 0.25 m, stretching them raises it by
       only 0.05 m (straight legs). -->
  <joint name="ub_z" type="prismatic">
    <parent link="ub_y_link"/>
    <child link="ub_z_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.25" upper="0.05" velocity="0.5" effort="1000"/>
  </joint>
  <!-- Sideways lean of the pelvis through hip and ankle roll: small and symmetric. -->
  <joint name="ub_roll" type="revolute">
    <parent link="ub_z_link"/>
    <child link="ub_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="0.2" velocity="1.0" effort="1000"/>
  </joint>
  <!-- Asymmetric: bowing forward (positive) goes much further than leaning back. -->
  <joint name="ub_tilt" type="revolute">
    <parent link="ub_roll_link"/>
    <child link="ub_tilt_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="0.6" velocity="1.0" effort="1000"/>
  </joint>
  <!-- Twisting the pelvis over the feet through the hip yaw joints. -->
  <joint name="ub_pan" type="revolute">
    <parent link="ub_tilt_link"/>
    <child link="upper_body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" velocity="1.0" effort="1000"/>
  </joint>
  <!-- Pelvis, thighs, trunk and the backpack (29 kg): a 0.24 x 0.36 x 0.56 m block from the thighs
       up to the shoulders, the backpack moving its centre of mass slightly backwards. -->
  <link name="upper_body">
    <inertial>
      <origin xyz="-0.02 0 0.16" rpy="0 0 0"/>
      <mass value="29.0"/>
      <inertia ixx="1.07107" ixy="0" ixz="0" iyy="0.89707" iyz="0" izz="0.45240"/>
    </inertial>
    <!-- Visual only: legs drawn rigid with the pelvis (they are not modelled joint by joint),
         hips, trunk, backpack and neck. -->
    <visual>
      <origin xyz="0 0.09 -0.33" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.58"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 -0.09 -0.33" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.58"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.3 0.14"/></geometry>
      <material name="joint"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.24" rpy="0 0 0"/>
      <geometry><box size="0.22 0.36 0.34"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="-0.17 0 0.25" rpy="0 0 0"/>
      <geometry><box size="0.14 0.3 0.3"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.44" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.08"/></geometry>
      <material name="joint"/>
    </visual>
  </link>

  <!-- ====================================================================================== head -->
  <!-- Neck 0.42 m above the pelvis, tilt axis 0.06 m higher; the 0.22 m tall head ends 1.30 m above
       the ground. -->
  <link name="head_pan_link"/>
  <joint name="head_pan" type="revolute">
    <parent link="upper_body"/>
    <child link="head_pan_link"/>
    <origin xyz="0 0 0.42" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.4" upper="1.4" velocity="3.0" effort="10"/>
  </joint>
  <!-- Asymmetric: looking down (positive) 0.9 rad, up only 0.4 rad (the neck and trunk are in the
       way). -->
  <joint name="head_tilt" type="revolute">
    <parent link="head_pan_link"/>
    <child link="head"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.4" upper="0.9" velocity="3.0" effort="10"/>
  </joint>
  <link name="head">
    <inertial>
      <origin xyz="0.01 0 0.06" rpy="0 0 0"/>
      <mass value="3.2"/>
      <inertia ixx="0.02827" ixy="0" ixz="0" iyy="0.02357" iyz="0" izz="0.02603"/>
    </inertial>
    <!-- Visual only: helmet and visor. -->
    <visual>
      <origin xyz="0.01 0 0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.11"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0.10 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.04 0.14 0.06"/></geometry>
      <material name="visor"/>
    </visual>
  </link>
  <!-- Camera in the visor, optical convention: z along the gaze (head x), x to the right, y down. -->
  <link name="head_camera"/>
  <joint name="head_camera_joint" type="fixed">
    <parent link="head"/>
    <child link="head_camera"/>
    <origin xyz="0.10 0 0.05" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

  <!-- ================================================================================ left arm -->
  <!-- Shoulder joints (pitch, roll, yaw) intersect in one point 0.36 m above the pelvis and 0.20 m
       to the side (0.40 m shoulder width). At zero the arm hangs straight down. -->
  <link name="l_shoulder_pitch_link"/>
  <link name="l_shoulder_roll_link"/>
  <!-- Asymmetric like a human shoulder: flexion forward and up to 180 deg (negative, the arm
       straight overhead), extension backward 50 deg. The full flexion is needed: holding the bottle
       upside down 0.2 m above an upright glass asks for the left hand about 0.5 m above the right
       one, which with 0.22 m upper arms and a wrist that only rotates leaves little margin. -->
  <joint name="l_shoulder_pitch" type="revolute">
    <parent link="upper_body"/>
    <child link="l_shoulder_pitch_link"/>
    <origin xyz="0 0.20 0.36" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265" upper="0.9" velocity="3.0" effort="40"/>
  </joint>
  <!-- Asymmetric like a human shoulder: abduction (positive for the left arm) to 180 deg, adduction
       only 20 deg before the arm meets the trunk. -->
  <joint name="l_shoulder_roll" type="revolute">
    <parent link="l_shoulder_pitch_link"/>
    <child link="l_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.35" upper="3.14159265" velocity="3.0" effort="40"/>
  </joint>
  <!-- About the upper arm's long axis: +-2.0 rad (115 deg). A human shoulder turns about +-90 deg
       before soft tissue stops it; a motor-driven rotation joint is not limited that way, and
       with +-1.6 rad the upside-down bottle of the pouring task cannot be reached without riding
       this limit (docs/pouring.md, sensitivity table). -->
  <joint name="l_shoulder_yaw" type="revolute">
    <parent link="l_shoulder_roll_link"/>
    <child link="l_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" velocity="3.0" effort="30"/>
  </joint>
  <link name="l_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="2.2"/>
      <inertia ixx="0.00999" ixy="0" ixz="0" iyy="0.00999" iyz="0" izz="0.00223"/>
    </inertial>
    <!-- Visual only: shoulder ball, upper arm and elbow ball. -->
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
      <material name="joint"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.042" length="0.22"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.22" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
      <material name="joint"/>
    </visual>
  </link>
  <!-- Upper arm 0.22 m. The elbow bends one way only: 0 is the straight arm, -2.6 rad (150 deg) full
       flexion. -->
  <joint name="l_elbow" type="revolute">
    <parent link="l_upper_arm"/>
    <child link="l_forearm"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="0.0" velocity="3.0" effort="30"/>
  </joint>
  <link name="l_forearm">
    <inertial>
      <origin xyz="0 0 -0.10" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.00597" ixy="0" ixz="0" iyy="0.00597" iyz="0" izz="0.00128"/>
    </inertial>
    <!-- Visual only. -->
    <visual>
      <origin xyz="0 0 -0.10" rpy="0 0 0"/>
      <geometry><cylinder radius="0.038" length="0.2"/></geometry>
      <material name="body"/>
    </visual>
  </link>
  <!-- Forearm 0.20 m. The wrist turns the hand about the forearm's long axis by +-pi: a motor-driven
       wrist is not bound to the human +-90 deg of pronation/supination, and the full half turn lets
       the bottle be turned upside down without twisting the shoulder. -->
  <joint name="l_wrist" type="revolute">
    <parent link="l_forearm"/>
    <child link="l_hand"/>
    <origin xyz="0 0 -0.20" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" velocity="4.0" effort="10"/>
  </joint>
  <link name="l_hand">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00112" ixy="0" ixz="0" iyy="0.00084" iyz="0" izz="0.00053"/>
    </inertial>
    <!-- Visual only: the fist and the bottle through it along the hand's x axis (base at
         x = -0.05, body up to 0.14, neck up to the opening at 0.22; see bottle_tip_joint). -->
    <visual>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.06 0.07 0.11"/></geometry>
      <material name="joint"/>
    </visual>
    <visual>
      <origin xyz="0.045 0 -0.08" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.035" length="0.19"/></geometry>
      <material name="bottle"/>
    </visual>
    <visual>
      <origin xyz="0.18 0 -0.08" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.014" length="0.08"/></geometry>
      <material name="bottle"/>
    </visual>
  </link>
  <!-- Hand reference point: the centre of the closed fist, 0.08 m beyond the wrist (paper II.A). -->
  <link name="l_hand_ref"/>
  <joint name="l_hand_ref_joint" type="fixed">
    <parent link="l_hand"/>
    <child link="l_hand_ref"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
  </joint>
  <!-- The bottle (0.27 m long) goes through the fist at right angles to the forearm, along the hand's
       x axis, which points up when the forearm points forward. It is held 0.05 m above its base, so
       its opening is 0.22 m from the grip: a long lever, so that turning the bottle moves its opening
       a lot and the wrist rather than the whole arm can do the pouring. The frames' z axis is the
       bottle's symmetry axis, pointing out of the opening. -->
  <link name="bottle_tip"/>
  <joint name="bottle_tip_joint" type="fixed">
    <parent link="l_hand"/>
    <child link="bottle_tip"/>
    <origin xyz="0.22 0 -0.08" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="bottle_base"/>
  <joint name="bottle_base_joint" type="fixed">
    <parent link="l_hand"/>
    <child link="bottle_base"/>
    <origin xyz="-0.05 0 -0.08" rpy="0 1.5707963267948966 0"/>
  </joint>

  <!-- =============================================================================== right arm -->
  <link name="r_shoulder_pitch_link"/>
  <link name="r_shoulder_roll_link"/>
  <joint name="r_shoulder_pitch" type="revolute">
    <parent link="upper_body"/>
    <child link="r_shoulder_pitch_link"/>
    <origin xyz="0 -0.20 0.36" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265" upper="0.9" velocity="3.0" effort="40"/>
  </joint>
  <!-- Mirrored: abduction of the right arm is a negative roll. -->
  <joint name="r_shoulder_roll" type="revolute">
    <parent link="r_shoulder_pitch_link"/>
    <child link="r_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14159265" upper="0.35" velocity="3.0" effort="40"/>
  </joint>
  <joint name="r_shoulder_yaw" type="revolute">
    <parent link="r_shoulder_roll_link"/>
    <child link="r_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" velocity="3.0" effort="30"/>
  </joint>
  <link name="r_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="2.2"/>
      <inertia ixx="0.00999" ixy="0" ixz="0" iyy="0.00999" iyz="0" izz="0.00223"/>
    </inertial>
    <!-- Visual only: shoulder ball, upper arm and elbow ball. -->
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
      <material name="joint"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.042" length="0.22"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.22" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
      <material name="joint"/>
    </visual>
  </link>
  <joint name="r_elbow" type="revolute">
    <parent link="r_upper_arm"/>
    <child link="r_forearm"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="0.0" velocity="3.0" effort="30"/>
  </joint>
  <link name="r_forearm">
    <inertial>
      <origin xyz="0 0 -0.10" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.00597" ixy="0" ixz="0" iyy="0.00597" iyz="0" izz="0.00128"/>
    </inertial>
    <!-- Visual only. -->
    <visual>
      <origin xyz="0 0 -0.10" rpy="0 0 0"/>
      <geometry><cylinder radius="0.038" length="0.2"/></geometry>
      <material name="body"/>
    </visual>
  </link>
  <joint name="r_wrist" type="revolute">
    <parent link="r_forearm"/>
    <child link="r_hand"/>
    <origin xyz="0 0 -0.20" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" velocity="4.0" effort="10"/>
  </joint>
  <link name="r_hand">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00112" ixy="0" ixz="0" iyy="0.00084" iyz="0" izz="0.00053"/>
    </inertial>
    <!-- Visual only: the fist and the glass in it (base at x = -0.035, opening at 0.065; see
         glass_orifice_joint). -->
    <visual>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.06 0.07 0.11"/></geometry>
      <material name="joint"/>
    </visual>
    <visual>
      <origin xyz="0.015 0 -0.08" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
      <material name="glass"/>
    </visual>
  </link>
  <link name="r_hand_ref"/>
  <joint name="r_hand_ref_joint" type="fixed">
    <parent link="r_hand"/>
    <child link="r_hand_ref"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
  </joint>
  <!-- The glass (0.10 m tall) stands in the fist like the bottle, held 0.035 m above its base (its
       lower part, as one holds a full glass). glass_orifice is the centre of the opening, z its
       symmetry axis pointing up out of the glass. -->
  <link name="glass_orifice"/>
  <joint name="glass_orifice_joint" type="fixed">
    <parent link="r_hand"/>
    <child link="glass_orifice"/>
    <origin xyz="0.065 0 -0.08" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="glass_base"/>
  <joint name="glass_base_joint" type="fixed">
    <parent link="r_hand"/>
    <child link="glass_base"/>
    <origin xyz="-0.035 0 -0.08" rpy="0 1.5707963267948966 0"/>
  </joint>

</robot>
