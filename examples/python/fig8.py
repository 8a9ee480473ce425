"""The paper's Fig. 8 (time-based tracking error, estimated and true, headland turns shaded) for
three closed loops on five seeds each: the paper scenario (MHE + NMPC), its fixed-parameter
ablation (nmpc.fixed_params=true: kappa = mu = 1 for the estimator and the controller) and the
Python pure pursuit of pure_pursuit.py with the MHE; the median over seeds in bold, each seed
thin. Writes a PNG and prints the mean true error of each configuration.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/fig8.py --seeds 5 --out fig8.png
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fieldtrack  # noqa: E402
import pure_pursuit  # noqa: E402,F401  (registers py_pure_pursuit)

CONFIGURATIONS = [
    ("MHE + NMPC (paper)", {}),
    ("fixed parameters (κ = μ = 1)", {"nmpc.fixed_params": True}),
    ("MHE + pure pursuit in Python", {"controller": "py_pure_pursuit"}),
]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5, help="seeds per configuration (1, 2, ...)")
    parser.add_argument("--preset", default="paper")
    parser.add_argument("--out", default="fig8.png", help="PNG to write")
    args = parser.parse_args()
    if args.seeds < 1:
        parser.error("--seeds must be at least 1")

    fig, axes = plt.subplots(len(CONFIGURATIONS), 1, figsize=(7.0, 2.2 * len(CONFIGURATIONS)),
                             sharex=True, sharey=True, constrained_layout=True)
    scored_max = 0.0
    for ax, (label, overrides) in zip(axes, CONFIGURATIONS):
        runs = [fieldtrack.run(preset=args.preset, seed=seed, set=overrides)
                for seed in range(1, args.seeds + 1)]
        t = runs[0].samples["t_s"]
        true_err = np.array([r.samples["time_error_true_m"] for r in runs])
        est_err = np.array([r.samples["time_error_est_m"] for r in runs])
        scored = runs[0].samples["segment"] != "approach"
        scored_max = max(scored_max, float(true_err[:, scored].max()), float(est_err[:, scored].max()))
        headland = runs[0].samples["segment"] == "headland"
        edges = np.flatnonzero(np.diff(np.r_[0, headland.astype(int), 0]))
        for a, b in zip(edges[::2], edges[1::2]):
            ax.axvspan(t[a], t[b - 1], color="0.9", lw=0)
        for e in true_err:
            ax.plot(t, e, color="tab:blue", lw=0.4, alpha=0.5)
        ax.plot(t, np.median(true_err, axis=0), color="tab:blue", lw=1.4, label="true")
        ax.plot(t, np.median(est_err, axis=0), color="tab:orange", lw=1.0, ls="--", label="estimated")
        means = [r.summary["tracking"]["time_error_true_m"]["all"]["mean"] for r in runs]
        ax.set_title("%s: mean true error %.3f m (median over %d seeds)"
                     % (label, float(np.median(means)), len(runs)), fontsize=9)
        ax.set_ylabel("error [m]")
        print("%s: mean true error per seed %s m" % (label, " ".join("%.4f" % m for m in means)))
    # The scored window sets the scale; the approach from the start offset runs off the top.
    axes[0].set_ylim(0.0, 1.1 * scored_max)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time [s] (headland turns shaded)")
    fig.savefig(args.out, dpi=150)
    print("wrote %s" % args.out)


if __name__ == "__main__":
    main()
