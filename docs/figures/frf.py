#!/usr/bin/env python3
"""Pictures of the seed's Figs. 2-7 and 2-8 (midspan frequency response of the double beam)
from vbi's frequency-response CSVs. Until `vbi plot` exists (issue 5) this script draws them:

    for d in ch2_frf_fig2_7a ch2_frf_fig2_7b ch2_frf_fig2_8; do
        cargo run --release -- run examples/decks/$d.toml --out out/$d
    done
    python3 docs/figures/frf.py out docs/figures     # needs matplotlib

Amplitudes are for f = 10 kN at midspan of the upper beam (undamped; the curves are
sampled at 0.125 rad/s, so resonance peaks are finite). Log amplitude axis as in Fig. 2-8.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    w = [float(r["omega_rad_s"]) for r in rows]
    return w, [float(r["mid_upper_amp_m"]) for r in rows], [float(r["mid_lower_amp_m"]) for r in rows]


def main(out, dest):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, (deck, title) in zip(axes, [("ch2_frf_fig2_7a", "e₁ = e, m₁ = m"), ("ch2_frf_fig2_7b", "e₁ = 0.8e, m₁ = 0.2m")]):
        w, up, lo = read(f"{out}/{deck}/frf_frf.csv")
        ax.semilogy(w, up, label="upper beam")
        ax.semilogy(w, lo, label="lower beam", linestyle="--")
        ax.set_title(f"Fig. 2-7: {title}, K = 1e5 N/m²")
        ax.set_xlabel("excitation frequency Ω (rad/s)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    axes[0].set_ylabel("midspan amplitude |W(L/2)| (m)")
    fig.tight_layout()
    fig.savefig(f"{dest}/fig2_7.png", dpi=90)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for k in (1, 2, 3):
        w, up, lo = read(f"{out}/ch2_frf_fig2_8/K{k}e4_frf.csv")
        axes[0].semilogy(w, up, label=f"K = {k}e4 N/m²")
        axes[1].semilogy(w, lo, label=f"K = {k}e4 N/m²")
    for ax, beam in zip(axes, ["upper", "lower"]):
        ax.set_title(f"Fig. 2-8: {beam} beam, e₁ = e₂ = e, m₁ = m₂ = m")
        ax.set_xlabel("excitation frequency Ω (rad/s)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    axes[0].set_ylabel("midspan amplitude |W(L/2)| (m)")
    fig.tight_layout()
    fig.savefig(f"{dest}/fig2_8.png", dpi=90)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
