# yaml-language-server: $schema=../../dyad.schema.json
# expect: outcome=violated parks-at-E=violated conflict-latency=violated
# why: as es2-c2-elbow6.yaml, whose robot this is, its collision geometry now mesh files.
# The user's robot as vendors ship one: a ROS package (../robots/elbow6_description, made by
# tools/gen_meshes.py) whose URDF names its collision meshes by package:// URIs, in binary
# STL, ASCII STL and OBJ. Each mesh is a tessellation of elbow6's primitive, measured as its
# convex hull, which lies inside the primitive: robot.clearance can only grow, by at most the
# tessellation's 0.85 mm (arm-clear: 0.0430 m against elbow6's 0.0427 m), and every verdict
# is elbow6's.
include: es2-c2-elbow6.yaml
scenario: es2-c2-elbow6-mesh
description: "ES2 under C2 on elbow6 with mesh collision geometry found through package://"
partners:
  robot:
    model: { urdf: ../robots/elbow6_description/urdf/elbow6.urdf, ee_link: tcp }
