#!/usr/bin/env python3
"""Writes the example meshes of objects/ (run from the repository root; standard library only).

- frustum.obj: a square frustum, 50 mm base, 30 mm top, 50 mm high (sloped faces: not a prism).
- wedge.stl:   a triangular prism lying on one face, ridge horizontal (binary STL).
- pebble.obj:  an icosphere (two subdivisions) squashed to 0.6 of its width in height.

All are closed, consistently oriented (outward, counter-clockwise) triangle meshes in metres,
z up. preshape rescales them to objects.mesh_size.
"""
import math
import struct


def write_obj(path, verts, faces, comment):
    with open(path, "w") as f:
        f.write(f"# {comment}\n")
        for v in verts:
            f.write("v {:.6f} {:.6f} {:.6f}\n".format(*v))
        for t in faces:
            f.write("f {} {} {}\n".format(*(i + 1 for i in t)))


def write_stl(path, verts, faces):
    with open(path, "wb") as f:
        f.write(b"preshape example mesh".ljust(80, b" "))
        f.write(struct.pack("<I", len(faces)))
        for t in faces:
            a, b, c = (verts[i] for i in t)
            u = [b[k] - a[k] for k in range(3)]
            w = [c[k] - a[k] for k in range(3)]
            n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
            l = math.sqrt(sum(x * x for x in n)) or 1.0
            f.write(struct.pack("<3f", *(x / l for x in n)))
            for p in (a, b, c):
                f.write(struct.pack("<3f", *p))
            f.write(b"\0\0")


def quads_to_tris(quads):
    return [t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]


def frustum():
    b, t, h = 0.025, 0.015, 0.05
    verts = [(-b, -b, 0), (b, -b, 0), (b, b, 0), (-b, b, 0), (-t, -t, h), (t, -t, h), (t, t, h), (-t, t, h)]
    quads = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
    return verts, quads_to_tris(quads)


def wedge():
    # Triangle in the x/z plane (base 60 mm on the table, apex 40 mm up), extruded 45 mm along y.
    w, h, d = 0.03, 0.04, 0.0225
    verts = [(-w, -d, 0), (w, -d, 0), (0, -d, h), (-w, d, 0), (w, d, 0), (0, d, h)]
    faces = [(0, 1, 2), (3, 5, 4)]  # the two triangular ends
    faces += quads_to_tris([(0, 3, 4, 1), (1, 4, 5, 2), (2, 5, 3, 0)])
    return verts, faces


def icosphere(subdivisions):
    p = (1 + math.sqrt(5)) / 2
    verts = [(-1, p, 0), (1, p, 0), (-1, -p, 0), (1, -p, 0), (0, -1, p), (0, 1, p),
             (0, -1, -p), (0, 1, -p), (p, 0, -1), (p, 0, 1), (-p, 0, -1), (-p, 0, 1)]
    verts = [tuple(x / math.sqrt(sum(c * c for c in v)) for x in v) for v in verts]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
             (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5),
             (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(subdivisions):
        cache, new = {}, []

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = [(verts[a][k] + verts[b][k]) / 2 for k in range(3)]
                l = math.sqrt(sum(c * c for c in m))
                verts.append(tuple(c / l for c in m))
                cache[key] = len(verts) - 1
            return cache[key]

        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new
    return verts, faces


def pebble():
    verts, faces = icosphere(2)
    r, squash = 0.027, 0.6
    return [(x * r, y * r, (z * squash + squash) * r) for x, y, z in verts], faces


if __name__ == "__main__":
    v, f = frustum()
    write_obj("objects/frustum.obj", v, f, "square frustum: 50 mm base, 30 mm top, 50 mm high; z up")
    v, f = wedge()
    write_stl("objects/wedge.stl", v, f)
    v, f = pebble()
    write_obj("objects/pebble.obj", v, f, "icosphere (2 subdivisions) squashed to 0.6 in height; z up")
