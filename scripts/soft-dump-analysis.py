#!/usr/bin/env python3
"""Offline looks at soft-shadow dumps against the Embree reference (docs/soft_shadows.md).

The first two are tries at the suite's one-frame figures ("Penumbrae narrower than a pixel"),
neither kept, from the 1-frame dumps that
tests/gpu/test_soft_shadows.cpp leaves in build/test-output/<scene>_1_frame/: the raw one-ray
visibility (the first panel of side_by_side_0.png), the denoised visibility_0.png and the
Embree reference_0.png. Penumbra pixels: reference in (0.02, 0.98), away from the background
(non-finite position.pfm) but, unlike the suite, including geometric edges.

  edge-fit DIR WIDTH [RADIUS SIGMA]  a straight edge with the sun disc's profile, its width
                                     WIDTH px given exactly, fitted per pixel to the window's
                                     one-ray samples (posterior mean over 64 angles x 81 offsets)
  own-sample DIR                     the first frame's leaks, and out = s + k (denoised - s)
                                     toward the pixel's own sample s, for k = 1 .. 0
The last two take any dump ("At 1920x1080 on the H100"):

  calibration DUMP IMAGES            any dump (deferred_demo --dump-dir DUMP, then
                                     voltex_reference --dump-dir DUMP --images IMAGES): the
                                     reference's mean per bin of the denoised value over the
                                     penumbra, away from the edges voltex_reference excludes, and
                                     the RMSE left if each output were replaced by its bin's
                                     mean (the best any tone curve of the output could do)
  leaks DUMP IMAGES                  where the leaks are (umbra shown above 0.2): how far each
                                     lies from the nearest lit pixel (reference > 0.5), and
                                     their values
Needs python3-numpy and python3-pil (not installed by scripts/setup: a measurement, not CI).
"""
import sys

import numpy as np
from PIL import Image


def read_pfm(path):
    with open(path, "rb") as f:
        channels = 3 if f.readline().strip() == b"PF" else 1
        w, h = (int(x) for x in f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4").reshape(h, w, channels)
    return data[::-1]


def load(d):
    ref = np.asarray(Image.open(d + "/reference_0.png"), dtype=np.float64) / 255
    den = np.asarray(Image.open(d + "/visibility_0.png"), dtype=np.float64) / 255
    raw = np.asarray(Image.open(d + "/side_by_side_0.png").convert("L"), dtype=np.float64)[:, : ref.shape[1]] / 255
    background = ~np.all(np.isfinite(read_pfm(d + "/position.pfm")), axis=2)
    return ref, den, raw, background


def disc_profile(t):  # visible fraction of a disc whose centre lies t widths beyond the edge
    u = np.clip(2 * t, -1, 1)
    return (np.arccos(-u) + u * np.sqrt(1 - u * u)) / np.pi


def edge_fit(d, width, radius=3, sigma=2.0):
    ref, den, raw, background = load(d)
    penumbra = (ref > 0.02) & (ref < 0.98) & ~background
    ys, xs = np.mgrid[-radius : radius + 1, -radius : radius + 1]
    thetas = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    offsets = np.linspace(-radius - 1, radius + 1, 81)
    dist = (np.cos(thetas)[:, None, None, None] * xs + np.sin(thetas)[:, None, None, None] * ys
            - offsets[None, :, None, None])
    p = np.clip(disc_profile(dist / width), 0.02, 0.98)
    log_p, log_q = np.log(p), np.log(1 - p)
    centre = disc_profile(-offsets / width)
    weight = np.exp(-(xs ** 2 + ys ** 2) / (2 * sigma * sigma))
    out = den.copy()
    h, w = ref.shape
    for y in range(radius, h - radius):
        for x in range(radius, w - radius):
            window = raw[y - radius : y + radius + 1, x - radius : x + radius + 1]
            if window.min() == window.max():
                continue
            ll = np.sum(weight * np.where(window > 0.5, log_p, log_q), axis=(2, 3))
            post = np.exp(ll - ll.max())
            out[y, x] = np.sum(post * centre[None, :]) / np.sum(post)
    rmse = lambda img: np.sqrt(np.mean((img[penumbra] - ref[penumbra]) ** 2))
    print(f"{d}: penumbra {penumbra.sum()} px, RMSE denoised {rmse(den):.4f}, edge fit {rmse(out):.4f}")


def own_sample(d):
    ref, den, raw, background = load(d)
    penumbra = (ref > 0.02) & (ref < 0.98) & ~background
    umbra, lit = (ref <= 0.02) & ~background, (ref >= 0.98) & ~background
    leak = umbra & (den > 0.2)
    print(f"{d}: {leak.sum()} leak pixels, own ray blocked at {(raw[leak] < 0.5).sum()}")
    for k in (1.0, 0.75, 0.5, 0.25, 0.0):
        out = raw + (den - raw) * k
        r = np.sqrt(np.mean((out[penumbra] - ref[penumbra]) ** 2))
        print(f"  k {k:.2f}: penumbra RMSE {r:.4f}, leaks {100 * np.mean(out[umbra] > 0.2):.2f}%, "
              f"false shadow {100 * np.mean(out[lit] < 0.8):.2f}%")


def calibration(dump, images):
    ours = np.asarray(Image.open(dump + "/visibility_0.png").convert("L"), dtype=np.float64) / 255
    ref = np.asarray(Image.open(images + "/reference_0.png").convert("L"), dtype=np.float64) / 255
    err = np.asarray(Image.open(images + "/error_0.png").convert("RGB")).astype(int)
    # error_0.png: edge-excluded and background pixels are grey, compared ones black or tinted.
    grey = (err[..., 0] == err[..., 1]) & (err[..., 1] == err[..., 2]) & (err[..., 0] > 0)
    pen = ~grey & (ref > 0.02) & (ref < 0.98)
    b, r = ours[pen], ref[pen]
    k = np.clip((b * 20).astype(int), 0, 19)
    mean = np.array([r[k == i].mean() if (k == i).any() else 0.0 for i in range(20)])
    print("penumbra pixels %d, penumbra RMSE %.4f" % (pen.sum(), np.sqrt(np.mean((b - r) ** 2))))
    print("reference mean per output bin of 0.05:", " ".join("%.2f" % m for m in mean))
    print("RMSE with each output replaced by its bin's mean: %.4f" % np.sqrt(np.mean((mean[k] - r) ** 2)))


def leaks(dump, images):
    ours = np.asarray(Image.open(dump + "/visibility_0.png").convert("L"), dtype=np.float64) / 255
    ref = np.asarray(Image.open(images + "/reference_0.png").convert("L"), dtype=np.float64) / 255
    err = np.asarray(Image.open(images + "/error_0.png").convert("RGB")).astype(int)
    grey = (err[..., 0] == err[..., 1]) & (err[..., 1] == err[..., 2]) & (err[..., 0] > 0)
    leak = ~grey & (ref < 0.02) & (ours > 0.2)
    lit = ref > 0.5
    ys, xs = np.nonzero(leak)
    distance = {}
    for y, x in zip(ys, xs):
        r = next((r for r in range(1, 8) if lit[max(0, y - r):y + r + 1, max(0, x - r):x + r + 1].any()), None)
        distance[r] = distance.get(r, 0) + 1
    print("%d leak pixels" % len(ys))
    print("Chebyshev distance to the nearest lit pixel (None: beyond 7):",
          ", ".join("%s: %d" % (k, v) for k, v in sorted(distance.items(), key=lambda kv: (kv[0] is None, kv[0] or 0))))
    print("their values in bins of 0.1 from 0.2:", np.histogram(ours[leak], bins=8, range=(0.2, 1.0))[0])


if __name__ == "__main__":
    if len(sys.argv) >= 4 and sys.argv[1] == "edge-fit":
        edge_fit(sys.argv[2], float(sys.argv[3]), *(f(a) for f, a in zip((int, float), sys.argv[4:6])))
    elif len(sys.argv) == 3 and sys.argv[1] == "own-sample":
        own_sample(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "calibration":
        calibration(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 4 and sys.argv[1] == "leaks":
        leaks(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)
