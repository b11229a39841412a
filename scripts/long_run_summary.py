#!/usr/bin/env python3
"""Summarises a long run (scripts/long-run.sh): per window of frames, the median frame time,
the map size and the memory; the peak RSS of the whole process from /usr/bin/time -v.

usage: long_run_summary.py FRAMES_CSV TIME_TXT WINDOW
"""
import csv
import statistics
import sys


def main():
    rows = list(csv.DictReader(open(sys.argv[1])))
    window = int(sys.argv[3])
    peak_kb = 0
    for line in open(sys.argv[2]):
        if "Maximum resident set size" in line:
            peak_kb = int(line.split(":")[1])
    print(f"frames {len(rows)}, peak RSS of the whole run (incl. network and export) "
          f"{peak_kb / 1024:.0f} MiB")
    print("| frames | median ms/frame (wall) | p95 (wall) | median CPU ms/frame | p95 CPU | "
          "surfels at end | segments | graph nodes | graph edges | RSS MiB at end | peak RSS MiB |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for start in range(0, len(rows), window):
        w = rows[start:start + window]
        ms = sorted(float(r["frame_ms"]) for r in w)
        cpu = sorted(float(r["frame_cpu_ms"]) for r in w)
        last = w[-1]
        print(f"| {start + 1}-{start + len(w)} | {statistics.median(ms):.1f} | "
              f"{ms[int(0.95 * (len(ms) - 1))]:.1f} | {statistics.median(cpu):.1f} | "
              f"{cpu[int(0.95 * (len(cpu) - 1))]:.1f} | {last['surfels']} | {last['segments']} | "
              f"{last['graph_nodes']} | {last['graph_edges']} | {float(last['rss_mb']):.0f} | "
              f"{float(last['peak_rss_mb']):.0f} |")


if __name__ == "__main__":
    main()
