#!/usr/bin/env python3
"""What one shadow ray per pixel can say about a penumbra narrower than a few pixels.

A Monte Carlo of straight shadow edges (random orientation, random sub-pixel offset) of a
disc light, whose visibility across the edge is the disc's segment-area profile over a ramp
of WIDTH pixels. The error is the RMSE over penumbra pixels (true visibility in (0.02,
0.98)) at the pixel centre, the suite's measure. Two one-ray-per-pixel estimators, each the
best possible of its kind (learned from half the edges, scored on the other half):

  own random sample  the pixel's own ray toward a uniform point of the disc, and E[v | its
                     result] given that the pixel is penumbra (an oracle's bound; neighbours
                     ignored): what the 1-frame figure is limited to where they add nothing;
  centre rays, k x k every pixel's ray toward the disc's centre (a hard shadow, the most
                     informative single ray for a ramp narrower than a pixel: it says on
                     which side of the ramp's middle the pixel lies), and the mean true
                     visibility of every test pixel whose k x k window of hard results is
                     the same (a lookup over all pixels, penumbra or not, as a filter would
                     be; for an ideal straight edge of known width, so a lower bound for
                     real shadows, which curve, end and cross).

docs/soft_shadows.md, "Penumbrae narrower than a pixel". Needs python3-numpy (not installed
by scripts/setup: a measurement, not CI).
Usage: scripts/one-ray-bounds.py [WIDTH ...]   (default 0.06 0.2 0.36 0.5 1 2)
"""
import collections
import sys

import numpy as np

EDGES = 400000
WINDOWS = (3, 5, 7, 9)


def visible(t):
    """Visible fraction of a unit disc whose part beyond x = -t is blocked (t in radii)."""
    t = np.clip(t, -1.0, 1.0)
    return (np.arccos(-t) + t * np.sqrt(1.0 - t * t)) / np.pi


def bounds(width, rng):
    radius = width / 2.0
    angle = rng.uniform(0.0, 2.0 * np.pi, EDGES)
    offset = rng.uniform(-0.5, 0.5, EDGES)
    v = visible(-offset / radius)  # the centre pixel's true visibility
    penumbra = (v > 0.02) & (v < 0.98)
    # Own random sample: lit with probability v; the best estimate given the result.
    lit = rng.random(EDGES) < v
    own = np.where(lit, v[penumbra & lit].mean(), v[penumbra & ~lit].mean())
    rows = [np.sqrt(((own - v)[penumbra] ** 2).mean())]
    train = np.arange(EDGES) < EDGES // 2
    for k in WINDOWS:
        r = k // 2
        ys, xs = np.mgrid[-r:r + 1, -r:r + 1].astype(np.float64)
        signed = xs[None] * np.cos(angle)[:, None, None] + ys[None] * np.sin(angle)[:, None, None] - offset[:, None, None]
        keys = [bytes(b) for b in np.packbits((signed > 0.0).reshape(EDGES, -1), axis=1)]
        sums = collections.defaultdict(lambda: [0.0, 0])
        for i in np.flatnonzero(train):
            s = sums[keys[i]]
            s[0] += v[i]
            s[1] += 1
        test = np.flatnonzero(~train & penumbra)
        estimate = np.array([sums[keys[i]][0] / sums[keys[i]][1] if keys[i] in sums else float(offset[i] < 0.0)
                             for i in test])
        rows.append(np.sqrt(((estimate - v[test]) ** 2).mean()))
    return rows


def main():
    widths = [float(w) for w in sys.argv[1:]] or [0.06, 0.2, 0.36, 0.5, 1.0, 2.0]
    rng = np.random.default_rng(1)
    print("width px  own random sample  " + "  ".join(f"centre {k}x{k}" for k in WINDOWS))
    for w in widths:
        rows = bounds(w, rng)
        print(f"{w:8.2f}  {rows[0]:17.3f}  " + "  ".join(f"{x:10.3f}" for x in rows[1:]))


if __name__ == "__main__":
    main()
