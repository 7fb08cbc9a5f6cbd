#!/usr/bin/env python3
"""How large a Dyad trace would be with protobuf messages instead of JSON (#27 item 3's
evaluation): reads a recorded trace with Python's mcap reader, re-encodes every message —
Foxglove's well-known schemas through Foxglove's own protobuf classes
(`foxglove-schemas-protobuf`), Dyad's `dyad.*` messages through protobuf messages with the
same fields (doubles for numbers, the time as google.protobuf.Timestamp) — and compresses both
encodings the way Dyad's writer does (zstd level 1, one frame per 1 MiB chunk of messages),
printing bytes per tick and MB per simulated minute for each, per topic and in all.

Usage: tools/protobuf_size.py TRACE.mcap
(needs `pip install mcap==1.6.0 foxglove-schemas-protobuf zstandard`)
"""
import json
import math
import sys
from collections import defaultdict

import zstandard
from google.protobuf import descriptor_pb2, descriptor_pool, json_format, message_factory
from google.protobuf import timestamp_pb2  # noqa: F401  (registers google/protobuf/timestamp.proto)
from mcap.reader import make_reader

CHUNK = 1 << 20
T = descriptor_pb2.FieldDescriptorProto

# Dyad's own messages as protobuf: (field, type, label, message type name).
DYAD = {
    "dyad.Signals": [("timestamp", "ts"), ("values", "rdouble")],
    "dyad.Wrench": [("timestamp", "ts"), ("frame_id", "string"), ("force", "vec3"), ("torque", "vec3")],
    "dyad.Role": [("timestamp", "ts"), ("role", "string"), ("index", "double")],
    "dyad.Prediction": [("timestamp", "ts"), ("label", "string"), ("index", "double")],
    "dyad.Intent": [("timestamp", "ts"), ("goal", "string"), ("changed", "bool"), ("grasping", "bool")],
    "dyad.Vector3Stamped": [("timestamp", "ts"), ("frame_id", "string"), ("vector", "vec3")],
    "dyad.Verdict": [
        ("timestamp", "ts"), ("property", "string"), ("kind", "string"), ("holds", "bool"),
        ("robustness", "double"), ("at_s", "double"), ("window_cut", "bool"),
    ],
    "dyad.Robustness": [("timestamp", "ts"), ("property", "string"), ("kind", "string"), ("robustness", "double")],
}


def dyad_classes():
    pool = descriptor_pool.Default()
    f = descriptor_pb2.FileDescriptorProto(name="dyad_eval.proto", package="dyad", syntax="proto3")
    f.dependency.append("google/protobuf/timestamp.proto")
    v = f.message_type.add(name="Vector3")
    for i, k in enumerate("xyz", 1):
        v.field.add(name=k, number=i, type=T.TYPE_DOUBLE, label=T.LABEL_OPTIONAL)
    for full, fields in DYAD.items():
        m = f.message_type.add(name=full.split(".")[1])
        for i, (name, kind) in enumerate(fields, 1):
            fd = m.field.add(name=name, number=i, label=T.LABEL_OPTIONAL)
            if kind == "ts":
                fd.type, fd.type_name = T.TYPE_MESSAGE, ".google.protobuf.Timestamp"
            elif kind == "vec3":
                fd.type, fd.type_name = T.TYPE_MESSAGE, ".dyad.Vector3"
            elif kind == "rdouble":
                fd.type, fd.label = T.TYPE_DOUBLE, T.LABEL_REPEATED
            else:
                fd.type = {"string": T.TYPE_STRING, "double": T.TYPE_DOUBLE, "bool": T.TYPE_BOOL}[kind]
    pool.Add(f)
    return {full: message_factory.GetMessageClass(pool.FindMessageTypeByName(full)) for full in DYAD}


def foxglove_class(name):
    short = name.split(".")[1]
    module = __import__(f"foxglove_schemas_protobuf.{short}_pb2", fromlist=[short])
    return getattr(module, short)


def as_proto_json(v, key=None):
    """Dyad's JSON as protobuf's JSON mapping: {sec, nsec} times as RFC 3339 strings,
    lifetimes as durations, null (infinite) numbers as "Infinity"."""
    if isinstance(v, dict):
        if set(v) == {"sec", "nsec"}:
            if key == "lifetime":
                return f"{v['sec'] + v['nsec'] * 1e-9:.9f}s"
            ts = timestamp_pb2.Timestamp(seconds=v["sec"], nanos=v["nsec"])
            return ts.ToJsonString()
        return {k: as_proto_json(x, k) for k, x in v.items()}
    if isinstance(v, list):
        return [as_proto_json(x, key) for x in v]
    if v is None:
        return "Infinity"
    return v


def compressed(sizes_in_order):
    """zstd level 1 over 1 MiB chunks of the concatenated payloads (the writer's chunking)."""
    c = zstandard.ZstdCompressor(level=1)
    total, buf = 0, bytearray()
    for b in sizes_in_order:
        buf += b
        if len(buf) >= CHUNK:
            total += len(c.compress(bytes(buf)))
            buf = bytearray()
    if buf:
        total += len(c.compress(bytes(buf)))
    return total


def main():
    path = sys.argv[1]
    dyad = dyad_classes()
    classes = {}
    raw = defaultdict(lambda: [0, 0, 0])  # topic -> [messages, json bytes, protobuf bytes]
    json_stream, proto_stream = [], []
    t_max = 0
    with open(path, "rb") as fh:
        for schema, channel, message in make_reader(fh).iter_messages(log_time_order=True):
            t_max = max(t_max, message.log_time)
            payload = json.loads(message.data)
            name = schema.name
            if name not in classes:
                classes[name] = dyad[name] if name in dyad else foxglove_class(name)
            pb = classes[name]()
            if name == "dyad.Signals":
                pb.timestamp.FromJsonString(as_proto_json(payload["timestamp"]))
                pb.values.extend(math.inf if x is None else x for x in payload["values"])
            else:
                body = as_proto_json(payload)
                if name == "dyad.Verdict" and isinstance(body["robustness"], str):
                    body["robustness"] = "Infinity" if body["robustness"] == "inf" else "-Infinity"
                json_format.ParseDict(body, pb)
            data = pb.SerializeToString(deterministic=True)
            r = raw[channel.topic]
            r[0] += 1
            r[1] += len(message.data)
            r[2] += len(data)
            json_stream.append(message.data)
            proto_stream.append(data)
    minutes = t_max * 1e-9 / 60.0
    ticks = max(r[0] for t, r in raw.items() if t == "/signals")
    print(f"{path}: {t_max * 1e-9:.3f} s simulated, {ticks} ticks")
    print(f"{'topic':<22} {'messages':>9} {'JSON B/msg':>11} {'protobuf B/msg':>15}")
    for topic, (n, j, p) in sorted(raw.items()):
        print(f"{topic:<22} {n:>9} {j / n:>11.1f} {p / n:>15.1f}")
    jr, pr = sum(r[1] for r in raw.values()), sum(r[2] for r in raw.values())
    jc, pc = compressed(json_stream), compressed(proto_stream)
    print(f"payloads, raw:        JSON {jr / ticks:8.1f} B/tick, protobuf {pr / ticks:8.1f} B/tick ({pr / jr:.2f}×)")
    print(f"payloads, zstd 1:     JSON {jc / ticks:8.1f} B/tick, protobuf {pc / ticks:8.1f} B/tick ({pc / jc:.2f}×)")
    print(f"per simulated minute: JSON {jc / minutes / 1e6:.2f} MB, protobuf {pc / minutes / 1e6:.2f} MB (payloads; record framing and indexes add to both)")


if __name__ == "__main__":
    main()
