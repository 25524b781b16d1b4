#!/usr/bin/python3
"""Compare VirEn's 3D thinning with scikit-image's skeletonize_3d on a tortuous tube.

Usage (the Debian python3: packaging/install-bench-deps.sh installs scikit-image 0.19, SciPy and
NumPy for it; the pyenv python3 on PATH may lack them):

    /usr/bin/python3 tools/compare_skimage.py [--cli build/bin/viren-cli] [--work DIR]
        [--size NX NY NZ] [--spacing SX SY SZ] [--radius-mm R] [--variants viren ma-sonka]
        [--prune both|on|off] [--no-skimage] [--no-centerline] [--keep] [--json OUT.json]

What it does:
  1. Generates a uint8 mask (default 512 x 512 x 400, 1 mm voxels) holding one tortuous tube
     around a known analytic curve (a helix of 1.5 turns with a varying radius and sinusoidal
     wobbles on every axis, about 1330 mm long at the default size; the same curve as
     tests/bench/bench_thinning.cpp). The curve is defined in mm over the volume's extent, so
     --spacing gives an anisotropic grid of the same physical tube; the radius defaults to
     12 mm x (extent in x / 512 mm). The mask is written as a raw NRRD (space directions,
     space origin) to the work folder (default: a temporary folder, removed unless --keep).
  2. Runs skimage.morphology.skeletonize_3d on the mask (wall clock of the call alone).
  3. For each --variants: `viren-cli skeleton MASK -o SKEL.nrrd --variant V` (pruned, and with
     --no-prune unless --prune on/off picks one) and `viren-cli centerline MASK --start A
     --end B -o PATH.json --variant V` from one tube end to the other (wall clock of the whole
     process: reading, computing, writing; the CLI's own compute seconds are reported too).
  4. Quality of each skeleton: voxels, end points (one 26-neighbour), junction voxels (three or
     more), 26-connected components, mean / max distance of the skeleton voxel centres to the
     analytic curve in mm, in voxels (index space) and as a fraction of the radius, and the
     largest distance from the curve to the skeleton (how much of the curve it misses, e.g.
     shortened ends). For the centerline paths: the same distances of the path points and the
     path length against the curve's.
  5. Prints a side-by-side table and writes it as JSON with --json.

Exit status: 0 when every run worked, 1 when a viren-cli run failed (its error is in the table),
2 for bad arguments or missing packages.
"""

import argparse
import gzip
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

try:
    import numpy as np
    from scipy import ndimage
    from scipy.spatial import cKDTree
except ImportError as e:  # pragma: no cover - depends on the machine
    sys.exit(f"compare_skimage: {e}; run packaging/install-bench-deps.sh and use /usr/bin/python3")

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


# ----- The tube ---------------------------------------------------------------------------------

def curve_fraction(u):
    """The curve at u in [0, 1] as fractions of the volume's extent, shape (len(u), 3)."""
    tp = 2 * math.pi
    theta = tp * 1.5 * u
    r = 0.26 * (1 + 0.2 * np.sin(tp * 2 * u))
    x = 0.5 + r * np.cos(theta) + 0.04 * np.sin(tp * 4 * u)
    y = 0.5 + r * np.sin(theta) + 0.04 * np.cos(tp * 3 * u + 0.5)
    z = 0.1 + 0.8 * u + 0.02 * np.sin(tp * 3 * u)
    return np.stack([x, y, z], axis=1)


class Tube:
    """The analytic curve of a grid (sizes, spacing in mm), sampled densely."""

    def __init__(self, size, spacing, radius_mm, step_mm=0.05):
        self.size = np.array(size, dtype=np.int64)
        self.spacing = np.array(spacing, dtype=float)
        self.extent = self.size * self.spacing
        self.origin = -0.5 * self.extent  # world LPS mm of voxel (0, 0, 0)
        self.radius_mm = radius_mm
        # Sample finely enough that the nearest sample is the nearest curve point to ~1e-4 mm.
        coarse = curve_fraction(np.linspace(0, 1, 20001)) * self.extent
        length = np.linalg.norm(np.diff(coarse, axis=0), axis=1).sum()
        n = max(20001, int(length / step_mm) + 1)
        self.u = np.linspace(0, 1, n)
        self.mm = curve_fraction(self.u) * self.extent  # relative to voxel (0,0,0), mm
        self.length_mm = float(np.linalg.norm(np.diff(self.mm, axis=0), axis=1).sum())
        self.tree_mm = cKDTree(self.mm)
        self.tree_index = cKDTree(self.mm / self.spacing)

    def world(self, u):
        return self.origin + curve_fraction(np.array([u]))[0] * self.extent

    def mask(self):
        """uint8 array indexed [k, j, i] (x fastest in memory): 1 within radius_mm of the curve."""
        nx, ny, nz = (int(v) for v in self.size)
        m = np.zeros((nz, ny, nx), dtype=np.uint8)
        pad = self.radius_mm / self.spacing + 1
        chunk = 200  # samples per piece of the curve (10 mm at 0.05 mm)
        for c0 in range(0, len(self.mm), chunk):
            pts = self.mm[c0:c0 + chunk + 1]
            lo = np.maximum(np.floor(pts.min(axis=0) / self.spacing - pad), 0).astype(int)
            hi = np.minimum(np.ceil(pts.max(axis=0) / self.spacing + pad),
                            self.size - 1).astype(int)
            if np.any(hi < lo):
                continue
            ii, jj, kk = np.meshgrid(np.arange(lo[0], hi[0] + 1), np.arange(lo[1], hi[1] + 1),
                                     np.arange(lo[2], hi[2] + 1), indexing="ij")
            q = np.stack([ii.ravel(), jj.ravel(), kk.ravel()], axis=1) * self.spacing
            # Every tube voxel lies within the radius of some sample, whose piece's box holds it.
            d, _ = cKDTree(pts).query(q, k=1, distance_upper_bound=self.radius_mm)
            inside = np.isfinite(d)
            m[kk.ravel()[inside], jj.ravel()[inside], ii.ravel()[inside]] = 1
        return m


# ----- NRRD -------------------------------------------------------------------------------------

def write_nrrd(path, array_kji, spacing, origin):
    nz, ny, nx = array_kji.shape
    header = (
        "NRRD0004\n"
        "# tortuous tube mask written by tools/compare_skimage.py\n"
        "type: uint8\n"
        "dimension: 3\n"
        "space: left-posterior-superior\n"
        f"sizes: {nx} {ny} {nz}\n"
        f"space directions: ({spacing[0]!r},0,0) (0,{spacing[1]!r},0) (0,0,{spacing[2]!r})\n"
        "kinds: domain domain domain\n"
        "endian: little\n"
        "encoding: raw\n"
        f"space origin: ({origin[0]!r},{origin[1]!r},{origin[2]!r})\n"
        "\n")
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(np.ascontiguousarray(array_kji, dtype=np.uint8).tobytes())


def read_nrrd(path):
    """A uint8 (or other scalar) attached-data NRRD with raw or gzip encoding, as [k, j, i]."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"\n\n")
    if not data.startswith(b"NRRD") or end < 0:
        raise ValueError(f"{path}: not an attached-header NRRD")
    fields = {}
    for line in data[:end].decode("latin-1").splitlines()[1:]:
        if line.startswith("#") or ":" not in line:
            continue
        key, _, value = line.partition(":")
        fields[key.strip().lower()] = value.lstrip("=").strip()
    payload = data[end + 2:]
    encoding = fields.get("encoding", "raw")
    if encoding in ("gzip", "gz"):
        payload = gzip.decompress(payload)
    elif encoding != "raw":
        raise ValueError(f"{path}: encoding {encoding} not supported here")
    types = {"uint8": np.uint8, "unsigned char": np.uint8, "uchar": np.uint8, "int16": np.int16,
             "short": np.int16, "uint16": np.uint16, "float": np.float32}
    dtype = np.dtype(types[fields["type"]]).newbyteorder(
        "<" if fields.get("endian", "little") == "little" else ">")
    nx, ny, nz = (int(v) for v in fields["sizes"].split())
    return np.frombuffer(payload, dtype=dtype, count=nx * ny * nz).reshape(nz, ny, nx)


# ----- Measures ---------------------------------------------------------------------------------

def distance_stats(points_mm, tube):
    """Distances of points (relative mm, N x 3) to the analytic curve."""
    if len(points_mm) == 0:
        return {}
    dmm, _ = tube.tree_mm.query(points_mm, k=1)
    dvox, _ = tube.tree_index.query(points_mm / tube.spacing, k=1)
    return {
        "mean_dist_mm": float(dmm.mean()), "max_dist_mm": float(dmm.max()),
        "mean_dist_vox": float(dvox.mean()), "max_dist_vox": float(dvox.max()),
        "mean_dist_radius": float(dmm.mean() / tube.radius_mm),
        "max_dist_radius": float(dmm.max() / tube.radius_mm),
        # How far the curve gets from these points (missed ends, gaps), in mm.
        "curve_to_points_max_mm": float(cKDTree(points_mm).query(tube.mm, k=1)[0].max()),
    }


def skeleton_measures(skel_kji, tube):
    s = skel_kji != 0
    idx = np.argwhere(s)  # [k, j, i]
    out = {"voxels": int(len(idx))}
    if len(idx) == 0:
        return out
    lo = np.maximum(idx.min(axis=0) - 1, 0)
    hi = idx.max(axis=0) + 2
    box = s[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]].astype(np.uint8)
    neighbours = ndimage.convolve(box, np.ones((3, 3, 3), dtype=np.uint8), mode="constant") - box
    nb = neighbours[box != 0]
    _, components = ndimage.label(box, structure=np.ones((3, 3, 3)))
    out.update({"end_points": int((nb == 1).sum()), "junction_voxels": int((nb >= 3).sum()),
                "isolated_voxels": int((nb == 0).sum()), "components": int(components)})
    out.update(distance_stats(idx[:, ::-1] * tube.spacing, tube))
    return out


def path_measures(path_json, tube):
    with open(path_json) as f:
        p = json.load(f)
    pts = np.array(p["points_mm"], dtype=float).reshape(-1, 3) - tube.origin
    out = {"points": int(len(pts)), "length_mm": float(p.get("length_mm", 0.0)),
           "curve_length_mm": tube.length_mm}
    out.update(distance_stats(pts, tube))
    sk = p.get("skeleton", {})
    for key in ("voxels", "end_points", "junctions"):
        if key in sk:
            out["graph_" + key] = sk[key]
    return out


# ----- Runs -------------------------------------------------------------------------------------

def run_cli(cmd):
    """Runs viren-cli; returns (wall seconds, parsed JSON line or None, error text or None)."""
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        last = (p.stderr.strip().splitlines() or [""])[-1]
        return wall, None, f"exit {p.returncode}: {last}"
    line = next((l for l in reversed(p.stdout.splitlines()) if l.startswith("{")), None)
    try:
        return wall, (json.loads(line) if line else None), None
    except json.JSONDecodeError:
        return wall, None, None


def fmt(v):
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.3f}" if abs(v) < 1000 else f"{v:.1f}"
    return str(v)


def print_table(results):
    names = list(results)
    if not names:
        print("(nothing run)")
        return
    keys = []
    for r in results.values():
        for k in r:
            if k not in keys:
                keys.append(k)
    width = max(len(k) for k in keys) + 2
    colw = [max(12, len(n) + 2) for n in names]
    print("".ljust(width) + "".join(n.rjust(w) for n, w in zip(names, colw)))
    for k in keys:
        row = k.ljust(width)
        for n, w in zip(names, colw):
            v = results[n].get(k)
            text = fmt(v) if k != "error" else ("yes" if v else "-")
            row += text.rjust(w)
        print(row)
    for n in names:
        if results[n].get("error"):
            print(f"{n}: {results[n]['error']}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default=os.path.join(REPO, "build", "bin", "viren-cli"))
    ap.add_argument("--work", help="folder for the mask and the outputs (kept)")
    ap.add_argument("--keep", action="store_true", help="keep the temporary work folder")
    ap.add_argument("--size", type=int, nargs=3, default=[512, 512, 400],
                    metavar=("NX", "NY", "NZ"))
    ap.add_argument("--spacing", type=float, nargs=3, default=[1.0, 1.0, 1.0],
                    metavar=("SX", "SY", "SZ"), help="voxel size in mm (default 1 1 1)")
    ap.add_argument("--radius-mm", type=float,
                    help="tube radius in mm (default 12 x extent in x / 512 mm)")
    ap.add_argument("--variants", nargs="*", default=["viren", "ma-sonka"],
                    help="thinning variants to run through viren-cli (none: skimage only)")
    ap.add_argument("--prune", choices=["both", "on", "off"], default="both",
                    help="viren-cli skeleton with pruning, without (--no-prune) or both")
    ap.add_argument("--no-skimage", action="store_true", help="skip skeletonize_3d")
    ap.add_argument("--no-centerline", action="store_true", help="skip viren-cli centerline")
    ap.add_argument("--json", help="write the table as JSON here")
    a = ap.parse_args()
    if min(a.size) < 16 or min(a.spacing) <= 0:
        ap.error("--size must be at least 16 per axis and --spacing positive")
    radius = a.radius_mm if a.radius_mm else 12.0 * a.size[0] * a.spacing[0] / 512.0
    run_viren = bool(a.variants)
    if run_viren and not os.access(a.cli, os.X_OK):
        ap.error(f"viren-cli not found at {a.cli} (give --cli, or --variants with no names)")
    if not a.no_skimage:
        try:
            from skimage.morphology import skeletonize_3d
        except ImportError as e:
            sys.exit(f"compare_skimage: {e}; run packaging/install-bench-deps.sh")

    work = a.work or tempfile.mkdtemp(prefix="viren-skimage-")
    os.makedirs(work, exist_ok=True)
    status = 0
    try:
        t0 = time.perf_counter()
        tube = Tube(a.size, a.spacing, radius)
        mask = tube.mask()
        gen = time.perf_counter() - t0
        mask_path = os.path.join(work, "tube_mask.nrrd")
        write_nrrd(mask_path, mask, tube.spacing, tube.origin)
        start, end = tube.world(0.0), tube.world(1.0)
        config = {"size": a.size, "spacing_mm": a.spacing, "radius_mm": radius,
                  "radius_vox": [radius / s for s in a.spacing],
                  "curve_length_mm": tube.length_mm, "object_voxels": int(mask.sum()),
                  "start_mm": start.tolist(), "end_mm": end.tolist(), "mask": mask_path,
                  "generate_s": gen}
        print(f"mask {a.size[0]} x {a.size[1]} x {a.size[2]}, spacing {a.spacing} mm, tube radius "
              f"{radius:.2f} mm, curve {tube.length_mm:.1f} mm, {config['object_voxels']} object "
              f"voxels (generated in {gen:.1f} s) -> {mask_path}", flush=True)

        results = {}
        if not a.no_skimage:
            t0 = time.perf_counter()
            skel = skeletonize_3d(mask)
            secs = time.perf_counter() - t0
            r = {"wall_s": secs}
            r.update(skeleton_measures(skel, tube))
            results["skimage"] = r
            print(f"skimage skeletonize_3d: {secs:.2f} s", flush=True)
            del skel

        start_arg = ",".join(f"{v:.4f}" for v in start)
        end_arg = ",".join(f"{v:.4f}" for v in end)
        prune_modes = {"both": [True, False], "on": [True], "off": [False]}[a.prune]
        def run_and_measure(name, cmd, measure):
            """Runs one viren-cli command, times it and records the measures of its output."""
            wall, info, err = run_cli(cmd)
            r = {"wall_s": wall}
            if info and "seconds" in info:
                r["cli_compute_s"] = info["seconds"]
            if err:
                r["error"] = err
            else:
                r.update(measure())
            results[name] = r
            print(f"{name}: {wall:.2f} s{' ' + err if err else ''}", flush=True)
            return 1 if err else 0

        for variant in a.variants:
            for prune in prune_modes:
                name = f"{variant}{'' if prune else ' no-prune'}"
                out = os.path.join(work, f"skel_{variant}{'' if prune else '_noprune'}.nrrd")
                cmd = [a.cli, "skeleton", mask_path, "-o", out, "--variant", variant]
                if not prune:
                    cmd.append("--no-prune")
                status |= run_and_measure(name, cmd,
                                          lambda out=out: skeleton_measures(read_nrrd(out), tube))
            if not a.no_centerline:
                out = os.path.join(work, f"path_{variant}.json")
                cmd = [a.cli, "centerline", mask_path, "--start", start_arg, "--end", end_arg,
                       "-o", out, "--variant", variant]
                status |= run_and_measure(f"{variant} path", cmd,
                                          lambda out=out: path_measures(out, tube))

        print()
        print_table(results)
        if a.json:
            with open(a.json, "w") as f:
                json.dump({"config": config, "results": results}, f, indent=2)
            print(f"wrote {a.json}")
    finally:
        if not a.work and not a.keep:
            shutil.rmtree(work, ignore_errors=True)
        elif not a.work:
            print(f"work folder kept: {work}")
    return status


if __name__ == "__main__":
    sys.exit(main())
