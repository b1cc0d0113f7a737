#!/usr/bin/env python3
"""The seams of a joined clip: the raw warping error (hedcut metrics' per-pair figures)
of the pairs across each cut, over its cross-fade, against the median of the pairs inside
the segments. Prints the worst pair of each seam as a multiple of that median; exits 1
when one is above LIMIT.

    seams.py MANIFEST METRICS_JSON LIMIT
"""
import json
import statistics
import sys

manifest, metrics, limit = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), float(sys.argv[3])
# The pair (t - 1, t) is hedcut metrics' frame t + 1 (1-based); a fade of F frames into a
# segment starting at frame s spans the pairs into frames s .. s + F.
seams = [set(range(s["start_frame"] + 1, s["start_frame"] + s["fade_in"] + 2)) for s in manifest["segments"][1:]]
pairs = {p["frame"]: p["mae_raw"] for p in metrics["outputs"][0]["per_pair"]}
inside = statistics.median(v for f, v in pairs.items() if not any(f in s for s in seams))
worst = [max(pairs[f] for f in s if f in pairs) / inside for s in seams]
print("seams: the worst pair of each", [round(w, 2) for w in worst], "x the segments' median", round(inside, 4))
sys.exit(0 if worst and max(worst) <= limit else 1)
