#!/usr/bin/python3
"""Converts the InVesalius "Cranium" example (Debian package invesalius-examples) into an NRRD
volume the workstation opens: 256 x 256 x 108 int16 HU, spacing 0.957 x 0.957 x 1.5 mm.

Usage: fetch-sample.py OUT.nrrd [INV3_FILE]

The .inv3 file is a gzipped tar holding main.plist (shape, dtype, spacing) and matrix.dat (raw
little-endian voxels, z slowest). Only the Python standard library is used."""
import gzip
import plistlib
import sys
import tarfile

DEFAULT_INV3 = "/usr/share/doc/invesalius-examples/examples/Cranium.inv3"


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    src = sys.argv[2] if len(sys.argv) > 2 else DEFAULT_INV3
    try:
        tar = tarfile.open(src, "r:*")
    except (OSError, tarfile.TarError) as e:
        sys.exit(f"fetch-sample: cannot open {src}: {e} (apt-get install invesalius-examples)")
    members = {m.name.split("/")[-1]: m for m in tar.getmembers() if m.isfile()}
    main_plist = plistlib.loads(tar.extractfile(members["main.plist"]).read())
    matrix = main_plist["matrix"]
    nz, ny, nx = matrix["shape"]
    if matrix["dtype"] != "int16":
        sys.exit(f"fetch-sample: unexpected dtype {matrix['dtype']}")
    sx, sy, sz = main_plist["spacing"]
    data = tar.extractfile(members[matrix["filename"]]).read()
    if len(data) != nx * ny * nz * 2:
        sys.exit(f"fetch-sample: matrix holds {len(data)} bytes, expected {nx * ny * nz * 2}")
    # Looked at: slice 0 is the skull base and face, the last slice the vertex (k -> superior);
    # InVesalius flips rows on import, so row 0 is posterior (the head rest) and j points
    # anterior; columns run from the patient's right to left (i -> left).
    header = (
        "NRRD0004\n"
        f"# InVesalius example '{main_plist.get('name', 'Cranium')}' converted by fetch-sample.py\n"
        "type: int16\n"
        "dimension: 3\n"
        "space: left-posterior-superior\n"
        f"sizes: {nx} {ny} {nz}\n"
        f"space directions: ({sx},0,0) (0,{-sy},0) (0,0,{sz})\n"
        "kinds: domain domain domain\n"
        "endian: little\n"
        "encoding: gzip\n"
        f"space origin: (0,{sy * (ny - 1)},0)\n"
        f"modality:=CT\n"
        "content: InVesalius Cranium head CT\n"
        "\n"
    )
    with open(out, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(gzip.compress(data, compresslevel=6))
    print(f"fetch-sample: wrote {out} ({nx} x {ny} x {nz}, spacing {sx:.4f} x {sy:.4f} x {sz} mm)")


if __name__ == "__main__":
    main()
