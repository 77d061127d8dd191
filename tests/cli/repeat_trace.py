#!/usr/bin/env python3
"""Writes a copy of a --stats JSON whose timing trace replays the run's stream TIMES times over:
a few hundred KB of deflated runs that claim a run of billions of instructions (what `mpsim
recost --max-instructions` must refuse before walking it). The stats' own counts are left as they
are, so the schema still holds and only the trace's claim is large.

usage: repeat_trace.py IN.json OUT.json TIMES"""
import base64
import json
import sys
import zlib


def varint(data, i):
    v = shift = 0
    while True:
        b = data[i]
        i += 1
        v |= (b & 0x7F) << shift
        shift += 7
        if not b & 0x80:
            return v, i


def put(out, v):
    while True:
        b = v & 0x7F
        v >>= 7
        out.append(b | (0x80 if v else 0))
        if not v:
            return


def main():
    src, dst, times = sys.argv[1], sys.argv[2], int(sys.argv[3])
    stats = json.load(open(src))
    packed = base64.b64decode(stats["timing_trace"])
    raw = zlib.decompress(packed[8:])
    assert len(raw) == int.from_bytes(packed[:8], "little")
    i = 0
    _, i = varint(raw, i)  # magic
    ncode, i = varint(raw, i)
    for _ in range(2 * ncode):
        _, i = varint(raw, i)
    nstrings, i = varint(raw, i)
    for _ in range(nstrings):
        n, i = varint(raw, i)
        i += n
    head = raw[:i]
    count, i = varint(raw, i)
    nruns, i = varint(raw, i)
    runs = []
    for _ in range(nruns):
        v, i = varint(raw, i)
        runs.append(v)
    nvalues, i = varint(raw, i)
    values_start = i
    for _ in range(nvalues):
        _, i = varint(raw, i)
    values = raw[values_start:i]

    body_runs = bytearray()
    for v in runs:
        put(body_runs, v)
    out = bytearray(head)
    put(out, count * times)
    put(out, nruns * times)
    out += bytes(body_runs) * times
    put(out, nvalues * times)
    out += values * times
    stats["timing_trace"] = base64.b64encode(len(out).to_bytes(8, "little") + zlib.compress(bytes(out), 9)).decode()
    json.dump(stats, open(dst, "w"))
    print(f"{count * times} instructions claimed in {len(stats['timing_trace'])} bytes of trace")


main()
