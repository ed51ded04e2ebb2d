<?xml version="1.0"?>
<!--
  Stanford/JPL hand (Salisbury 1982), as modelled for preshape. No public URDF of this hand
  exists: the dimensions below are ours, chosen for the grasping task of ALGORITHMS.md and stated
  with their rationale. Units: metres, kilograms, radians.

  Palm frame: z up (fingers hang down along -z from the palm's underside at z = 0), +x points
  from the palm axis toward the thumb, finger 1 sits on the +y side and finger 2 on the -y side.
  Finger 0 (the thumb) opposes the two side-by-side fingers 1 and 2, like the real hand.

  Each finger is a 3-joint chain:
    fI_abduction (joint 1): vertical axis (palm z) at the finger's base; swings the finger plane.
    fI_flex1     (joint 2): horizontal axis, orthogonal to joint 1, through the same point.
    fI_flex2     (joint 3): parallel to joint 2, at the end of the 50 mm proximal link.
    fI_tip_fixed          : the 8 mm fingertip sphere, 40 mm beyond joint 3 (the distal link).
  Knuckle frames: +x points inward (toward the palm axis) when joint 1 is at 0, z up; the flexion
  axes are -y, so positive flexion curls the fingertip inward and up.

  Workspace rationale (what the grasp controller relies on): the arm holds the palm 15-25 mm above
  the top of a 38-62 mm prism, so contacts at mid-height lie 34-56 mm below the palm. The bases sit
  on a 15 mm circle at azimuths 0 (thumb), 120 and 240 degrees (the three-finger grasp azimuths).
  The circle is small on purpose: a fingertip touching the smallest object (19 mm radius + 8 mm tip)
  is then still >= 12 mm from its base horizontally, far from the abduction singularity (a fingertip
  straight below its base, where a small move would swing joint 1 through a large angle).
  With link lengths 50 + 40 mm (the real hand's phalanges are of this order) a fingertip centre
  reaches every point 10-90 mm from its flexion axis, i.e. horizontal radii 5-55 mm from the palm
  axis at contact height at the azimuths the controller uses (thumb 0 +-60 deg, finger 1 90-180
  deg +-40, finger 2 240 +-40 deg). The abduction range of +-149 deg is wider than the real hand's:
  it lets the finger plane face any direction (with the fingertip either side of the base), which
  the two-finger grasp with finger 1 at 180 deg and the probing motions need: with +-95 deg,
  finger 1 works at the edge of its range there, and a probe that crosses it would have to swing
  the finger onto the other IK branch, across the object (every motion is simulated).
  The "elbow" (joint 3) is kept outward (flex2 >= 0): the proximal link leans outward, clearing the
  object's top edge, and the distal link curls back in toward the contact.

  Masses: light aluminium phalanges (25 g, 15 g, 8 g tip) and a 5 g knuckle. Inertias: each
  phalanx's is that of a solid cylinder of its collision radius over the link's length (50 mm
  joint to joint, 40 mm from joint 3 to the fingertip centre), the tip's and knuckle's those of
  solid spheres, the palm's that of its plate. The palm (300 g) is kinematic: the arm places it.

  Standard URDF only (box, cylinder, sphere): ROS's check_urdf accepts the file. Each phalanx
  collides as a capsule, written as a cylinder plus a sphere at each end of its segment (same
  radius; URDF cylinders lie along the link's z axis): their union is exactly the capsule.
  preshape gives rapier each such triple as the one capsule (HandModel::physics_robot: rapier's
  cylinder contacts against the prisms are not reliable); other tools read the three shapes.
-->
<robot name="stanford_jpl_hand">
  <!-- Palm: 90 x 90 x 16 mm plate whose underside is 2 mm above the finger bases (z = 0). -->
  <link name="palm">
    <inertial>
      <origin xyz="0 0 0.010" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="2.09e-4" ixy="0" ixz="0" iyy="2.09e-4" iyz="0" izz="4.05e-4"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.010" rpy="0 0 0"/>
      <geometry><box size="0.09 0.09 0.016"/></geometry>
    </collision>
  </link>

  <!-- ===== Finger 0: thumb. Base on the 15 mm circle at azimuth 0 deg; the knuckle
       frame is turned by 180 deg so that its +x points at the palm axis. ===== -->
  <link name="f0_knuckle">
    <!-- 5 g knuckle housing (a 7 mm sphere's inertia); no collider: it sits inside the palm. -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="9.8e-8" ixy="0" ixz="0" iyy="9.8e-8" iyz="0" izz="9.8e-8"/>
    </inertial>
  </link>
  <link name="f0_proximal">
    <!-- Proximal phalanx: 50 mm joint-to-joint, capsule of radius 6 mm, 25 g. The capsule's
         segment runs z = -6 to -44 mm, so the solid spans the 50 mm from joint 2 to joint 3.
         Standard URDF has no capsule: the collision is a 6 mm cylinder along the link's z axis
         over the 38 mm segment plus a 6 mm sphere at each end of it, whose union is exactly the
         capsule. Inertia unchanged from the capsule model (a solid 6 mm cylinder over the
         50 mm). -->
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="5.43e-6" ixy="0" ixz="0" iyy="5.43e-6" iyz="0" izz="4.5e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.006" length="0.038"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.006"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><sphere radius="0.006"/></geometry>
    </collision>
  </link>
  <link name="f0_distal">
    <!-- Distal phalanx: 40 mm from joint 3 to the fingertip centre, capsule of radius 5.5 mm
         (thinner than the tip sphere, so only the sphere touches a face ahead of it), 15 g.
         The capsule's segment runs z = -5 to -30 mm: the solid spans z = +0.5 to -35.5 mm and
         ends inside the fingertip sphere (centre z = -40 mm, radius 8 mm). As standard URDF
         geometry: a 5.5 mm cylinder along z over the 25 mm segment plus a 5.5 mm sphere at each
         end of it, whose union is exactly the capsule. Inertia unchanged from the capsule model
         (a solid 5.5 mm cylinder over the 40 mm from joint 3 to the fingertip centre). -->
    <inertial>
      <origin xyz="0 0 -0.020" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.11e-6" ixy="0" ixz="0" iyy="2.11e-6" iyz="0" izz="2.3e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.0175" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0055" length="0.025"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.0055"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.030" rpy="0 0 0"/>
      <geometry><sphere radius="0.0055"/></geometry>
    </collision>
  </link>
  <link name="f0_tip">
    <!-- Fingertip: 8 mm sphere (the real hand's hemispherical tips carry the force sensors), 8 g. -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="2.05e-7" ixy="0" ixz="0" iyy="2.05e-7" iyz="0" izz="2.05e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.008"/></geometry>
    </collision>
  </link>
  <!-- Joint 1 (abduction): vertical axis, +-149 deg. -->
  <joint name="f0_abduction" type="revolute">
    <parent link="palm"/>
    <child link="f0_knuckle"/>
    <origin xyz="0.015000 0.000000 0" rpy="0 0 3.141592654"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="0.5" velocity="6"/>
  </joint>
  <!-- Joint 2 (flexion 1): horizontal axis orthogonal to joint 1, at the base; -115 to +92 deg.
       Beyond -90 deg the proximal link rises slightly outward past the palm's edge: needed for
       shallow contacts far out (55 mm radius, 34 mm below the palm) with the elbow outward. -->
  <joint name="f0_flex1" type="revolute">
    <parent link="f0_knuckle"/>
    <child link="f0_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0" upper="1.6" effort="0.5" velocity="6"/>
  </joint>
  <!-- Joint 3 (flexion 2): parallel to joint 2, 50 mm down the proximal link; -3 to 149 deg. -->
  <joint name="f0_flex2" type="revolute">
    <parent link="f0_proximal"/>
    <child link="f0_distal"/>
    <origin xyz="0 0 -0.050" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.05" upper="2.6" effort="0.5" velocity="6"/>
  </joint>
  <!-- The fingertip sphere's centre is 40 mm beyond joint 3. -->
  <joint name="f0_tip_fixed" type="fixed">
    <parent link="f0_distal"/>
    <child link="f0_tip"/>
    <origin xyz="0 0 -0.040" rpy="0 0 0"/>
  </joint>

  <!-- ===== Finger 1: finger 1 (+y side). Base on the 15 mm circle at azimuth 120 deg; the knuckle
       frame is turned by -60 deg so that its +x points at the palm axis. ===== -->
  <link name="f1_knuckle">
    <!-- 5 g knuckle housing (a 7 mm sphere's inertia); no collider: it sits inside the palm. -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="9.8e-8" ixy="0" ixz="0" iyy="9.8e-8" iyz="0" izz="9.8e-8"/>
    </inertial>
  </link>
  <link name="f1_proximal">
    <!-- Proximal phalanx: 50 mm joint-to-joint, capsule of radius 6 mm, 25 g. The capsule's
         segment runs z = -6 to -44 mm, so the solid spans the 50 mm from joint 2 to joint 3.
         Standard URDF has no capsule: the collision is a 6 mm cylinder along the link's z axis
         over the 38 mm segment plus a 6 mm sphere at each end of it, whose union is exactly the
         capsule. Inertia unchanged from the capsule model (a solid 6 mm cylinder over the
         50 mm). -->
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="5.43e-6" ixy="0" ixz="0" iyy="5.43e-6" iyz="0" izz="4.5e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.006" length="0.038"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.006"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><sphere radius="0.006"/></geometry>
    </collision>
  </link>
  <link name="f1_distal">
    <!-- Distal phalanx: 40 mm from joint 3 to the fingertip centre, capsule of radius 5.5 mm
         (thinner than the tip sphere, so only the sphere touches a face ahead of it), 15 g.
         The capsule's segment runs z = -5 to -30 mm: the solid spans z = +0.5 to -35.5 mm and
         ends inside the fingertip sphere (centre z = -40 mm, radius 8 mm). As standard URDF
         geometry: a 5.5 mm cylinder along z over the 25 mm segment plus a 5.5 mm sphere at each
         end of it, whose union is exactly the capsule. Inertia unchanged from the capsule model
         (a solid 5.5 mm cylinder over the 40 mm from joint 3 to the fingertip centre). -->
    <inertial>
      <origin xyz="0 0 -0.020" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.11e-6" ixy="0" ixz="0" iyy="2.11e-6" iyz="0" izz="2.3e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.0175" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0055" length="0.025"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.0055"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.030" rpy="0 0 0"/>
      <geometry><sphere radius="0.0055"/></geometry>
    </collision>
  </link>
  <link name="f1_tip">
    <!-- Fingertip: 8 mm sphere (the real hand's hemispherical tips carry the force sensors), 8 g. -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="2.05e-7" ixy="0" ixz="0" iyy="2.05e-7" iyz="0" izz="2.05e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.008"/></geometry>
    </collision>
  </link>
  <!-- Joint 1 (abduction): vertical axis, +-149 deg. -->
  <joint name="f1_abduction" type="revolute">
    <parent link="palm"/>
    <child link="f1_knuckle"/>
    <origin xyz="-0.007500 0.012990 0" rpy="0 0 -1.047197551"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="0.5" velocity="6"/>
  </joint>
  <!-- Joint 2 (flexion 1): horizontal axis orthogonal to joint 1, at the base; -115 to +92 deg.
       Beyond -90 deg the proximal link rises slightly outward past the palm's edge: needed for
       shallow contacts far out (55 mm radius, 34 mm below the palm) with the elbow outward. -->
  <joint name="f1_flex1" type="revolute">
    <parent link="f1_knuckle"/>
    <child link="f1_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0" upper="1.6" effort="0.5" velocity="6"/>
  </joint>
  <!-- Joint 3 (flexion 2): parallel to joint 2, 50 mm down the proximal link; -3 to 149 deg. -->
  <joint name="f1_flex2" type="revolute">
    <parent link="f1_proximal"/>
    <child link="f1_distal"/>
    <origin xyz="0 0 -0.050" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.05" upper="2.6" effort="0.5" velocity="6"/>
  </joint>
  <!-- The fingertip sphere's centre is 40 mm beyond joint 3. -->
  <joint name="f1_tip_fixed" type="fixed">
    <parent link="f1_distal"/>
    <child link="f1_tip"/>
    <origin xyz="0 0 -0.040" rpy="0 0 0"/>
  </joint>

  <!-- ===== Finger 2: finger 2 (-y side). Base on the 15 mm circle at azimuth 240 deg; the knuckle
       frame is turned by 60 deg so that its +x points at the palm axis. ===== -->
  <link name="f2_knuckle">
    <!-- 5 g knuckle housing (a 7 mm sphere's inertia); no collider: it sits inside the palm. -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="9.8e-8" ixy="0" ixz="0" iyy="9.8e-8" iyz="0" izz="9.8e-8"/>
    </inertial>
  </link>
  <link name="f2_proximal">
    <!-- Proximal phalanx: 50 mm joint-to-joint, capsule of radius 6 mm, 25 g. The capsule's
         segment runs z = -6 to -44 mm, so the solid spans the 50 mm from joint 2 to joint 3.
         Standard URDF has no capsule: the collision is a 6 mm cylinder along the link's z axis
         over the 38 mm segment plus a 6 mm sphere at each end of it, whose union is exactly the
         capsule. Inertia unchanged from the capsule model (a solid 6 mm cylinder over the
         50 mm). -->
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="5.43e-6" ixy="0" ixz="0" iyy="5.43e-6" iyz="0" izz="4.5e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.006" length="0.038"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.006" rpy="0 0 0"/>
      <geometry><sphere radius="0.006"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><sphere radius="0.006"/></geometry>
    </collision>
  </link>
  <link name="f2_distal">
    <!-- Distal phalanx: 40 mm from joint 3 to the fingertip centre, capsule of radius 5.5 mm
         (thinner than the tip sphere, so only the sphere touches a face ahead of it), 15 g.
         The capsule's segment runs z = -5 to -30 mm: the solid spans z = +0.5 to -35.5 mm and
         ends inside the fingertip sphere (centre z = -40 mm, radius 8 mm). As standard URDF
         geometry: a 5.5 mm cylinder along z over the 25 mm segment plus a 5.5 mm sphere at each
         end of it, whose union is exactly the capsule. Inertia unchanged from the capsule model
         (a solid 5.5 mm cylinder over the 40 mm from joint 3 to the fingertip centre). -->
    <inertial>
      <origin xyz="0 0 -0.020" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.11e-6" ixy="0" ixz="0" iyy="2.11e-6" iyz="0" izz="2.3e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.0175" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0055" length="0.025"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.0055"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.030" rpy="0 0 0"/>
      <geometry><sphere radius="0.0055"/></geometry>
    </collision>
  </link>
  <link name="f2_tip">
    <!-- Fingertip: 8 mm sphere (the real hand's hemispherical tips carry the force sensors), 8 g. -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="2.05e-7" ixy="0" ixz="0" iyy="2.05e-7" iyz="0" izz="2.05e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.008"/></geometry>
    </collision>
  </link>
  <!-- Joint 1 (abduction): vertical axis, +-149 deg. -->
  <joint name="f2_abduction" type="revolute">
    <parent link="palm"/>
    <child link="f2_knuckle"/>
    <origin xyz="-0.007500 -0.012990 0" rpy="0 0 1.047197551"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="0.5" velocity="6"/>
  </joint>
  <!-- Joint 2 (flexion 1): horizontal axis orthogonal to joint 1, at the base; -115 to +92 deg.
       Beyond -90 deg the proximal link rises slightly outward past the palm's edge: needed for
       shallow contacts far out (55 mm radius, 34 mm below the palm) with the elbow outward. -->
  <joint name="f2_flex1" type="revolute">
    <parent link="f2_knuckle"/>
    <child link="f2_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0" upper="1.6" effort="0.5" velocity="6"/>
  </joint>
  <!-- Joint 3 (flexion 2): parallel to joint 2, 50 mm down the proximal link; -3 to 149 deg. -->
  <joint name="f2_flex2" type="revolute">
    <parent link="f2_proximal"/>
    <child link="f2_distal"/>
    <origin xyz="0 0 -0.050" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.05" upper="2.6" effort="0.5" velocity="6"/>
  </joint>
  <!-- The fingertip sphere's centre is 40 mm beyond joint 3. -->
  <joint name="f2_tip_fixed" type="fixed">
    <parent link="f2_distal"/>
    <child link="f2_tip"/>
    <origin xyz="0 0 -0.040" rpy="0 0 0"/>
  </joint>
</robot>
