#!/usr/bin/env python3
"""Reads a dyad MCAP trace with Python's `mcap` package — an independent reader — and
checks what docs/traces.md promises: message counts equal the summary statistics, log times are
monotone and equal each payload's timestamp, sequences are contiguous per channel, schema
names and encodings are the documented ones, `dyad.run` and `dyad.result` are present, and
the attachment's SHA-256 is the one `dyad.run` records (and a `robot.urdf` attachment's
and each `robot.mesh:FILENAME` attachment's the ones the instance names, with every
collision mesh of the URDF attached and drawn once, its bytes embedded, on `/robot/meshes`).

Usage: tools/mcap_check.py TRACE.mcap   (needs `pip install mcap==1.6.0`)
"""
import base64
import hashlib
import json
import sys
from collections import defaultdict

from mcap.reader import make_reader

EXPECTED = {
    "/signals": "dyad.Signals",
    "/object/pose": "foxglove.PoseInFrame",
    "/robot/ee": "foxglove.PoseInFrame",
    "/human/wrench": "dyad.Wrench",
    "/robot/wrench": "dyad.Wrench",
    "/robot/role": "dyad.Role",
    "/robot/prediction": "dyad.Prediction",
    "/human/intent": "dyad.Intent",
    "/robot/command": "dyad.Vector3Stamped",
    "/tf": "foxglove.FrameTransforms",
    "/scene": "foxglove.SceneUpdate",
    "/verdicts": "dyad.Verdict",
    "/log": "foxglove.Log",
    "/robustness": "dyad.Robustness",
    "/robot/joint_states": "foxglove.JointStates",
    "/robot/meshes": "foxglove.SceneUpdate",
}


def main():
    path = sys.argv[1]
    failures = []
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        summary = reader.get_summary()
        stats = summary.statistics
        counts = defaultdict(int)
        last = {}
        verdicts, judged, meshes = set(), set(), []
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            topic = channel.topic
            counts[channel.id] += 1
            if EXPECTED.get(topic) != schema.name:
                failures.append(f"{topic}: schema {schema.name}")
            if schema.encoding != "jsonschema" or channel.message_encoding != "json":
                failures.append(f"{topic}: encodings {schema.encoding}/{channel.message_encoding}")
            if message.log_time != message.publish_time:
                failures.append(f"{topic}: log_time != publish_time")
            seq, t = last.get(topic, (-1, -1))
            if message.sequence != seq + 1 or message.log_time < t:
                failures.append(f"{topic}: sequence {message.sequence} after {seq}, time {message.log_time} after {t}")
            last[topic] = (message.sequence, message.log_time)
            payload = json.loads(message.data)
            if topic == "/robot/joint_states" and any(
                set(j) != {"name", "position", "velocity", "acceleration", "effort"} for j in payload["joints"]
            ):
                failures.append(f"{topic}: joint fields {sorted(payload['joints'][0])}")
            if topic == "/verdicts":
                verdicts.add(payload["property"])
            if topic == "/robot/meshes":
                meshes.extend(payload["entities"])
                if message.log_time != 0:
                    failures.append(f"/robot/meshes at {message.log_time} ns, not once at 0")
            if topic == "/robustness":
                judged.add(payload["property"])
            stamp = payload.get("timestamp")
            if stamp is not None and stamp["sec"] * 1_000_000_000 + stamp["nsec"] != message.log_time:
                failures.append(f"{topic}: payload timestamp {stamp} != log_time {message.log_time}")
        # Every robustness series is of a property the trace has a verdict on.
        if judged - verdicts:
            failures.append(f"/robustness of {sorted(judged - verdicts)}, which have no verdict")
        for cid, n in counts.items():
            if stats.channel_message_counts.get(cid) != n:
                failures.append(f"channel {cid}: {n} messages, statistics say {stats.channel_message_counts.get(cid)}")
        if sum(counts.values()) != stats.message_count:
            failures.append("message_count mismatch")
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
        for name in ("dyad.run", "dyad.result"):
            if name not in meta:
                failures.append(f"no {name} metadata")
        atts = {a.name: a.data for a in reader.iter_attachments()}
        sha = hashlib.sha256(atts.get("instance.yaml", b"")).hexdigest()
        if meta.get("dyad.run", {}).get("instance_sha256") != sha:
            failures.append("instance.yaml SHA-256 does not match dyad.run")
        # A user URDF travels as `robot.urdf`; the instance names its SHA-256 (`sha256:`).
        if "robot.urdf" in atts:
            urdf_sha = hashlib.sha256(atts["robot.urdf"]).hexdigest()
            if f"sha256: {urdf_sha}" not in atts["instance.yaml"].decode():
                failures.append(f"robot.urdf SHA-256 {urdf_sha} is not the instance's")
            if not atts["robot.urdf"].lstrip().startswith(b"<?xml"):
                failures.append("robot.urdf is not the URDF text")
            # Each collision mesh the URDF names travels as `robot.mesh:FILENAME`, its SHA-256
            # under `mesh_sha256:` in the instance; no mesh is missing.
            urdf = atts["robot.urdf"].decode()
            for name, data in atts.items():
                if name.startswith("robot.mesh:"):
                    uri = name[len("robot.mesh:"):]
                    mesh_sha = hashlib.sha256(data).hexdigest()
                    if f"{uri}: {mesh_sha}" not in atts["instance.yaml"].decode():
                        failures.append(f"{name} SHA-256 {mesh_sha} is not the instance's")
            # Each mesh is drawn once: its bytes embedded as a model on /robot/meshes at t = 0.
            drawn = [
                base64.b64decode(model["data"])
                for e in meshes
                for model in e["models"]
            ]
            for name, data in atts.items():
                if name.startswith("robot.mesh:") and drawn.count(data) < 1:
                    failures.append(f"{name} is not drawn on /robot/meshes")
            for part in urdf.split("<collision")[1:]:
                part = part.split("</collision>")[0]
                if 'filename="' in part:
                    uri = part.split('filename="')[1].split('"')[0]
                    if "robot.mesh:" + uri not in atts:
                        failures.append(f"the URDF's collision mesh {uri} is not attached")
    for f in failures[:20]:
        print("FAIL", f)
    n = sum(counts.values())
    print(f"{path}: {n} messages on {len(counts)} channels read by python mcap; attachments {sorted(atts)}, instance sha256 {sha[:12]}")
    print(f"{1 if not failures else 0} passed, {1 if failures else 0} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
