#!/usr/bin/env python3
"""Reproduces `cslens encode` and `cslens decode` from a CAE checkpoint with numpy and h5py alone,
following only README.md's description of the checkpoint (the test of that description): first by
running README.md's encoding snippet verbatim (in the directory of cae.h5, beside world.h5), then
with the generic encoder and decoder below.

    nn_numpy_encode.py cae.h5 world.h5 features.h5 frames.h5 README.md

Exits 0 when the features agree to 1e-4 and the decoded frames to one grey level."""
import os
import re
import sys

import h5py
import numpy as np


def conv(x, w, b, s, p):  # x [n, H, W, Cin], w [Cout, k, k, Cin] -> [n, Ho, Wo, Cout]
    n, H, W, _ = x.shape
    k = w.shape[1]
    Ho, Wo = (H + 2 * p - k) // s + 1, (W + 2 * p - k) // s + 1
    xp = np.pad(x, ((0, 0), (p, p), (p, p), (0, 0)))
    y = np.zeros((n, Ho, Wo, w.shape[0]))
    for i in range(k):
        for j in range(k):
            patch = xp[:, i:i + s * (Ho - 1) + 1:s, j:j + s * (Wo - 1) + 1:s, :]
            y += np.tensordot(patch, w[:, i, j, :], axes=([3], [1]))
    return y + b


def deconv(x, w, b, s, p):  # x [n, H, W, Cin], w [Cin, k, k, Cout] -> [n, Ho, Wo, Cout]
    n, H, W, _ = x.shape
    k = w.shape[1]
    full = np.zeros((n, (H - 1) * s + k, (W - 1) * s + k, w.shape[3]))
    for i in range(k):
        for j in range(k):
            full[:, i:i + s * (H - 1) + 1:s, j:j + s * (W - 1) + 1:s, :] += np.tensordot(x, w[:, i, j, :],
                                                                                         axes=([3], [0]))
    Ho, Wo = (H - 1) * s - 2 * p + k, (W - 1) * s - 2 * p + k
    return full[:, p:p + Ho, p:p + Wo, :] + b


ACT = {"relu": lambda z: np.maximum(z, 0), "tanh": np.tanh, "sigmoid": lambda z: 1 / (1 + np.exp(-z)),
       "identity": lambda z: z}


def run(cae, names, x):
    for name in names:
        g = cae[name]
        kind, act = g.attrs["kind"], g.attrs["activation"]
        w, b = g["weight"][:].astype(np.float64), g["bias"][:].astype(np.float64)
        if kind == "linear":
            x = x.reshape(x.shape[0], -1) @ w.T + b  # flatten channels last (h, w, c)
        else:
            s, p = int(g.attrs["stride"]), int(g.attrs["padding"])
            if x.ndim == 2:  # unflatten to (h, w, c), the layer's in_shape
                h, wd, c = (int(v) for v in g.attrs["in_shape"].split("x"))
                x = x.reshape(x.shape[0], h, wd, c)
            x = conv(x, w, b, s, p) if kind == "conv" else deconv(x, w, b, s, p)
        x = ACT[act](x)
    return x


def readme_snippet(readme, cae_path, feat_path):
    text = open(readme).read()
    m = re.search(r"<!-- cae-encode-begin -->\s*```python\n(.*?)```\s*<!-- cae-encode-end -->", text, re.S)
    assert m, "README.md has no cae-encode snippet"
    here = os.getcwd()
    os.chdir(os.path.dirname(os.path.abspath(cae_path)))
    scope = {}
    exec(m.group(1), scope)
    os.chdir(here)
    ours = h5py.File(feat_path, "r")["features"][0]
    err = np.abs(scope["features"] - ours).max()
    print(f"README snippet: max |numpy - cslens| = {err:.3g}")
    return err < 1e-4


def main():
    cae_path, data_path, feat_path, frames_path, readme = sys.argv[1:6]
    ok = readme_snippet(readme, cae_path, feat_path)
    cae = h5py.File(cae_path, "r")
    assert cae.attrs["format"] == "cslens-cae" and cae.attrs["format_version"] == 1
    layers = cae.attrs["layers"].split(",")
    encoder = [l for l in layers if l.startswith("encoder/")]
    decoder = [l for l in layers if l.startswith("decoder/")]
    images = h5py.File(data_path, "r")["images"][:]
    N, T, H, W, C = images.shape
    x = images.reshape(N * T, H, W, C).astype(np.float32) / np.float32(255)  # input_scale: uint8 / 255
    f = run(cae, encoder, x.astype(np.float64))
    ours = h5py.File(feat_path, "r")["features"][:].reshape(N * T, -1)
    err = np.abs(f - ours).max()
    print(f"features: max |numpy - cslens| = {err:.3g}")
    y = run(cae, decoder, ours.astype(np.float64))
    y8 = np.rint(np.clip(y, 0, 1) * 255).astype(np.int64)
    theirs = h5py.File(frames_path, "r")["images"][:].reshape(y8.shape).astype(np.int64)
    derr = np.abs(y8 - theirs).max()
    print(f"decoded frames: max |numpy - cslens| = {derr} grey levels")
    return 0 if ok and err < 1e-4 and derr <= 1 else 1


if __name__ == "__main__":
    sys.exit(main())
