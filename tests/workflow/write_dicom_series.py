#!/usr/bin/env python3
"""write_dicom_series.py NRRD OUT_DIR STUDY_UID SERIES_UID ACCESSION PATIENT_ID

Writes an axis-aligned int16 NRRD (`viren-cli phantom`: gzip or raw encoding, diagonal space
directions, LPS) as a CT Image Storage series, one file per slice (`<k+1>.dcm`, explicit VR
little endian), with the given study, series, accession number and patient, for the cohort
workflow's PACS test. Standard library only (no pydicom on Debian's base system)."""
import gzip
import os
import struct
import sys

CT = "1.2.840.10008.5.1.4.1.1.2"


def read_nrrd(path):
    raw = open(path, "rb").read()
    head, body = raw.split(b"\n\n", 1)
    h = {}
    for line in head.decode().splitlines()[1:]:
        if ":" in line and not line.startswith("#"):
            k, v = line.split(":", 1)
            h[k.strip()] = v.lstrip("=").strip()
    if h.get("type") not in ("short", "int16", "int16_t", "signed short") or h.get("endian", "little") != "little":
        sys.exit(f"{path}: not a little-endian int16 NRRD")
    size = [int(v) for v in h["sizes"].split()]
    dirs = [[float(c) for c in d.strip("()").split(",")] for d in h["space directions"].split()]
    if any(dirs[a][b] != 0 for a in range(3) for b in range(3) if a != b):
        sys.exit(f"{path}: not axis-aligned")
    spacing = [dirs[a][a] for a in range(3)]
    origin = [float(c) for c in h["space origin"].strip("()").split(",")]
    data = gzip.decompress(body) if h["encoding"] == "gzip" else body
    if len(data) != size[0] * size[1] * size[2] * 2:
        sys.exit(f"{path}: {len(data)} bytes of voxels for {size}")
    return size, spacing, origin, data


def element(group, elem, vr, value):
    if isinstance(value, str):
        value = value.encode()
        if len(value) % 2:
            value += b"\0" if vr == "UI" else b" "
    if vr in ("OB", "OW"):
        return struct.pack("<HH2sHI", group, elem, vr.encode(), 0, len(value)) + value
    return struct.pack("<HH2sH", group, elem, vr.encode(), len(value)) + value


def us(v):
    return struct.pack("<H", v)


def main(nrrd, out, study_uid, series_uid, accession, patient_id):
    (nx, ny, nz), (sx, sy, sz), (ox, oy, oz), data = read_nrrd(nrrd)
    os.makedirs(out, exist_ok=True)
    plane = nx * ny * 2
    for k in range(nz):
        sop = f"{series_uid}.{k + 1}"
        meta = b"".join([
            element(2, 0x01, "OB", b"\0\1"), element(2, 0x02, "UI", CT), element(2, 0x03, "UI", sop),
            element(2, 0x10, "UI", "1.2.840.10008.1.2.1"), element(2, 0x12, "UI", "1.2.826.0.1.3680043.10.999"),
        ])
        meta = element(2, 0x00, "UL", struct.pack("<I", len(meta))) + meta
        ds = b"".join([
            element(0x08, 0x16, "UI", CT), element(0x08, 0x18, "UI", sop),
            element(0x08, 0x20, "DA", "20260101"), element(0x08, 0x30, "TM", "120000"),
            element(0x08, 0x50, "SH", accession), element(0x08, 0x60, "CS", "CT"),
            element(0x08, 0x1030, "LO", "CT COLON PHANTOM"),
            element(0x10, 0x10, "PN", "PHANTOM^" + patient_id), element(0x10, 0x20, "LO", patient_id),
            element(0x18, 0x50, "DS", f"{sz:g}"),
            element(0x20, 0x0D, "UI", study_uid), element(0x20, 0x0E, "UI", series_uid),
            element(0x20, 0x11, "IS", "1"), element(0x20, 0x13, "IS", str(k + 1)),
            element(0x20, 0x32, "DS", f"{ox:g}\\{oy:g}\\{oz + k * sz:g}"),
            element(0x20, 0x37, "DS", "1\\0\\0\\0\\1\\0"),
            element(0x28, 0x02, "US", us(1)), element(0x28, 0x04, "CS", "MONOCHROME2"),
            element(0x28, 0x10, "US", us(ny)), element(0x28, 0x11, "US", us(nx)),
            element(0x28, 0x30, "DS", f"{sy:g}\\{sx:g}"),
            element(0x28, 0x100, "US", us(16)), element(0x28, 0x101, "US", us(16)),
            element(0x28, 0x102, "US", us(15)), element(0x28, 0x103, "US", us(1)),
            element(0x28, 0x1052, "DS", "0"), element(0x28, 0x1053, "DS", "1"),
            element(0x7FE0, 0x10, "OW", data[k * plane:(k + 1) * plane]),
        ])
        with open(os.path.join(out, f"{k + 1}.dcm"), "wb") as f:
            f.write(b"\0" * 128 + b"DICM" + meta + ds)


if __name__ == "__main__":
    if len(sys.argv) != 7:
        sys.exit(__doc__)
    main(*sys.argv[1:])
