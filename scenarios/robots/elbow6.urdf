<?xml version="1.0"?>
<!--
  elbow6: a user's own robot, written by hand to show `model: { urdf: PATH, ee_link: NAME }`.
  Not a product: the textbook "elbow manipulator with a spherical wrist" (Spong, Hutchinson
  and Vidyasagar, Robot Modeling and Control, ch. 3) with round numbers chosen for a table-top
  co-manipulation task. Waist (z) at 0.30 m, shoulder and elbow pitch (y), 0.40 m upper arm
  and 0.40 m forearm to the wrist centre, wrist roll-pitch-roll, 0.08 m to the flange and a
  0.07 m tool to the `tcp` link. The elbow bends one way only (0.2 to 2.6 rad), so the
  middle of every joint range (where Dyad starts its IK for a user robot) is a bent arm,
  not the stretched singularity. Masses and inertias: solid cylinders of each segment
  (ixx = iyy = m(3r^2 + L^2)/12, izz = m r^2/2). Ratings: 100/100/50/15/15/15 N m,
  2 rad/s (arm) and 3 rad/s (wrist). Closed-form FK (checked by engine/tests): wrist =
  (0, 0, 0.30) + Rz(q1) Ry(q2) (0, 0, 0.40) + Rz(q1) Ry(q2 + q3) (0, 0, 0.40),
  tcp = wrist + Rz(q1) Ry(q2 + q3) Rz(q4) Ry(q5) Rz(q6) (0, 0, 0.15).
-->
<robot name="elbow6">
  <link name="base_link">
    <inertial><origin xyz="0 0 0.15"/><mass value="4.0"/><inertia ixx="0.0364" ixy="0" ixz="0" iyy="0.0364" iyz="0" izz="0.0128"/></inertial>
    <collision><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.08" length="0.30"/></geometry></collision>
  </link>
  <link name="link1">
    <inertial><origin xyz="0 0 0"/><mass value="2.0"/><inertia ixx="0.0034667" ixy="0" ixz="0" iyy="0.0034667" iyz="0" izz="0.0036"/></inertial>
  </link>
  <link name="upper_arm">
    <inertial><origin xyz="0 0 0.20"/><mass value="3.0"/><inertia ixx="0.041875" ixy="0" ixz="0" iyy="0.041875" iyz="0" izz="0.00375"/></inertial>
    <collision><origin xyz="0 0 0.20"/><geometry><capsule radius="0.05" length="0.40"/></geometry></collision>
  </link>
  <link name="forearm">
    <inertial><origin xyz="0 0 0.10"/><mass value="1.5"/><inertia ixx="0.0056" ixy="0" ixz="0" iyy="0.0056" iyz="0" izz="0.0012"/></inertial>
    <collision><origin xyz="0 0 0.10"/><geometry><capsule radius="0.04" length="0.20"/></geometry></collision>
  </link>
  <link name="wrist_roll">
    <inertial><origin xyz="0 0 0.10"/><mass value="1.0"/><inertia ixx="0.0037333" ixy="0" ixz="0" iyy="0.0037333" iyz="0" izz="0.0008"/></inertial>
    <collision><origin xyz="0 0 0.10"/><geometry><capsule radius="0.04" length="0.20"/></geometry></collision>
  </link>
  <link name="wrist_pitch">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/><inertia ixx="0.00026667" ixy="0" ixz="0" iyy="0.00026667" iyz="0" izz="0.0004"/></inertial>
  </link>
  <link name="wrist_flange">
    <inertial><origin xyz="0 0 0.04"/><mass value="0.3"/><inertia ixx="0.000251875" ixy="0" ixz="0" iyy="0.000251875" iyz="0" izz="0.00018375"/></inertial>
    <collision><origin xyz="0 0 0.04"/><geometry><capsule radius="0.035" length="0.08"/></geometry></collision>
  </link>
  <link name="flange"/>
  <link name="tcp"/>
  <joint name="waist" type="revolute"><parent link="base_link"/><child link="link1"/><origin xyz="0 0 0.30"/><axis xyz="0 0 1"/><limit lower="-3.14159" upper="3.14159" velocity="2.0" effort="100"/></joint>
  <joint name="shoulder" type="revolute"><parent link="link1"/><child link="upper_arm"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1.2" upper="1.8" velocity="2.0" effort="100"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper_arm"/><child link="forearm"/><origin xyz="0 0 0.40"/><axis xyz="0 1 0"/><limit lower="0.2" upper="2.6" velocity="2.0" effort="50"/></joint>
  <joint name="wrist_1" type="revolute"><parent link="forearm"/><child link="wrist_roll"/><origin xyz="0 0 0.20"/><axis xyz="0 0 1"/><limit lower="-3.14159" upper="3.14159" velocity="3.0" effort="15"/></joint>
  <joint name="wrist_2" type="revolute"><parent link="wrist_roll"/><child link="wrist_pitch"/><origin xyz="0 0 0.20"/><axis xyz="0 1 0"/><limit lower="-0.5" upper="2.5" velocity="3.0" effort="15"/></joint>
  <joint name="wrist_3" type="revolute"><parent link="wrist_pitch"/><child link="wrist_flange"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3.14159" upper="3.14159" velocity="3.0" effort="15"/></joint>
  <joint name="flange_joint" type="fixed"><parent link="wrist_flange"/><child link="flange"/><origin xyz="0 0 0.08"/></joint>
  <joint name="tool" type="fixed"><parent link="flange"/><child link="tcp"/><origin xyz="0 0 0.07"/></joint>
</robot>
