#!/usr/bin/python3
"""Read hexapod recorder files from Python (Debian's python3-protobuf; run with /usr/bin/python3).

    /usr/bin/python3 tools/hexapod_log_read.py RECORDING [--topic T] [--show N] [--json]

RECORDING is a segment (.hxr) or a directory of segments. Each record on disk is
    b"HXR1" | uint32 LE length | uint32 LE CRC-32 (zlib.crc32) of the payload | payload
and the payload is a serialized hexapod.telemetry.pb.Record (common/telemetry/proto/recording.proto).
The Python classes are generated with protoc into a temporary directory at start-up.
Prints per-topic sample counts (and the first N samples of --topic); with --json one JSON object
that also gives, per type, the bytes of its stored definition (type_bytes).
"""
import argparse
import importlib
import json
import os
import struct
import subprocess
import sys
import tempfile
import zlib

MAGIC = b"HXR1"
HEADER = struct.Struct("<4sII")


def load_schema():
    """Generates recording_pb2 from the .proto next to this repository's telemetry library."""
    proto_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common", "telemetry", "proto")
    out = tempfile.mkdtemp(prefix="hexapod-log-py-")
    subprocess.run(["protoc", "--python_out=" + out, "-I", proto_dir,
                    os.path.join(proto_dir, "recording.proto")], check=True)
    sys.path.insert(0, out)
    return importlib.import_module("recording_pb2")


def read_records(path, pb):
    """Yields (offset, Record) of one segment; damaged records are reported and skipped."""
    with open(path, "rb") as f:
        data = f.read()
    pos = 0
    while pos + HEADER.size <= len(data):
        magic, length, crc = HEADER.unpack_from(data, pos)
        body = data[pos + HEADER.size: pos + HEADER.size + length]
        if magic == MAGIC and len(body) == length and zlib.crc32(body) == crc:
            rec = pb.Record()
            rec.ParseFromString(body)
            yield pos, rec
            pos += HEADER.size + length
            continue
        print(f"{path}: offset {pos}: damaged or truncated record, resynchronising", file=sys.stderr)
        nxt = data.find(MAGIC, pos + 1)
        if nxt < 0:
            break
        pos = nxt


def segments(path):
    if os.path.isdir(path):
        return sorted(os.path.join(path, n) for n in os.listdir(path) if n.endswith(".hxr"))
    return [path]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("recording")
    ap.add_argument("--topic")
    ap.add_argument("--show", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    pb = load_schema()
    counts, types, shown = {}, {}, 0
    for seg in segments(args.recording):
        for offset, rec in read_records(seg, pb):
            kind = rec.WhichOneof("body")
            if kind in ("header", "type"):
                # Format 2: Fast DDS TypeObjects (bytes stored per type); format 1: IDL text.
                for t in (rec.header.types if kind == "header" else [rec.type]):
                    types[t.type_name] = sum(len(e.object) for e in t.type_objects) or len(t.idl_text)
            elif kind == "sample":
                s = rec.sample
                counts[s.topic] = counts.get(s.topic, 0) + 1
                if args.topic == s.topic and shown < args.show and not args.json:
                    shown += 1
                    print(f"{s.topic} seq={s.sequence} source_ns={s.source_ns} "
                          f"reception_ns={s.reception_ns} payload={len(s.payload)} bytes "
                          f"(encapsulation {s.payload[:2].hex()})")
            elif kind == "event" and not args.json:
                e = rec.event
                if e.kind != pb.Event.SEGMENT_CLOSED:
                    print(f"event {pb.Event.Kind.Name(e.kind)} {e.topic} count={e.count} {e.message}")
    if args.json:
        print(json.dumps({"samples": sum(counts.values()), "topics": counts, "type_bytes": types}))
    else:
        for topic, n in sorted(counts.items()):
            print(f"{topic}: {n} samples")


if __name__ == "__main__":
    main()
