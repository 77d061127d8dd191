#!/usr/bin/env python3
"""profile_sums.py PROFILE.json: prints 'sum ok' when the profile's per-line cycles add up to the
run's cycles (and the run took some), else what differs."""
import json
import sys

profile = json.load(open(sys.argv[1]))
lines = sum(line["cycles"] for line in profile["lines"])
instructions = sum(i["cycles"] for i in profile["instructions"])
total = profile["total_cycles"]
print("sum ok" if lines == instructions == total > 0 else f"lines {lines}, instructions {instructions}, run {total}")
