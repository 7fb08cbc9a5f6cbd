#!/usr/bin/env python3
"""Worst-case time and memory of `dyad validate` on 1 MiB hostile files, one of each kind.

Usage: tools/hostile_measure.py [path/to/dyad]   (default: target/release/dyad)

Each file is about 1 MiB (the largest scenario Dyad reads) and is built to cost the most
where the reader is weakest: deep YAML flow nesting, include fan-out, one long formula, a
URDF that nests deeply, a URDF of one long chain of links, and a binary STL mesh of as many
triangles as fit. The command runs under GNU time (`/usr/bin/time -f '%e %M'`), which reports
the wall time and the peak resident set from the kernel's own accounting. The budget
(issue 22) is 2 s and 200 MB each. Prints one Markdown row per kind.
"""

import os
import shutil
import struct
import subprocess
import sys
import tempfile

MIB = 1 << 20
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BASE = open(os.path.join(REPO, "scenarios/conflict/es1-c1.yaml")).read()
HEAD = BASE[: BASE.index("properties:")]


def with_robot(text, urdf):
    """es1-c1 carried by a user URDF robot."""
    return text.replace("    model: cartesian\n", f"    model: {{ urdf: {urdf}, ee_link: tip }}\n", 1)


def nesting(d):
    open(f"{d}/s.yaml", "w").write("scenario: x\na: " + "[" * (MIB - 20) + "\n")


def includes(d):
    # Eight includes per file, seven deep: 262,144 reads without a total bound.
    for k in range(7):
        inc = "include: [" + ", ".join([f"l{k + 1}.yaml"] * 8) + "]\n" if k < 6 else ""
        open(f"{d}/l{k}.yaml", "w").write(inc + f"x{k}: 1\n")
    open(f"{d}/s.yaml", "w").write("include: l0.yaml\n" + BASE)


def formula(d):
    term = "robot.wrench.force.x + "
    n = (MIB - len(HEAD) - 100) // len(term)
    body = term * n + "robot.wrench.force.x <= 40 N"
    open(f"{d}/s.yaml", "w").write(HEAD + f'properties:\n  - {{ name: p, formula: "always ({body})" }}\n')


def urdf_nesting(d):
    n = (MIB - 100) // 7
    open(f"{d}/r.urdf", "w").write('<robot name="r"><link name="tip"/>' + "<x>" * n + "</x>" * n + "</robot>\n")
    open(f"{d}/s.yaml", "w").write(with_robot(BASE, "r.urdf"))


def urdf_chain(d):
    link = '<link name="l{i}"/>'
    joint = (
        '<joint name="j{i}" type="revolute"><parent link="l{p}"/><child link="{c}"/>'
        '<origin xyz="0 0 0.0001"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>\n'
    )
    parts, size, i = ['<robot name="r">\n<link name="l0"/>\n'], 0, 1
    while size < MIB - 400:
        p = link.format(i=i) + joint.format(i=i, p=i - 1, c=f"l{i}")
        parts.append(p)
        size += len(p)
        i += 1
    parts.append(f'<link name="tip"/>' + joint.format(i=i, p=i - 1, c="tip") + "</robot>\n")
    open(f"{d}/r.urdf", "w").write("".join(parts))
    open(f"{d}/s.yaml", "w").write(with_robot(BASE, "r.urdf"))


def mesh(d):
    # A binary STL of as many triangles as fit in 1 MiB, their vertices on a sphere (every
    # one a hull vertex: the worst case for the hull).
    import math

    n = (MIB - 84) // 50
    out = bytearray(b"\0" * 80 + struct.pack("<I", n))
    for k in range(n):
        tri = []
        for v in range(3):
            j = 3 * k + v
            z = 1 - 2 * (j + 0.5) / (3 * n)
            r = math.sqrt(1 - z * z)
            phi = j * math.pi * (3 - math.sqrt(5))
            tri += [0.05 * r * math.cos(phi), 0.05 * r * math.sin(phi), 0.05 * z]
        out += struct.pack("<12fH", 0, 0, 0, *tri, 0)
    open(f"{d}/m.stl", "wb").write(out)
    urdf = (
        '<robot name="r"><link name="base"/><link name="tip"><collision><geometry><mesh filename="m.stl"/>'
        '</geometry></collision></link><joint name="j" type="revolute"><parent link="base"/><child link="tip"/>'
        '<origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="10"/></joint></robot>\n'
    )
    open(f"{d}/r.urdf", "w").write(urdf)
    open(f"{d}/s.yaml", "w").write(with_robot(BASE, "r.urdf"))


KINDS = [
    ("YAML flow nesting", nesting),
    ("include fan-out (8 per file, 7 deep)", includes),
    ("one formula of 1 MiB", formula),
    ("URDF nested 1 MiB deep", urdf_nesting),
    ("URDF chain of links (1 MiB)", urdf_chain),
    ("binary STL mesh (1 MiB)", mesh),
]


def main():
    dyad = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(REPO, "target/release/dyad"))
    print("| hostile file | exit | wall (s) | peak RSS (MB) | first line of the error |")
    print("|---|---|---|---|---|")
    for name, make in KINDS:
        d = tempfile.mkdtemp(prefix="dyad-hostile-")
        try:
            make(d)
            size = sum(os.path.getsize(os.path.join(d, f)) for f in os.listdir(d))
            p = subprocess.run(
                ["/usr/bin/time", "-f", "%e %M", dyad, "validate", f"{d}/s.yaml"],
                capture_output=True,
                text=True,
            )
            *err, timing = p.stderr.strip().splitlines()
            wall, kb = timing.split()
            first = next((l for l in err if l.startswith("error")), "").replace("|", "\\|")
            print(f"| {name} ({size / MIB:.2f} MiB in all) | {p.returncode} | {wall} | {int(kb) / 1000:.0f} | {first} |")
        finally:
            shutil.rmtree(d)


if __name__ == "__main__":
    main()
