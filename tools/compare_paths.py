#!/usr/bin/python3
"""Path accuracy of `viren-cli centerline` against scikit-image on phantoms with known centerlines.

Usage (the Debian python3, which has scikit-image 0.19, SciPy and NumPy):

    /usr/bin/python3 tools/compare_paths.py [--cli build/bin/viren-cli] [--phantoms NAME ...]
        [--no-skimage] [--viren-runs before after] [--work DIR] [--json OUT.json]

For each phantom (a uint8 mask around an analytic curve, written as a raw NRRD with its spacing
and origin) it runs, from one end of the curve to the other:
  * skimage: skimage.morphology.skeletonize_3d, then the shortest route on its skeleton (26-
    connected voxel graph, edges weighted by their length in mm; start and end snapped to the
    nearest skeleton voxel in space), as peer;
  * viren before: `viren-cli centerline --centring-iterations 0` (the path of the skeleton route,
    smoothed, as before issue 12);
  * viren after: `viren-cli centerline` with its defaults (centred, extended to the end points).
and prints per phantom: mean / max distance of the path points to the true curve in mm and in %
of the lumen radius, the path length against the curve's (%), and the route coverage: the fraction
of the true curve within r/2 of the path (densified to 0.1 mm).

Phantoms (all sizes in voxels; the curves are defined in mm over the volume's extent):
  tortuous       the tortuous tube of compare_skimage.py, 256x256x200, 1 mm, r 8 mm
  tortuous-ct    the same at CT size, 512x512x400, 1 mm, r 12 mm
  tortuous-coarse the CT-sized tube at 2.8 x 2.8 x 4 mm (183x183x100), r 12 mm
  folds          the tortuous tube with haustral-fold-like ring constrictions (to 55 % of r, 3 mm
                 wide, every 18 mm), 256x256x200, 1 mm, r 10 mm
  helix-bumps    a helix of 3 turns with hemispherical wall bumps (radius 0.45 r, every 12 mm on
                 random sides), 200x200x200, 1 mm, r 7 mm
  helix-aniso    a helix of 2.5 turns on a 0.8 x 0.8 x 2.5 mm grid (240x240x80), r 6 mm
  bifurcation    a Y: a trunk of r 8 mm splitting into two curved branches of r 6 mm, 200x200x220,
                 1 mm; the route runs from the trunk's end to one branch's end
Exit status 0, or 1 when a viren-cli run failed.
"""

import argparse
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
    from scipy import sparse
    from scipy.sparse import csgraph
    from scipy.spatial import cKDTree
except ImportError as e:  # pragma: no cover - depends on the machine
    sys.exit(f"compare_paths: {e}; use /usr/bin/python3 (packaging/install-bench-deps.sh)")

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_skimage import curve_fraction, run_cli, write_nrrd  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TP = 2 * math.pi


def dense(points, step=0.05):
    """A polyline (N x 3 mm) re-sampled every `step` mm or finer (linear interpolation)."""
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    s = np.concatenate([[0], np.cumsum(seg)])
    n = max(2, int(s[-1] / step) + 1)
    t = np.linspace(0, s[-1], n)
    return np.stack([np.interp(t, s, points[:, a]) for a in range(3)], axis=1)


class Phantom:
    """A mask around one or more curves (mm relative to voxel (0,0,0)) with per-sample radii,
    plus spheres (bumps); `route` is the true centerline from start to end."""

    def __init__(self, name, size, spacing, radius_mm):
        self.name = name
        self.size = np.array(size, dtype=np.int64)
        self.spacing = np.array(spacing, dtype=float)
        self.extent = self.size * self.spacing
        self.origin = -0.5 * self.extent
        self.radius_mm = radius_mm  # nominal radius: the unit of the % columns
        self.tubes = []  # (samples N x 3, radii N)
        self.spheres = []  # (centre, radius)
        self.route = None

    def add_tube(self, pts, radii):
        pts = dense(pts)
        radii = np.interp(np.linspace(0, 1, len(pts)), np.linspace(0, 1, len(radii)), radii)
        self.tubes.append((pts, radii))
        return pts

    def mask(self):
        nx, ny, nz = (int(v) for v in self.size)
        m = np.zeros((nz, ny, nx), dtype=np.uint8)

        def fill(pts, radii):
            rmax = float(radii.max())
            pad = rmax / self.spacing + 1
            lo = np.maximum(np.floor(pts.min(axis=0) / self.spacing - pad), 0).astype(int)
            hi = np.minimum(np.ceil(pts.max(axis=0) / self.spacing + pad), self.size - 1)
            hi = hi.astype(int)
            if np.any(hi < lo):
                return
            ii, jj, kk = np.meshgrid(np.arange(lo[0], hi[0] + 1), np.arange(lo[1], hi[1] + 1),
                                     np.arange(lo[2], hi[2] + 1), indexing="ij")
            q = np.stack([ii.ravel(), jj.ravel(), kk.ravel()], axis=1) * self.spacing
            d, j = cKDTree(pts).query(q, k=1, distance_upper_bound=rmax)
            inside = np.isfinite(d)
            inside[inside] = d[inside] <= radii[j[inside]]
            m[kk.ravel()[inside], jj.ravel()[inside], ii.ravel()[inside]] = 1

        for pts, radii in self.tubes:
            chunk = 200
            for c0 in range(0, len(pts), chunk):
                fill(pts[c0:c0 + chunk + 1], radii[c0:c0 + chunk + 1])
        for c, r in self.spheres:
            fill(np.array([c]), np.array([r]))
        return m

    def world(self, p):
        return self.origin + p


def tortuous(name, size, spacing, radius, folds=False):
    ph = Phantom(name, size, spacing, radius)
    pts = curve_fraction(np.linspace(0, 1, 20001)) * ph.extent
    pts = dense(pts)
    radii = np.full(len(pts), radius)
    if folds:
        s = np.arange(len(pts)) * 0.05
        # A ring every 18 mm, 3 mm wide (cosine profile), narrowing the lumen to 55 % of r; none
        # within 10 mm of the ends, where the start and target lie.
        phase = np.mod(s, 18.0) - 9.0
        ring = np.where(np.abs(phase) < 1.5, 0.5 * (1 + np.cos(math.pi * phase / 1.5)), 0.0)
        ring[(s < 10) | (s > s[-1] - 10)] = 0
        radii = radius * (1 - 0.45 * ring)
    ph.route = ph.add_tube(pts, radii)
    return ph


def helix(name, size, spacing, radius, turns, bumps=False):
    ph = Phantom(name, size, spacing, radius)
    u = np.linspace(0, 1, 20001)
    e = ph.extent
    R = 0.3 * min(e[0], e[1])
    pts = np.stack([0.5 * e[0] + R * np.cos(TP * turns * u), 0.5 * e[1] + R * np.sin(TP * turns * u),
                    e[2] * (0.12 + 0.76 * u)], axis=1)
    ph.route = ph.add_tube(pts, np.full(2, radius))
    if bumps:
        rng = np.random.default_rng(12)
        r = ph.route
        s = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(r, axis=0), axis=1))])
        for at in np.arange(12.0, s[-1] - 12.0, 12.0):
            i = int(np.searchsorted(s, at))
            t = r[min(i + 1, len(r) - 1)] - r[max(i - 1, 0)]
            t /= np.linalg.norm(t)
            v = rng.normal(size=3)
            v -= v.dot(t) * t
            v /= np.linalg.norm(v)
            ph.spheres.append((r[i] + 0.9 * radius * v, 0.45 * radius))
    return ph


def bifurcation(name, size, spacing):
    ph = Phantom(name, size, spacing, 6.0)
    e = ph.extent
    c = np.array([0.5 * e[0], 0.5 * e[1]])
    fork = np.array([c[0], c[1], 0.45 * e[2]])
    trunk = np.stack([np.full(200, c[0]), np.full(200, c[1]), np.linspace(0.1 * e[2], fork[2], 200)],
                     axis=1)
    branches = []
    for side in (1, -1):
        u = np.linspace(0, 1, 400)
        # Leaves the fork at about 35 degrees, bending back towards the vertical.
        x = fork[0] + side * 0.3 * e[0] * (1 - (1 - u) ** 2) * 0.9
        z = fork[2] + 0.45 * e[2] * u
        branches.append(np.stack([x, np.full_like(u, c[1]), z], axis=1))
    ph.add_tube(trunk, np.full(2, 8.0))
    b0 = ph.add_tube(branches[0], np.array([7.0, 6.0, 6.0]))
    ph.add_tube(branches[1], np.array([7.0, 6.0, 6.0]))
    ph.route = dense(np.concatenate([trunk, b0[1:]]))
    return ph


PHANTOMS = {
    "tortuous": lambda: tortuous("tortuous", (256, 256, 200), (1, 1, 1), 8.0),
    "tortuous-ct": lambda: tortuous("tortuous-ct", (512, 512, 400), (1, 1, 1), 12.0),
    "tortuous-coarse": lambda: tortuous("tortuous-coarse", (183, 183, 100), (2.8, 2.8, 4.0), 12.0),
    "folds": lambda: tortuous("folds", (256, 256, 200), (1, 1, 1), 10.0, folds=True),
    "helix-bumps": lambda: helix("helix-bumps", (200, 200, 200), (1, 1, 1), 7.0, 3, bumps=True),
    "helix-aniso": lambda: helix("helix-aniso", (240, 240, 80), (0.8, 0.8, 2.5), 6.0, 2.5),
    "bifurcation": lambda: bifurcation("bifurcation", (200, 200, 220), (1, 1, 1)),
}


def measures(points_mm, ph):
    """Distances of path points (mm relative to voxel (0,0,0)) to the true route, length, cover."""
    if len(points_mm) < 2:
        return {"error": "no path"}
    tree = cKDTree(ph.route)
    d, _ = tree.query(points_mm, k=1)
    length = float(np.linalg.norm(np.diff(points_mm, axis=0), axis=1).sum())
    true_len = float(np.linalg.norm(np.diff(ph.route, axis=0), axis=1).sum())
    near, _ = cKDTree(dense(points_mm, 0.1)).query(ph.route, k=1)
    r = ph.radius_mm
    return {"mean_mm": float(d.mean()), "max_mm": float(d.max()),
            "mean_%r": 100 * float(d.mean()) / r, "max_%r": 100 * float(d.max()) / r,
            "length_%": 100 * (length / true_len - 1), "covered_%": 100 * float((near <= r / 2).mean())}


def skimage_route(mask, ph, start, end):
    """skeletonize_3d, then the shortest route (mm) on its 26-connected voxel graph."""
    from skimage.morphology import skeletonize_3d
    t0 = time.perf_counter()
    skel = skeletonize_3d(mask) != 0
    secs = time.perf_counter() - t0
    idx = np.argwhere(skel)  # [k, j, i]
    pos = idx[:, ::-1] * ph.spacing
    lut = -np.ones(skel.shape, dtype=np.int64)
    lut[tuple(idx.T)] = np.arange(len(idx))
    rows, cols, w = [], [], []
    for dk in (-1, 0, 1):
        for dj in (-1, 0, 1):
            for di in (-1, 0, 1):
                if (dk, dj, di) <= (0, 0, 0):
                    continue  # each undirected edge once
                n = idx + np.array([dk, dj, di])
                ok = np.all((n >= 0) & (n < np.array(skel.shape)), axis=1)
                nb = np.full(len(idx), -1)
                nb[ok] = lut[tuple(n[ok].T)]
                sel = nb >= 0
                rows.append(np.nonzero(sel)[0])
                cols.append(nb[sel])
                w.append(np.full(sel.sum(), np.linalg.norm(np.array([di, dj, dk]) * ph.spacing)))
    g = sparse.coo_matrix((np.concatenate(w), (np.concatenate(rows), np.concatenate(cols))),
                          shape=(len(idx), len(idx))).tocsr()
    tree = cKDTree(pos)
    s = int(tree.query(start)[1])
    t = int(tree.query(end)[1])
    _, pred = csgraph.dijkstra(g, directed=False, indices=s, return_predecessors=True)
    if pred[t] < 0 and s != t:
        return None, secs
    chain = [t]
    while chain[-1] != s:
        chain.append(int(pred[chain[-1]]))
    return pos[chain[::-1]], secs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default=os.path.join(REPO, "build", "bin", "viren-cli"))
    ap.add_argument("--phantoms", nargs="*", default=list(PHANTOMS), choices=list(PHANTOMS))
    ap.add_argument("--viren-runs", nargs="*", default=["before", "after"],
                    choices=["before", "after"])
    ap.add_argument("--centring", type=int, help="--centring-iterations of the 'after' run "
                    "(default: viren-cli's)")
    ap.add_argument("--no-skimage", action="store_true")
    ap.add_argument("--work", help="folder for masks and paths (kept)")
    ap.add_argument("--json", help="write the results as JSON here")
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="viren-paths-")
    os.makedirs(work, exist_ok=True)
    results, status = {}, 0
    try:
        for name in a.phantoms:
            t0 = time.perf_counter()
            ph = PHANTOMS[name]()
            mask = ph.mask()
            path = os.path.join(work, f"{name}.nrrd")
            write_nrrd(path, mask, ph.spacing, ph.origin)
            start, end = ph.route[0], ph.route[-1]
            print(f"{name}: {tuple(ph.size)} voxels of {tuple(ph.spacing)} mm, r {ph.radius_mm} "
                  f"mm, curve {np.linalg.norm(np.diff(ph.route, axis=0), axis=1).sum():.0f} mm "
                  f"(mask in {time.perf_counter() - t0:.1f} s)", flush=True)
            res = {}
            if not a.no_skimage:
                route, secs = skimage_route(mask, ph, start, end)
                res["skimage"] = measures(route, ph) if route is not None else {"error": "none"}
                res["skimage"]["s"] = secs
            for run in a.viren_runs:
                out = os.path.join(work, f"{name}_{run}.json")
                cmd = [a.cli, "centerline", path, "-o", out,
                       "--start", ",".join(f"{v:.4f}" for v in ph.world(start)),
                       "--end", ",".join(f"{v:.4f}" for v in ph.world(end))]
                if run == "before":
                    cmd += ["--centring-iterations", "0"]
                elif a.centring is not None:
                    cmd += ["--centring-iterations", str(a.centring)]
                wall, info, err = run_cli(cmd)
                if err:
                    res[run] = {"error": err}
                    status = 1
                    continue
                with open(out) as f:
                    pts = np.array(json.load(f)["points_mm"], dtype=float).reshape(-1, 3)
                res[run] = measures(pts - ph.origin, ph)
                res[run]["s"] = info.get("seconds", wall) if info else wall
            results[name] = res
        keys = ["mean_mm", "max_mm", "mean_%r", "max_%r", "length_%", "covered_%", "s"]
        print()
        print(f"{'phantom':16}{'run':9}" + "".join(f"{k:>11}" for k in keys))
        for name, res in results.items():
            for run, m in res.items():
                if "error" in m:
                    print(f"{name:16}{run:9}  error: {m['error']}")
                    continue
                print(f"{name:16}{run:9}" + "".join(f"{m[k]:11.2f}" for k in keys))
        if a.json:
            with open(a.json, "w") as f:
                json.dump(results, f, indent=2)
    finally:
        if not a.work:
            shutil.rmtree(work, ignore_errors=True)
    return status


if __name__ == "__main__":
    sys.exit(main())
