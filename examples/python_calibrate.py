#!/usr/bin/env python3
"""Simulate the paper's cell, calibrate it with three methods, look at it.

Simulates the PUMA 560 experiment (Gaussian noise on A and B, 15 stations),
calibrates it with kronecker, shah and ml, and draws four panels:
  top:    the residual of every station per method, rotation (degrees) and
          translation (mm);
  bottom: each method's error against the truth, next to ml's own expected
          error (its uncertainty) and the Cramer-Rao bound, rotation of X
          and Z (degrees) and translation of X and Z (mm).
Writes python_example.png in the current folder, or the path given.

    PYTHONPATH=build/python /usr/bin/python3 examples/python_calibrate.py [out.png]

(The README's picture is docs/python_example.png: pass that path to redraw it.)
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import axzb  # noqa: E402

METHODS = ["kronecker", "shah", "ml"]
DEFAULT_OUTPUT = "python_example.png"


def rotation_error_deg(R, R_true):
    c = (np.trace(R_true.T @ R) - 1) / 2
    return np.degrees(np.arccos(np.clip(c, -1, 1)))


def errors(r, sim):
    """(rotation errors of X and Z in degrees, translation errors of X and Z in mm)."""
    rotation = [rotation_error_deg(r.X[:3, :3], sim.X_true[:3, :3]),
                rotation_error_deg(r.Z[:3, :3], sim.Z_true[:3, :3])]
    translation = [np.linalg.norm(r.X[:3, 3] - sim.X_true[:3, 3]),
                   np.linalg.norm(r.Z[:3, 3] - sim.Z_true[:3, 3])]
    return rotation, translation


def draw(sim, results, bound):
    """The figure: residuals per station (top), errors of X and Z (bottom)."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.4))
    n = len(sim.A)
    width = 0.8 / len(METHODS)
    for k, (m, r) in enumerate(results.items()):
        x = np.arange(n) + (k - 1) * width
        axes[0, 0].bar(x, r.residuals["rotation_deg"], width, label=m)
        axes[0, 1].bar(x, r.residuals["translation"], width, label=m)
    axes[0, 0].set(title="residual per station: rotation", xlabel="station", ylabel="rotation (deg)")
    axes[0, 1].set(title="residual per station: translation", xlabel="station", ylabel="translation (mm)")
    axes[0, 0].legend(fontsize=8)
    for ax in axes[0]:
        ax.set_xticks(range(0, n, 2))

    u = results["ml"].uncertainty
    expected = ([u.x_rotation_deg, u.z_rotation_deg], [u.x_translation, u.z_translation])
    bounds = ([bound.x_rotation_deg, bound.z_rotation_deg], [bound.x_translation, bound.z_translation])
    pos = np.arange(2)
    for part, (ax, unit) in enumerate(((axes[1, 0], "deg"), (axes[1, 1], "mm"))):
        for k, (m, r) in enumerate(results.items()):
            ax.bar(pos + (k - 1.5) * 0.2, errors(r, sim)[part], 0.2, label="%s: error vs truth" % m)
        ax.bar(pos + 1.5 * 0.2, expected[part], 0.2, color="none", edgecolor="k", hatch="//",
               label="ml: expected RMS error")
        ax.plot(pos + 1.5 * 0.2, bounds[part], "r_", markersize=14, mew=2, label="Cramer-Rao bound")
        ax.set_xticks(pos, ["X", "Z"])
        name = "rotation" if part == 0 else "translation"
        ax.set(title="error of X and Z: %s" % name, ylabel="%s (%s)" % (name, unit))
    axes[1, 1].legend(fontsize=7)
    fig.tight_layout()
    return fig


def main(argv):
    out = pathlib.Path(argv[1]) if len(argv) > 1 else pathlib.Path.cwd() / DEFAULT_OUTPUT
    sim = axzb.simulate(case=4, stations=15, seed=2, noise="gaussian")
    results = {m: axzb.calibrate(sim.A, sim.B, method=m, noise=sim.noise) for m in METHODS}
    for r in results.values():
        print(r)
    clean = axzb.simulate(case=1, stations=15, seed=2)  # the same stations without noise
    bound = axzb.cramer_rao_bound(clean.A, clean.B, sim.X_true, sim.Z_true, sim.noise)
    fig = draw(sim, results, bound)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=72)
    print("wrote", out)


if __name__ == "__main__":
    main(sys.argv)
