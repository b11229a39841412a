#!/usr/bin/env python3
"""Chains generated rooms into one ScanNet-layout sequence (scripts/long-run.sh).

usage: long_run_chain.py ROOMS_DIR ROOMS FRAMES_PER_ROOM SPACING_M OUT_DIR

Frame f of room k becomes frame k * FRAMES_PER_ROOM + f; its colour and depth are symbolic links
to the generated files, its camera-to-world pose is shifted by k * SPACING_M along x. Every room
comes from the same sensor, so the intrinsics of room 0 serve all (checked).
"""
import os
import shutil
import sys


def main():
    rooms_dir, rooms, per, spacing, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), \
        float(sys.argv[4]), sys.argv[5]
    shutil.rmtree(out, ignore_errors=True)
    for sub in ("color", "depth", "pose", "intrinsic"):
        os.makedirs(os.path.join(out, sub))
    scenes = sorted(d for d in os.listdir(rooms_dir) if d.startswith("scene_"))[:rooms]
    if len(scenes) != rooms:
        sys.exit(f"long_run_chain: {rooms_dir}: {len(scenes)} scenes, expected {rooms}")
    first_k = None
    for k, scene in enumerate(scenes):
        src = os.path.abspath(os.path.join(rooms_dir, scene))
        k_text = open(os.path.join(src, "intrinsic", "intrinsic_depth.txt")).read()
        if first_k is None:
            first_k = k_text
            for name in ("intrinsic_depth.txt", "intrinsic_color.txt"):
                shutil.copy(os.path.join(src, "intrinsic", name), os.path.join(out, "intrinsic"))
        elif k_text != first_k:
            sys.exit(f"long_run_chain: {scene} has other intrinsics")
        for f in range(per):
            n = k * per + f
            os.symlink(os.path.join(src, "color", f"{f}.jpg"), os.path.join(out, "color", f"{n}.jpg"))
            os.symlink(os.path.join(src, "depth", f"{f}.png"), os.path.join(out, "depth", f"{n}.png"))
            rows = [line.split() for line in open(os.path.join(src, "pose", f"{f}.txt"))
                    if line.strip()]
            rows[0][3] = repr(float(rows[0][3]) + k * spacing)
            with open(os.path.join(out, "pose", f"{n}.txt"), "w") as pose:
                pose.write("".join(" ".join(r) + "\n" for r in rows))
    print(f"long_run_chain: {out}: {rooms * per} frames from {rooms} rooms")


if __name__ == "__main__":
    main()
