#!/usr/bin/env python3
"""Writes scenarios/robots/elbow6_description/: the elbow6 arm (scenarios/robots/elbow6.urdf)
as a ROS package whose collision geometry is mesh files named by package:// URIs, the way
vendors ship their robots. Each primitive of elbow6.urdf becomes a tessellation of itself:

- the base cylinder: ASCII STL (meshes/base.stl);
- the upper arm, forearm and wrist-roll capsules: binary STL;
- the wrist-flange capsule: Wavefront OBJ (meshes/wrist_flange.obj).

Every vertex lies on the primitive's surface, so each mesh's convex hull lies inside the
primitive. A face spans one step of 360/SEGMENTS = 15 degrees around the axis and, on a
hemisphere, one of 90/RINGS = 15 degrees along the meridian, so the hull leaves the surface
by at most r (1 - cos^2(pi / 24)): 0.85 mm for the 5 cm upper arm. engine/tests/engine/meshes.rs
checks the hull clearance against the primitive one within that bound.
Run: python3 tools/gen_meshes.py (from the repository root)."""
import math
import os
import re
import struct

SEGMENTS = 24
RINGS = 6
ROOT = "scenarios/robots/elbow6_description"


def capsule(r, length):
    """Vertex rings of a capsule along z, centred on the origin: (z, ring radius) pairs."""
    h = 0.5 * length
    rows = [(-h - r, 0.0)]
    for i in range(1, RINGS + 1):
        a = -0.5 * math.pi + 0.5 * math.pi * i / RINGS
        rows.append((-h + r * math.sin(a), r * math.cos(a)))
    for i in range(0, RINGS):
        a = 0.5 * math.pi * i / RINGS
        rows.append((h + r * math.sin(a), r * math.cos(a)))
    rows.append((h + r, 0.0))
    return rows


def cylinder(r, length):
    h = 0.5 * length
    return [(-h, 0.0), (-h, r), (h, r), (h, 0.0)]


def triangles(rows):
    """A closed surface of revolution through the rings (a pole is a ring of radius 0)."""
    def ring(z, rr):
        return [(rr * math.cos(2 * math.pi * k / SEGMENTS), rr * math.sin(2 * math.pi * k / SEGMENTS), z)
                for k in range(SEGMENTS)]

    rings = [ring(z, rr) for z, rr in rows]
    tris = []
    for a, b in zip(rings, rings[1:]):
        for k in range(SEGMENTS):
            k1 = (k + 1) % SEGMENTS
            if a[k] != a[k1]:
                tris.append((a[k], a[k1], b[k1]))
            if b[k] != b[k1]:
                tris.append((a[k], b[k1], b[k]))
    return tris


def normal(t):
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = t
    u = (bx - ax, by - ay, bz - az)
    v = (cx - ax, cy - ay, cz - az)
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    m = math.sqrt(sum(x * x for x in n)) or 1.0
    return tuple(x / m for x in n)


def write_binary_stl(path, tris):
    with open(path, "wb") as f:
        f.write(b"elbow6 collision mesh, tools/gen_meshes.py".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", *normal(t)))
            for p in t:
                f.write(struct.pack("<3f", *p))
            f.write(b"\0\0")


def write_ascii_stl(path, tris):
    with open(path, "w") as f:
        f.write("solid base\n")
        for t in tris:
            f.write("  facet normal %.6e %.6e %.6e\n    outer loop\n" % normal(t))
            for p in t:
                f.write("      vertex %.9e %.9e %.9e\n" % p)
            f.write("    endloop\n  endfacet\n")
        f.write("endsolid base\n")


def write_obj(path, tris):
    verts = []
    index = {}
    faces = []
    for t in tris:
        face = []
        for p in t:
            if p not in index:
                index[p] = len(verts) + 1
                verts.append(p)
            face.append(index[p])
        faces.append(face)
    with open(path, "w") as f:
        f.write("# elbow6 wrist flange collision mesh, tools/gen_meshes.py\no wrist_flange\n")
        for v in verts:
            f.write("v %.9f %.9f %.9f\n" % v)
        for a, b, c in faces:
            f.write("f %d %d %d\n" % (a, b, c))


def main():
    src = open("scenarios/robots/elbow6.urdf").read()
    os.makedirs(ROOT + "/urdf", exist_ok=True)
    os.makedirs(ROOT + "/meshes", exist_ok=True)
    meshes = {
        "base_link": ("base.stl", cylinder, write_ascii_stl),
        "upper_arm": ("upper_arm.stl", capsule, write_binary_stl),
        "forearm": ("forearm.stl", capsule, write_binary_stl),
        "wrist_roll": ("wrist_roll.stl", capsule, write_binary_stl),
        "wrist_flange": ("wrist_flange.obj", capsule, write_obj),
    }

    def replace(m):
        link = m.group(1)
        body = m.group(2)
        if link not in meshes:
            return m.group(0)
        name, shape, write = meshes[link]
        g = re.search(r'<(cylinder|capsule) radius="([0-9.]+)" length="([0-9.]+)"/>', body)
        write(ROOT + "/meshes/" + name, triangles(shape(float(g.group(2)), float(g.group(3)))))
        body = body.replace(g.group(0), '<mesh filename="package://elbow6_description/meshes/%s"/>' % name)
        return '<link name="%s">%s' % (link, body)

    out = re.sub(r'<link name="([a-z_0-9]+)">(.*?</link>)', replace, src, flags=re.S)
    out = out.replace(
        "<!--\n  elbow6:",
        "<!--\n  Generated by tools/gen_meshes.py from ../../elbow6.urdf: the same robot, each collision\n"
        "  primitive replaced by a mesh of it found through package://elbow6_description.\n\n  elbow6:",
        1,
    )
    open(ROOT + "/urdf/elbow6.urdf", "w").write(out)
    open(ROOT + "/package.xml", "w").write(
        '<?xml version="1.0"?>\n<package format="3">\n  <name>elbow6_description</name>\n'
        "  <version>0.1.0</version>\n  <description>elbow6 with mesh collision geometry "
        "(tools/gen_meshes.py), a fixture for Dyad's package:// resolution</description>\n"
        '  <maintainer email="dyad@example.invalid">Dyad</maintainer>\n  <license>MIT</license>\n</package>\n'
    )


main()
