#!/usr/bin/python3
"""Reading and segmenting a CT-sized volume: viren-cli side by side with ITK, in one run.

Usage:
    tools/compare_itk_io.py [--cli build/bin/viren-cli] [--itk-peer BUILD/itk_peer]
        [--work DIR] [--size NX NY NZ] [--runs N] [--keep] [--json OUT.json]

The ITK peer (tools/itk_peer, ITK 5.2 from Debian's libinsighttoolkit5-dev, installed by
packaging/install-bench-deps.sh) is built into build-itk-peer/ when --itk-peer is not given.

What it does:
  1. Writes a 512 x 512 x 400 int16 CT phantom (viren-cli phantom head, noise 20 HU) as gzip
     NRRD, then the same voxels as gzip NRRD, .nii.gz and .mha written by ITK (one zlib stream,
     as ITK, 3D Slicer and teem write them) and by VirEn (libdeflate members).
  2. Reads each file N times with `viren-cli info` and with `itk_peer read` (read + min/max,
     what info reports), alternating, one process per read: wall clock and peak resident
     memory (wait4's ru_maxrss) of the whole process.
  3. Segments each NRRD N times, whole process (read, connected threshold from one seed, write
     a gzip 0/1 uint8 mask): `viren-cli segment` against `itk_peer segment`.
  4. Prints medians and the ratios ITK / VirEn (above 1: VirEn is faster or smaller).
Exit status: 0 when every run worked, 1 when one failed, 2 for bad arguments.
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd):
    """Runs cmd as its own process; returns (exit code, seconds, peak RSS in MB, stderr)."""
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    seconds = time.monotonic() - start
    err = proc.stderr.read().decode(errors="replace")
    proc.stderr.close()
    code = os.waitstatus_to_exitcode(status)
    return code, seconds, usage.ru_maxrss / 1024.0, err


def build_peer():
    build = os.path.join(ROOT, "build-itk-peer")
    subprocess.run(["cmake", "-S", os.path.join(ROOT, "tools", "itk_peer"), "-B", build, "-G",
                    "Ninja"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", build], check=True, stdout=subprocess.DEVNULL)
    return os.path.join(build, "itk_peer")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cli", default=os.path.join(ROOT, "build", "bin", "viren-cli"))
    ap.add_argument("--itk-peer", default=None)
    ap.add_argument("--work", default=None)
    ap.add_argument("--size", nargs=3, type=int, default=[512, 512, 400])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--keep", action="store_true")
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    if not os.path.exists(a.cli):
        print(f"viren-cli not found: {a.cli}", file=sys.stderr)
        return 2
    peer = a.itk_peer or build_peer()
    work = a.work or tempfile.mkdtemp(prefix="viren_itk_io_")
    os.makedirs(work, exist_ok=True)
    failed = False

    def must(cmd):
        code, sec, rss, err = run(cmd)
        if code != 0:
            raise SystemExit(f"failed ({code}): {' '.join(cmd)}\n{err}")
        return sec

    size = ",".join(str(s) for s in a.size)
    src = os.path.join(work, "ct_viren.nrrd")
    print(f"writing the phantom ({size} int16) to {work} ...", flush=True)
    must([a.cli, "phantom", "head", "--size", size, "--noise", "20", "-o", src])
    files = {"NRRD gzip, VirEn": src}
    for ext, name in ((".nrrd", "NRRD gzip"), (".nii.gz", "NIfTI gzip"), (".mha", "MetaImage zlib")):
        itk_file = os.path.join(work, "ct_itk" + ext)
        must([peer, "convert", src, itk_file])
        files[f"{name}, ITK"] = itk_file
        if ext != ".nrrd":
            ours = os.path.join(work, "ct_viren" + ext)
            must([a.cli, "convert", src, ours])
            files[f"{name}, VirEn"] = ours
    voxels_mb = a.size[0] * a.size[1] * a.size[2] * 2 / 2**20

    rows = []

    def compare(label, viren_cmd, itk_cmd):
        nonlocal failed
        v, i = [], []
        for _ in range(a.runs):
            for cmd, out in ((viren_cmd, v), (itk_cmd, i)):
                code, sec, rss, err = run(cmd)
                if code != 0:
                    failed = True
                    print(f"  FAILED ({code}): {' '.join(cmd)}\n{err}", file=sys.stderr)
                out.append((sec, rss))
        vs, vr = statistics.median(s for s, _ in v), max(r for _, r in v)
        its, ir = statistics.median(s for s, _ in i), max(r for _, r in i)
        rows.append({"what": label, "viren_s": vs, "itk_s": its, "time_ratio": its / vs,
                     "viren_mb": vr, "itk_mb": ir, "memory_ratio": ir / vr,
                     "viren_runs_s": [s for s, _ in v], "itk_runs_s": [s for s, _ in i]})
        print(f"{label:34s} viren {vs:6.2f} s {vr:6.0f} MB | ITK {its:6.2f} s {ir:6.0f} MB | "
              f"ITK/VirEn time {its / vs:4.2f}, memory {ir / vr:4.2f}", flush=True)

    print(f"\nvolume: {voxels_mb:.0f} MB of voxels; {a.runs} runs each, medians (peak RSS: max)")
    for label, f in files.items():
        compare("read " + label, [a.cli, "info", f], [peer, "read", f])
    for label in ("NRRD gzip, VirEn", "NRRD gzip, ITK"):
        f = files[label]
        compare("segment " + label,
                [a.cli, "segment", f, "--seed", "0,0,0", "--lower", "-100", "--upper", "200",
                 "-o", os.path.join(work, "mask_viren.nrrd")],
                [peer, "segment", f, "0", "0", "0", "-100", "200",
                 os.path.join(work, "mask_itk.nrrd")])
    if a.json:
        with open(a.json, "w") as fh:
            json.dump({"size": a.size, "runs": a.runs, "rows": rows}, fh, indent=2)
    if not a.keep and not a.work:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
