"""Gain sweep: the late error of the default scenario against the gain k_p.

    scripts/python examples/gain_sweep.py OUT_DIR [--quick]

Writes OUT_DIR/gain_sweep.png. --quick: three gains over 40 s (a smoke test).
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import auvform  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir")
    parser.add_argument("--quick", action="store_true", help="three gains, 40 s runs")
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    base = auvform.Scenario.default()
    gains = [20, 40, 80] if args.quick else [10, 20, 30, 40, 60, 80, 120, 160]
    if args.quick:
        base.update({"integrator.t_final": 40, "adversary.start": 20, "adversary.horizon": 40})  # the search window fits the run
    late = []
    for kp in gains:
        sc = base.with_values({"defaults.control.kp": kp})
        late.append(auvform.simulate(sc).late_error)
        print(f"kp = {kp:5g} N: late error {late[-1]:.4f} m")
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(gains, late, "o-")
    ax.set_xlabel("k_p [N]")
    ax.set_ylabel(f"late error max ||e||, t >= {base.t_final / 2:g} s [m]")
    ax.set_title(f"{base.name}: late error against k_p")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    path = os.path.join(args.out_dir, "gain_sweep.png")
    fig.savefig(path, dpi=100)
    print("wrote", path)


if __name__ == "__main__":
    main()
