#!/usr/bin/python3
"""Side-by-side check of `viren-cli profile` against an independent implementation.

For every sample of the profile JSON, the mask (a NIfTI file: its sform) is resampled here with
SciPy (map_coordinates, linear) on the plane through the sample's point normal to its tangent,
thresholded at 0.5, the component holding the path point kept (scipy.ndimage.label), and
measured with scikit-image and SciPy: area (pixel count), equivalent diameter, maximum Feret
diameter (regionprops.feret_diameter_max), minimum Feret diameter (minimum width of the convex
hull over 180 directions) and the inscribed diameter (twice the maximum of the exact Euclidean
distance transform). Prints the ratios viren / peer (median, 5th and 95th percentile) per
measure.

Usage: tools/compare_profile.py MASK.nii[.gz] PROFILE.json [--pixel-mm 0.25]
(scipy and scikit-image: packaging/install-bench-deps.sh; a peer, never a product dependency).
"""
import argparse
import gzip
import json
import struct
import sys

import numpy as np
from scipy import ndimage
from skimage import measure


def read_nifti(path):
    raw = open(path, 'rb').read()
    if raw[:2] == b'\x1f\x8b':
        raw = gzip.decompress(raw)
    if struct.unpack('<i', raw[:4])[0] != 348:
        sys.exit(f'{path}: only little-endian NIfTI-1 is read here')
    dim = struct.unpack('<8h', raw[40:56])
    datatype = struct.unpack('<h', raw[70:72])[0]
    offset = int(struct.unpack('<f', raw[108:112])[0])
    slope, inter = struct.unpack('<2f', raw[112:120])
    srow = np.array(struct.unpack('<12f', raw[280:328]), dtype=float).reshape(3, 4)
    types = {2: np.uint8, 4: np.int16, 8: np.int32, 16: np.float32, 64: np.float64, 512: np.uint16}
    nx, ny, nz = dim[1], dim[2], dim[3]
    data = np.frombuffer(raw[offset:offset + nx * ny * nz * np.dtype(types[datatype]).itemsize],
                         dtype=types[datatype]).reshape(nz, ny, nx).astype(float)
    if slope != 0:
        data = data * slope + inter
    # sform maps (i, j, k) to RAS; the profile is in LPS.
    lps = np.diag([-1.0, -1.0, 1.0]) @ srow
    return data, lps


def min_feret(points):
    best = np.inf
    for a in np.linspace(0, np.pi, 180, endpoint=False):
        proj = points @ np.array([np.cos(a), np.sin(a)])
        best = min(best, proj.max() - proj.min())
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('mask')
    ap.add_argument('profile')
    ap.add_argument('--pixel-mm', type=float, default=0.25)
    args = ap.parse_args()
    data, lps = read_nifti(args.mask)
    mask = (data != 0).astype(float)
    inverse = np.linalg.inv(lps[:, :3])
    origin = lps[:, 3]
    profile = json.load(open(args.profile))
    h = args.pixel_mm
    half = 40.0
    n = int(2 * half / h) + 1
    grid = (np.arange(n) - (n - 1) / 2) * h
    gu, gv = np.meshgrid(grid, grid, indexing='ij')
    ratios = {k: [] for k in ('area_mm2', 'equivalent_diameter_mm', 'max_diameter_mm',
                              'min_diameter_mm', 'inscribed_diameter_mm')}
    for s in profile['samples']:
        p = np.array(s['point_mm'])
        t = np.array(s['tangent'])
        helper = np.array([1.0, 0, 0]) if abs(t[0]) < 0.9 else np.array([0, 1.0, 0])
        u = np.cross(t, helper)
        u /= np.linalg.norm(u)
        v = np.cross(t, u)
        world = p[:, None, None] + u[:, None, None] * gu + v[:, None, None] * gv
        ijk = np.tensordot(inverse, world - origin[:, None, None], axes=1)
        values = ndimage.map_coordinates(mask, [ijk[2], ijk[1], ijk[0]], order=1, cval=0.0)
        labels, _ = ndimage.label(values >= 0.5)
        c = (n - 1) // 2
        if labels[c, c] == 0:
            continue
        region = labels == labels[c, c]
        area = region.sum() * h * h
        props = measure.regionprops(region.astype(np.uint8))[0]
        # Pixel centres: their width plus one pixel is the region's width.
        centres = np.argwhere(region) * h
        peer = {
            'area_mm2': area,
            'equivalent_diameter_mm': 2 * np.sqrt(area / np.pi),
            'max_diameter_mm': props.feret_diameter_max * h,
            'min_diameter_mm': min_feret(centres) + h,
            'inscribed_diameter_mm': 2 * ndimage.distance_transform_edt(region).max() * h,
        }
        for k in ratios:
            if peer[k] > 0:
                ratios[k].append(s[k] / peer[k])
    print(f'{len(ratios["area_mm2"])} of {len(profile["samples"])} samples compared '
          f'(peer: SciPy map_coordinates + scikit-image {measure.__name__.split(".")[0]} regionprops, '
          f'{h} mm pixels)')
    for k, r in ratios.items():
        r = np.array(r)
        print(f'{k:24s} viren/peer median {np.median(r):.3f}  p5 {np.percentile(r, 5):.3f}  '
              f'p95 {np.percentile(r, 95):.3f}')


if __name__ == '__main__':
    main()
