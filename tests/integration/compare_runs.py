#!/usr/bin/env python3
"""compare_runs.py DIR_A DIR_B: exits 1 unless both run folders hold the same results
(metrics.json without its wall-clock "timing", visits.csv, coverage.csv and the recording's
content byte for byte)."""
import gzip
import json
import sys
from pathlib import Path

a, b = Path(sys.argv[1]), Path(sys.argv[2])
ma, mb = (json.loads((d / "metrics.json").read_text()) for d in (a, b))
ma.pop("timing", None)
mb.pop("timing", None)
problems = []
if ma != mb:
    keys = sorted(k for k in set(ma) | set(mb) if ma.get(k) != mb.get(k))
    problems.append("metrics differ in " + ", ".join(f"{k}: {ma.get(k)} vs {mb.get(k)}" for k in keys))
for name in ("visits.csv", "coverage.csv"):
    if (a / name).read_bytes() != (b / name).read_bytes():
        problems.append(f"{name} differs")
ra, rb = (d / "recording.bin.gz" for d in (a, b))
if not ra.exists() or not rb.exists():
    problems.append("a recording.bin.gz is missing")
elif gzip.decompress(ra.read_bytes()) != gzip.decompress(rb.read_bytes()):
    problems.append("the recordings differ")
if problems:
    print("\n".join(problems))
    sys.exit(1)
print(f"identical: {a} and {b}")
