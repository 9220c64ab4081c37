#!/usr/bin/env python3
"""Writes the small test meshes and height map under scenarios/meshes/ (committed; run
again only to change them): a chamfered block as an OBJ with one named group per face, a
wedge as an ASCII STL, a pyramid as an ASCII PLY, and a 33 x 33 16-bit grayscale PNG of
two mounds (and twin/tests/data/rgb.png, a colour image a height map must refuse). Every solid is convex, so each triangle is wound counter-clockwise seen from
outside by turning it to face away from the solid's centroid. Standard library only."""
import math
import os
import struct
import zlib

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenarios", "meshes")


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def outward(vertices, faces):
    """Each polygon (vertex indices) as fan triangles facing away from the centroid."""
    centre = [sum(v[i] for v in vertices) / len(vertices) for i in range(3)]
    out = []
    for name, polygon in faces:
        triangles = []
        for k in range(1, len(polygon) - 1):
            t = [polygon[0], polygon[k], polygon[k + 1]]
            a, b, c = (vertices[i] for i in t)
            middle = [(a[i] + b[i] + c[i]) / 3 for i in range(3)]
            if dot(cross(sub(b, a), sub(c, a)), sub(middle, centre)) < 0:
                t = [t[0], t[2], t[1]]
            triangles.append(t)
        out.append((name, triangles))
    return out


def block_obj():
    # 0.3 m deep (x), 0.6 m wide (y), 0.25 m high, the file's origin at the bottom's
    # centre; the front's upper 0.1 m chamfered at 45 deg back to x = -0.05.
    profile = [(-0.15, 0.0), (0.15, 0.0), (0.15, 0.25), (-0.05, 0.25), (-0.15, 0.15)]
    vertices = [[x, y, z] for y in (0.3, -0.3) for (x, z) in profile]
    left = [0, 1, 2, 3, 4]
    right = [5, 6, 7, 8, 9]
    faces = [
        ("bottom", [0, 1, 6, 5]),
        ("back", [1, 2, 7, 6]),
        ("top", [2, 3, 8, 7]),
        ("chamfer", [3, 4, 9, 8]),
        ("front", [4, 0, 5, 9]),
        ("left", left),
        ("right", right),
    ]
    lines = ["# A chamfered block: one group per face (scripts/make_scene_meshes.py)."]
    lines += ["v %.4f %.4f %.4f" % tuple(v) for v in vertices]
    for name, triangles in outward(vertices, faces):
        lines.append("g " + name)
        lines += ["f %d %d %d" % tuple(i + 1 for i in t) for t in triangles]
    return "\n".join(lines) + "\n"


def wedge_stl():
    # A ramp 0.4 m long (x), 0.3 m wide, rising to 0.15 m at +x; origin at the bottom's
    # centre.
    vertices = [
        [-0.2, -0.15, 0.0], [0.2, -0.15, 0.0], [0.2, 0.15, 0.0], [-0.2, 0.15, 0.0],
        [0.2, -0.15, 0.15], [0.2, 0.15, 0.15],
    ]
    faces = [
        ("bottom", [0, 1, 2, 3]),
        ("slope", [0, 3, 5, 4]),
        ("back", [1, 4, 5, 2]),
        ("side", [0, 4, 1]),
        ("side", [3, 2, 5]),
    ]
    lines = ["solid wedge"]
    for _, triangles in outward(vertices, faces):
        for t in triangles:
            a, b, c = (vertices[i] for i in t)
            n = cross(sub(b, a), sub(c, a))
            length = math.sqrt(dot(n, n))
            lines.append("  facet normal %.6f %.6f %.6f" % tuple(x / length for x in n))
            lines.append("    outer loop")
            lines += ["      vertex %.4f %.4f %.4f" % tuple(vertices[i]) for i in t]
            lines.append("    endloop")
            lines.append("  endfacet")
    lines.append("endsolid wedge")
    return "\n".join(lines) + "\n"


def pyramid_ply():
    # A square pyramid 0.3 m across and 0.2 m high, origin at the base's centre.
    vertices = [[-0.15, -0.15, 0.0], [0.15, -0.15, 0.0], [0.15, 0.15, 0.0], [-0.15, 0.15, 0.0],
                [0.0, 0.0, 0.2]]
    faces = [("base", [0, 1, 2, 3])] + [("side", [k, (k + 1) % 4, 4]) for k in range(4)]
    polygons = [p for _, triangles in outward(vertices, faces) for p in triangles]
    lines = [
        "ply", "format ascii 1.0", "comment scripts/make_scene_meshes.py",
        "element vertex %d" % len(vertices),
        "property float x", "property float y", "property float z",
        "element face %d" % len(polygons), "property list uchar int vertex_indices",
        "end_header",
    ]
    lines += ["%.4f %.4f %.4f" % tuple(v) for v in vertices]
    lines += ["3 %d %d %d" % tuple(p) for p in polygons]
    return "\n".join(lines) + "\n"


def png_file(width, height, depth, color, rows):
    """A PNG of raw sample rows (bytes each), filter 0."""
    raw = b"".join(b"\x00" + row for row in rows)

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    header = struct.pack(">IIBBBBB", width, height, depth, color, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def mounds_png(size=33, metres_per_count=1e-4, extent_m=1.6):
    """Two mounds (0.12 m and 0.06 m high) over a 1.6 m square, as 16-bit counts; row 0 is
    the +y edge."""
    rows = []
    for i in range(size):
        y = extent_m / 2 - extent_m * i / (size - 1)
        row = []
        for j in range(size):
            x = -extent_m / 2 + extent_m * j / (size - 1)
            h = 0.12 * math.exp(-((x - 0.2) ** 2 + y ** 2) / 0.06)
            h += 0.06 * math.exp(-((x + 0.35) ** 2 + (y - 0.35) ** 2) / 0.02)
            row.append(int(round(h / metres_per_count)))
        rows.append(row)
    samples = [b"".join(struct.pack(">H", c) for c in row) for row in rows]
    return png_file(size, size, 16, 0, samples)


def main():
    os.makedirs(OUT, exist_ok=True)
    for name, text in (("block.obj", block_obj()), ("wedge.stl", wedge_stl()),
                       ("pyramid.ply", pyramid_ply())):
        with open(os.path.join(OUT, name), "w") as f:
            f.write(text)
    with open(os.path.join(OUT, "mounds.png"), "wb") as f:
        f.write(mounds_png())
    # A colour image, which a height map must not be (twin/tests/scene_files.rs).
    data = os.path.join(os.path.dirname(OUT), "..", "twin", "tests", "data")
    os.makedirs(data, exist_ok=True)
    with open(os.path.join(data, "rgb.png"), "wb") as f:
        f.write(png_file(2, 2, 8, 2, [bytes(6), bytes(6)]))


if __name__ == "__main__":
    main()
