#!/usr/bin/python3
"""The coverage table of issue 16's closing note, measured with `viren-cli coverage`.

Cases: the colon phantom (`viren-cli phantom colon`, default grid; `segment --preset air` from a
lumen point; `centerline` between the centre curve's points at 4 % and 96 %, as the cohort
workflow's test picks them) and, when /work/shared/data (or --data) holds it, the real airway
(chest_airway_ct/chest_ct.nii.gz; `segment --preset lung-airway` from the trachea seed;
`centerline --close-mm 1.5` from the trachea top to a right lower lobe bronchus, as
modules/pathfinding/NOTES.md). For each: forward, backward and both at --fov 60, 90 and 120;
the seen percentage of the flight, after the review of the listed patches (round 1) and after
--rounds review rounds, the review's reading time (the command's reading model: 15 mm/s and
3 s per visited patch unless --extra changes them), the wall's area and the seconds each run
took (the command's own "seconds": lumen, wall mesh, flight, patches and their views).

Usage: tools/coverage_table.py [--cli build/bin/viren-cli] [--data /work/shared/data]
       [--work DIR] [--rounds 3] [--extra "--size 160"] [--markdown OUT.md]
Needs VIREN_PLUGIN_PATH (or the default plugin folder) for viren-cli's plugins.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed ({r.returncode}): {' '.join(cmd)}\n{r.stderr}")
    return r.stdout


def prepare_colon(cli, work):
    ct = os.path.join(work, "colon.nrrd")
    mask = os.path.join(work, "colon.seg.nrrd")
    path = os.path.join(work, "colon.path.json")
    run([cli, "phantom", "colon", "-o", ct])
    # Lumen points of the default grid (scale 1; the workflow test's points at scale 0.748).
    run([cli, "segment", ct, "--seed", "0,23,0", "--preset", "air", "-o", mask])
    run([cli, "centerline", mask, "--start", "6.68,-26.2,-40", "--end", "-6.68,-26.2,40",
         "-o", path])
    return "colon phantom", mask, path


def prepare_airway(cli, data, work):
    ct = os.path.join(data, "chest_airway_ct", "chest_ct.nii.gz")
    if not os.path.exists(ct):
        print(f"(no {ct}: the airway is left out)", file=sys.stderr)
        return None
    mask = os.path.join(work, "airway.seg.nrrd")
    path = os.path.join(work, "airway.path.json")
    run([cli, "segment", ct, "--seed", "-7.2,-153.7,742.7", "--preset", "lung-airway", "-o", mask])
    run([cli, "centerline", mask, "--start", "-7.2,-153.7,742.7", "--end", "-56.7,-111.7,633.2",
         "--close-mm", "1.5", "-o", path])
    return "airway (chest CT)", mask, path


def measure(cli, mask, path, directions, fov, rounds, extra, work):
    out = os.path.join(work, f"cov_{os.path.basename(mask)}_{directions}_{fov}.json")
    t0 = time.monotonic()
    line = json.loads(run([cli, "coverage", mask, "--path", path, "--directions", directions,
                           "--fov", str(fov), "--review-rounds", str(rounds), *extra,
                           "-o", out]).strip().splitlines()[-1])
    wall = time.monotonic() - t0
    c = json.load(open(out))
    review = c["review"]
    return {
        "seen": c["seen_percent"],
        "patches": len(c["patches"]),
        "round1": review["rounds"][0]["seen_percent"],
        "final": review["seen_percent"],
        "rounds": len(review["rounds"]),
        "visited": review["patches_visited"],
        "reading": review["reading_time_s"],
        # Round 1 alone: the flight at the reading speed and a dwell per listed patch visited.
        "reading1": review["flight_time_s"]
        + review["rounds"][0]["patches_visited"] * review["dwell_s_per_patch"],
        "wall_mm2": c["wall_area_mm2"],
        "seconds": line["seconds"],
        "process_s": wall,
        "frames": c["frames"],
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", default="build/bin/viren-cli")
    ap.add_argument("--data", default="/work/shared/data")
    ap.add_argument("--work", default="")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--extra", default="", help="more options for every coverage run")
    ap.add_argument("--markdown", default="", help="also write the table here")
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="viren-coverage-")
    os.makedirs(work, exist_ok=True)
    cases = [prepare_colon(a.cli, work)]
    airway = prepare_airway(a.cli, a.data, work)
    if airway:
        cases.append(airway)
    extra = a.extra.split()
    rows = ["| case | directions | fov | frames | seen % | patches | after review (round 1) % "
            f"| reading time round 1 s | after {a.rounds} rounds % | patches visited "
            "| reading time s | seconds |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, mask, path in cases:
        for directions in ("forward", "backward", "both"):
            for fov in (60, 90, 120):
                m = measure(a.cli, mask, path, directions, fov, a.rounds, extra, work)
                rows.append(
                    f"| {name} | {directions} | {fov} | {m['frames']} | {m['seen']:.1f} "
                    f"| {m['patches']} | {m['round1']:.2f} | {m['reading1']:.0f} "
                    f"| {m['final']:.2f} | {m['visited']} "
                    f"| {m['reading']:.0f} | {m['seconds']:.1f} |")
                print(rows[-1], flush=True)
    text = "\n".join(rows) + "\n"
    print()
    print(text)
    if a.markdown:
        with open(a.markdown + ".part", "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(a.markdown + ".part", a.markdown)


if __name__ == "__main__":
    main()
