#!/usr/bin/env python3
"""Summary of the viewer's stats dumps (scripts/viewer-fps.sh): one row per sample taken while
playing, then the minimum and median UI fps."""
import glob
import json
import os
import statistics
import sys

rows = []
for path in sorted(glob.glob(os.path.join(sys.argv[1], "stats-*.json"))):
    with open(path) as f:
        rows.append(json.load(f))
playing = [r for r in rows if r["playing"]]
print(f"{'frame':>6} {'surfels':>8} {'ui fps':>7} {'engine fps':>10} {'view ms':>8} "
      f"{'scale':>6} {'panels ms':>9} {'frame ms':>8}")
for r in playing:
    print(f"{r['frame']:>6} {r['surfels']:>8} {r['ui_fps']:>7.0f} {r['engine_fps']:>10.1f} "
          f"{r['view_ms']:>8.1f} {r['view_scale']:>6.2f} {r['panels_ms']:>9.1f} "
          f"{r['frame_ms']:>8.1f}")
if not playing:
    sys.exit("viewer-fps: no sample was taken while playing")
fps = [r["ui_fps"] for r in playing]
print(f"while playing ({len(playing)} samples): UI fps min {min(fps):.0f}, "
      f"median {statistics.median(fps):.0f}; engine fps median "
      f"{statistics.median(r['engine_fps'] for r in playing):.1f}")
