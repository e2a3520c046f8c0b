#!/usr/bin/python3
"""Writes the latitude-longitude sphere of tests/support/test_bodies.h (make_uv_sphere) as an
ASCII STL file, for timing `dissel added-mass` as a whole process (docs/performance.md).

    tests/bench/uv_sphere_stl.py BANDS SECTORS RADIUS_M OUT.stl

Vertices on the sphere, coordinates in metres with 17 significant digits; the polar bands are
fans of triangles, every other cell a planar quadrilateral split into two triangles."""
import math
import sys


def main(argv):
    if len(argv) != 5:
        sys.exit("usage: uv_sphere_stl.py BANDS SECTORS RADIUS_M OUT.stl")
    try:
        bands, sectors, radius = int(argv[1]), int(argv[2]), float(argv[3])
    except ValueError as e:
        sys.exit(f"uv_sphere_stl.py: {e}")
    if bands < 2 or sectors < 3 or not radius > 0:
        sys.exit("uv_sphere_stl.py: expected BANDS >= 2, SECTORS >= 3, RADIUS_M > 0")
    v = [(0.0, 0.0, -radius)]
    for i in range(1, bands):
        t = math.pi * i / bands
        z, r = -radius * math.cos(t), radius * math.sin(t)
        for k in range(sectors):
            p = 2 * math.pi * k / sectors
            v.append((r * math.cos(p), r * math.sin(p), z))
    v.append((0.0, 0.0, radius))
    top = len(v) - 1

    def vid(i, k):
        return 1 + (i - 1) * sectors + k % sectors

    tris = []
    for k in range(sectors):
        tris.append((0, vid(1, k + 1), vid(1, k)))
        for i in range(1, bands - 1):
            tris.append((vid(i, k), vid(i, k + 1), vid(i + 1, k + 1)))
            tris.append((vid(i, k), vid(i + 1, k + 1), vid(i + 1, k)))
        tris.append((vid(bands - 1, k), vid(bands - 1, k + 1), top))
    lines = ["solid uv_sphere"]
    for t in tris:
        a, b, c = (v[j] for j in t)
        u = [b[m] - a[m] for m in range(3)]
        w = [c[m] - a[m] for m in range(3)]
        n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
        s = math.sqrt(sum(x * x for x in n))
        lines.append("facet normal %.17g %.17g %.17g" % tuple(x / s for x in n))
        lines.append("outer loop")
        for p in (a, b, c):
            lines.append("vertex %.17g %.17g %.17g" % p)
        lines.append("endloop")
        lines.append("endfacet")
    lines.append("endsolid uv_sphere")
    with open(argv[4], "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main(sys.argv)
