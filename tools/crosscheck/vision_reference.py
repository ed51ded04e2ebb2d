#!/usr/bin/env python3
"""Regenerates the scipy reference responses of the vision scale space (tests/fixtures/vision_scipy/).

The fixture is a deterministic synthetic 128 x 128 8-bit image (shapes over a shaded
background, some touching the border, a fine texture and hash noise) and, for every scale
sigma_i = 2^(i/2), i = 0..10 (the default scale space of a 128-pixel image), the five
scale-normalised basis responses [s I_x, s I_y, s^2 I_xx, s^2 I_xy, s^2 I_yy] that
`preshape::vision::ScaleSpace` stores, computed by scipy.ndimage.gaussian_filter with
mode='nearest' (clamp-to-edge, the border rule of docs/algorithms.md) and truncate=8, i.e.
the full Gaussian derivative: the kernel tail beyond 8 sigma is below 1e-13 of its peak.

Files written (little-endian):
  image.u8       128*128 bytes, row-major
  responses.f32  scale-major, then basis, then the sampled grid (rows of `coords` x `coords`)
  meta.json      sigmas, bases, coords, and per scale and basis the range (max - min) and
                 the root mean square of the response over the full image

The grid `coords` keeps the five border rows/columns on each side and every fifth one
inside, so the border, where filtering rules differ most, is fully represented while the
fixture stays small (about 240 KB).

Usage: python3 tools/crosscheck/vision_reference.py [--out tests/fixtures/vision_scipy]
Needs numpy and scipy (tools/crosscheck/install_vision.sh installs them); CI does not.
"""

import argparse
import json
import os
import sys

try:
    import numpy as np
    from scipy import ndimage
except ImportError:
    print("numpy and scipy are needed: run tools/crosscheck/install_vision.sh", file=sys.stderr)
    sys.exit(2)

SIZE = 128
SCALES = 11
BASES = ["x", "y", "xx", "xy", "yy"]
# (order along axis 0 = rows = y, order along axis 1 = columns = x), derivative order
ORDERS = [((0, 1), 1), ((1, 0), 1), ((0, 2), 2), ((1, 1), 2), ((2, 0), 2)]


def convex_inside(px, py, verts):
    """True where (px, py) is inside the convex polygon (either orientation)."""
    inside = np.ones(px.shape, dtype=bool)
    n = len(verts)
    area = sum(verts[i][0] * verts[(i + 1) % n][1] - verts[(i + 1) % n][0] * verts[i][1] for i in range(n))
    sign = 1.0 if area > 0 else -1.0
    for i in range(n):
        (ax, ay), (bx, by) = verts[i], verts[(i + 1) % n]
        inside &= sign * ((bx - ax) * (py - ay) - (by - ay) * (px - ax)) >= 0
    return inside


def rotated_rect(cx, cy, hw, hh, angle):
    c, s = np.cos(angle), np.sin(angle)
    return [(cx + c * u - s * v, cy + s * u + c * v) for u, v in [(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)]]


def make_image():
    """The synthetic test image as uint8 (pixel centres at integer coordinates)."""
    ss = 4  # subsamples per pixel side
    t = (np.arange(SIZE * ss) + 0.5) / ss - 0.5
    px, py = np.meshgrid(t, t)
    v = 0.45 + 0.002 * (px - 64) - 0.0015 * (py - 64)
    shapes = [
        (rotated_rect(50, 58, 22, 16, 0.3), 0.85),  # large rotated rectangle
        ([(-6, 88), (14, 88), (14, 112), (-6, 112)], 0.92),  # bar across the left border
        ([(96, 127.5 + 6), (127.5 + 6, 100), (127.5 + 6, 127.5 + 6)], 0.1),  # corner triangle
        ([(70, -6), (84, -6), (80, 10)], 0.75),  # wedge across the top border
        (rotated_rect(100, 76, 3, 12, -0.7), 0.2),  # thin slanted bar
    ]
    for verts, val in shapes:
        v = np.where(convex_inside(px, py, verts), val, v)
    for cx, cy, r, val in [(98, 30, 9, 0.15), (30, 110, 3, 0.95), (40, 15, 2, 0.05), (118, 50, 5, 0.8)]:
        v = np.where((px - cx) ** 2 + (py - cy) ** 2 <= r * r, val, v)
    patch = (px > 62) & (px < 92) & (py > 92) & (py < 122)
    v = v + np.where(patch, 0.12 * np.sin(0.9 * px + 0.4 * py), 0.0)
    v = v.reshape(SIZE, ss, SIZE, ss).mean(axis=(1, 3))
    # Hash noise (uniform in [-0.02, 0.02]) from integer arithmetic, identical everywhere.
    idx = np.arange(SIZE * SIZE, dtype=np.uint64).reshape(SIZE, SIZE)
    h = (idx * np.uint64(2654435761) + np.uint64(97531)) % np.uint64(4294967296)
    h = (h ^ (h >> np.uint64(13))) * np.uint64(1274126177) % np.uint64(4294967296)
    v = v + 0.04 * ((h % np.uint64(65536)).astype(np.float64) / 65535.0 - 0.5)
    return np.clip(np.round(v * 255.0), 0, 255).astype(np.uint8)


def coords():
    inner = list(range(9, SIZE - 5, 5))
    return sorted(set(list(range(5)) + inner + list(range(SIZE - 5, SIZE))))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--out", default=os.path.join(here, "..", "..", "tests", "fixtures", "vision_scipy"))
    ap.add_argument("--truncate", type=float, default=8.0)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    img = make_image()
    plane = img.astype(np.float64) / 255.0
    cs = coords()
    sigmas = [2.0 ** (i / 2.0) for i in range(SCALES)]
    out, ranges, rms = [], [], []
    for s in sigmas:
        rr, rm = [], []
        for order, d in ORDERS:
            r = ndimage.gaussian_filter(plane, s, order=order, mode="nearest", truncate=args.truncate) * s**d
            rr.append(float(r.max() - r.min()))
            rm.append(float(np.sqrt(np.mean(r * r))))
            out.append(r[np.ix_(cs, cs)].astype("<f4"))
        ranges.append(rr)
        rms.append(rm)
    img.tofile(os.path.join(args.out, "image.u8"))
    np.concatenate([a.ravel() for a in out]).tofile(os.path.join(args.out, "responses.f32"))
    meta = {
        "width": SIZE,
        "height": SIZE,
        "sigmas": sigmas,
        "bases": BASES,
        "coords": cs,
        "range": ranges,
        "rms": rms,
        "generator": "tools/crosscheck/vision_reference.py",
        "scipy": __import__("scipy").__version__,
        "truncate": args.truncate,
        "mode": "nearest",
    }
    with open(os.path.join(args.out, "meta.json"), "w") as f:
        json.dump(meta, f, indent=1)
        f.write("\n")
    print(f"wrote {args.out}: {len(sigmas)} scales x {len(BASES)} bases on a {len(cs)}x{len(cs)} grid")


if __name__ == "__main__":
    main()
