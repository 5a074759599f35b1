#!/usr/bin/env python3
"""Compares two folders of hexweb outputs file by file, byte for byte except the measured times
(JSON keys "time_s", "load_s", "seconds"; report.md's timing sentences). Exit 0 when the same,
1 with the differing files listed. Used by the pipeline test (CLI against the library) and for
moves of the pipeline (run the bundled jobs with the old and the new binary, pinned to one CPU
with taskset, since threaded reductions are not bitwise reproducible).

usage: same_outputs.py DIR_A DIR_B
"""
import json
import os
import re
import sys

TIME_KEYS = {"time_s", "load_s", "seconds", "elapsed_s"}


def strip_times(value):
    if isinstance(value, dict):
        return {k: strip_times(v) for k, v in value.items() if k not in TIME_KEYS}
    if isinstance(value, list):
        return [strip_times(v) for v in value]
    return value


def normalized(path):
    data = open(path, "rb").read()
    if path.endswith(".json"):
        return json.dumps(strip_times(json.loads(data)), sort_keys=True).encode()
    if path.endswith(".md"):
        text = data.decode()
        text = re.sub(r"[0-9.e+-]+ s\b", "<t> s", text)
        text = re.sub(r"Time per phase \(s\):[^\n]*", "Time per phase", text)
        return text.encode()
    return data


def main(a, b):
    diffs = []
    names_a = sorted(os.listdir(a))
    names_b = sorted(os.listdir(b))
    if names_a != names_b:
        diffs.append("file lists differ: %s vs %s" % (names_a, names_b))
    for name in set(names_a) & set(names_b):
        pa, pb = os.path.join(a, name), os.path.join(b, name)
        if os.path.isdir(pa):
            if main(pa, pb):
                diffs.append(name + "/")
        elif normalized(pa) != normalized(pb):
            diffs.append(name)
    for d in sorted(diffs):
        print("differs: %s" % os.path.join(a, d))
    return 1 if diffs else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
