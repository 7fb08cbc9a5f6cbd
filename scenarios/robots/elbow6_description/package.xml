<?xml version="1.0"?>
<package format="3">
  <name>elbow6_description</name>
  <version>0.1.0</version>
  <description>elbow6 with mesh collision geometry (tools/gen_meshes.py), a fixture for Dyad's package:// resolution</description>
  <maintainer email="dyad@example.invalid">Dyad</maintainer>
  <license>MIT</license>
</package>
