"""Ablation: the fleet's formation error with the full law, without the NN term, and
without the NN and the robust term.

    scripts/python examples/ablation.py OUT_DIR [--quick]

Writes OUT_DIR/ablation.png. --quick: 40 s runs instead of 400 s.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import auvform  # noqa: E402

VARIANTS = [("full law", {}),
            ("NN off", {"defaults.control.nn": False}),
            ("NN and robust off", {"defaults.control.nn": False, "defaults.control.robust": False})]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir")
    parser.add_argument("--quick", action="store_true", help="40 s runs")
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    base = auvform.Scenario.default()
    if args.quick:
        base.update({"integrator.t_final": 40, "adversary.start": 20, "adversary.horizon": 40})  # the search window fits the run
    fig, ax = plt.subplots(figsize=(7, 4))
    for label, values in VARIANTS:
        r = auvform.simulate(base.with_values(values))
        fleet_error = np.linalg.norm(r.errors, axis=2).max(axis=1)  # max over vehicles of ||e_i|| [m]
        ax.semilogy(r.time, fleet_error, label=f"{label} (late {r.late_error:.3g} m)")
        print(f"{label}: late error {r.late_error:.4f} m")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("max over vehicles ||e_i|| [m]")
    ax.set_title(f"{base.name}: ablation of the control law")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    path = os.path.join(args.out_dir, "ablation.png")
    fig.savefig(path, dpi=100)
    print("wrote", path)


if __name__ == "__main__":
    main()
