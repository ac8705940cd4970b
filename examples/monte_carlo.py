"""Monte Carlo: a histogram of the late error over a campaign around the default scenario
(random initial positions and headings, surge mass and damping, surge wave).

    scripts/python examples/monte_carlo.py OUT_DIR [--quick]

Writes OUT_DIR/monte_carlo.png (and the campaign's files in OUT_DIR/campaign).
--quick: 6 samples over 20 s instead of 60 over 200 s.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import auvform  # noqa: E402

CAMPAIGN = """campaign:
  name: monte_carlo_example
  scenario: builtin
  samples: {samples}
  seed: 2026
  t_final: {t_final}
  analyses: [simulate]
  vary:
    - field: initial.x
      distribution: {{uniform: [-2, 2]}}
    - field: initial.y
      distribution: {{uniform: [-2, 2]}}
    - field: initial.psi
      distribution: {{normal: [0, 0.2]}}
    - field: params.m11
      distribution: {{uniform: [0.9, 1.1]}}
    - field: params.d11
      distribution: {{uniform: [0.9, 1.1]}}
    - field: disturbance.u.amplitude
      shared: true
      distribution: {{uniform: [0.5, 1.0]}}
"""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir")
    parser.add_argument("--quick", action="store_true", help="6 samples over 20 s")
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    samples, t_final = (6, 20) if args.quick else (60, 200)
    path = os.path.join(args.out_dir, "monte_carlo_campaign.yaml")
    with open(path, "w") as f:
        f.write(CAMPAIGN.format(samples=samples, t_final=t_final))
    r = auvform.campaign(path, out_dir=os.path.join(args.out_dir, "campaign"))
    late = r.late_errors[np.isfinite(r.late_errors)]
    print(f"{r.ok} of {len(r.late_errors)} samples ok; late error median {np.median(late):.4f} m, "
          f"max {late.max():.4f} m ({r.wall_seconds:.1f} s)")
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.hist(late, bins=max(5, len(late) // 4), edgecolor="black")
    ax.set_xlabel(f"late error max ||e||, t >= {t_final / 2:g} s [m]")
    ax.set_ylabel("samples")
    ax.set_title(f"Monte Carlo around paper_default: {len(late)} samples")
    fig.tight_layout()
    png = os.path.join(args.out_dir, "monte_carlo.png")
    fig.savefig(png, dpi=100)
    print("wrote", png)


if __name__ == "__main__":
    main()
