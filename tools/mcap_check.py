#!/usr/bin/env python3
"""Reads a dyad MCAP trace with Python's `mcap` package — an independent reader — and
checks what docs/traces.md promises: message counts equal the summary statistics, log times are
monotone and equal each payload's timestamp, sequences are contiguous per channel, schema
names and encodings are the documented ones (protobuf), every message decodes through the
descriptor its channel carries (Foxglove's `mcap-protobuf-support` decoder), every message on a
well-known channel also decodes through Foxglove's published classes (`foxglove-schemas-protobuf`),
which re-encode it to the same bytes, and the file's descriptor of each well-known message declares
the fields the published one does, `dyad.run` and `dyad.result` are present, and
the attachment's SHA-256 is the one `dyad.run` records (and a `robot.urdf` attachment's
and each `robot.mesh:FILENAME` attachment's the ones the instance names, with every
collision mesh of the URDF attached and drawn once, its bytes embedded, on `/robot/meshes`).

Usage: tools/mcap_check.py TRACE.mcap
(needs `pip install mcap==1.6.0 mcap-protobuf-support==0.6.0 foxglove-schemas-protobuf==0.4.0`)
"""
import hashlib
import importlib
import sys
from collections import defaultdict

from google.protobuf import descriptor_pb2
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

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
    "/robot/plan": "foxglove.SceneUpdate",
}


def published(name):
    """Foxglove's published class for a well-known schema (`foxglove.PoseInFrame`)."""
    short = name.split(".")[1]
    return getattr(importlib.import_module(f"foxglove_schemas_protobuf.{short}_pb2"), short)


def fields(d):
    """A message descriptor's fields as (name, number, type, label, type name)."""
    return sorted((f.name, f.number, f.type, f.label, f.type_name.lstrip(".")) for f in d.field)


def descriptor_differences(name, data):
    """How the file's descriptor of `name` differs from the published one (none: [])."""
    fds = descriptor_pb2.FileDescriptorSet.FromString(data)
    short = name.split(".")[1]
    mine = [m for f in fds.file if f.package == "foxglove" for m in f.message_type if m.name == short]
    theirs = descriptor_pb2.FileDescriptorProto()
    published(name).DESCRIPTOR.file.CopyToProto(theirs)
    want = [m for m in theirs.message_type if m.name == short]
    if len(mine) != 1 or len(want) != 1:
        return [f"{name}: {len(mine)} definitions in the file, {len(want)} published"]
    return [] if fields(mine[0]) == fields(want[0]) else [f"{name}: fields {fields(mine[0])} != {fields(want[0])}"]


def main():
    path = sys.argv[1]
    failures = []
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        stats = summary.statistics
        counts = defaultdict(int)
        last = {}
        verdicts, judged, meshes = set(), set(), []
        described = set()
        for schema, channel, message, payload in reader.iter_decoded_messages(log_time_order=False):
            topic = channel.topic
            counts[channel.id] += 1
            if EXPECTED.get(topic) != schema.name:
                failures.append(f"{topic}: schema {schema.name}")
            if schema.encoding != "protobuf" or channel.message_encoding != "protobuf":
                failures.append(f"{topic}: encodings {schema.encoding}/{channel.message_encoding}")
            if schema.name.startswith("foxglove."):
                # Foxglove's own classes read it, and write it back byte for byte.
                theirs = published(schema.name).FromString(message.data)
                if theirs.SerializeToString(deterministic=True) != message.data:
                    failures.append(f"{topic}: {schema.name} does not re-encode to its bytes")
                if schema.name not in described:
                    described.add(schema.name)
                    failures.extend(descriptor_differences(schema.name, schema.data))
            if message.log_time != message.publish_time:
                failures.append(f"{topic}: log_time != publish_time")
            seq, t = last.get(topic, (-1, -1))
            if message.sequence != seq + 1 or message.log_time < t:
                failures.append(f"{topic}: sequence {message.sequence} after {seq}, time {message.log_time} after {t}")
            last[topic] = (message.sequence, message.log_time)
            if topic == "/robot/joint_states" and not all(
                j.name and all(j.HasField(k) for k in ("position", "velocity", "acceleration", "effort"))
                for j in payload.joints
            ):
                failures.append(f"{topic}: a joint without its name, position, velocity, acceleration or effort")
            if topic == "/verdicts":
                verdicts.add(payload.property)
            if topic == "/robot/meshes":
                meshes.extend(payload.entities)
                if message.log_time != 0:
                    failures.append(f"/robot/meshes at {message.log_time} ns, not once at 0")
            if topic == "/robustness":
                judged.add(payload.property)
            stamps = [payload.timestamp] if "timestamp" in payload.DESCRIPTOR.fields_by_name else []
            stamps += [t.timestamp for t in getattr(payload, "transforms", [])]
            stamps += [e.timestamp for e in getattr(payload, "entities", [])]
            for stamp in stamps:
                if stamp.seconds * 1_000_000_000 + stamp.nanos != message.log_time:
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
            drawn = [model.data for e in meshes for model in e.models]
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
