#!/usr/bin/env python3
"""Penumbra width and a one-sample error bound per light, from the soft-shadow suite's dumps.

For every build/test-output/*_1_frame/reference_<i>.png (the Embree reference visibility that
tests/gpu/test_soft_shadows.cpp writes) it prints:
  - penumbra pixels (reference in (0.02, 0.98)) and 0.5-level crossings between 4-neighbours;
    their ratio / 0.96 is about the penumbra ramp's width in pixels;
  - the RMSE over penumbra pixels of the best estimate from a pixel's own single binary sample
    (E[v | sample], given that the pixel is penumbra and the distribution of v over such
    pixels): a bound on what one sample per pixel can say where neighbours add nothing (a
    ramp much narrower than a pixel). docs/soft_shadows.md, "Penumbrae narrower than a pixel".
Needs python3-numpy and python3-pil (not installed by scripts/setup: a measurement, not CI).
Usage: scripts/penumbra-widths.py [TEST-OUTPUT-DIR]   (default build/test-output)
"""
import glob
import os
import sys

import numpy as np
from PIL import Image

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "build", "test-output")
for d in sorted(glob.glob(os.path.join(root, "*_1_frame"))):
    for ref in sorted(glob.glob(os.path.join(d, "reference_*.png"))):
        v = np.asarray(Image.open(ref).convert("L"), dtype=np.float64) / 255
        penumbra = (v > 0.02) & (v < 0.98)
        n = int(penumbra.sum())
        if n == 0:
            continue
        lit = v >= 0.5
        crossings = int((lit[:, 1:] != lit[:, :-1]).sum() + (lit[1:, :] != lit[:-1, :]).sum())
        vp = v[penumbra]
        e1 = np.sum(vp * vp) / np.sum(vp)              # E[v | the sample saw the light]
        e0 = np.sum(vp * (1 - vp)) / np.sum(1 - vp)    # E[v | it was blocked]
        bound = np.sqrt(np.mean(vp * (vp - e1) ** 2 + (1 - vp) * (vp - e0) ** 2))
        print(f"{os.path.basename(d):40s} {os.path.basename(ref):16s} penumbra {n:5d} crossings {crossings:5d} "
              f"width ~{n / max(crossings, 1) / 0.96:.2f} px  own-sample bound {bound:.3f}")
