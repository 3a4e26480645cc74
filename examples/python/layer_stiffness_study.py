"""A layer-stiffness study of the seed's Chapter 7 floating-slab bridge (ch7_v100.toml):
three CRH5 trains at 100 m/s over a 32 m girder, the passive layer's stiffness k
(N/m²) swept from half to four times the seed's 1.14e7 N/m², its damping c kept.

A parametric study is a loop over dicts: the deck is read once with tomllib, each case
changes the layer and runs through the same Rust code as `vbi run`; the peaks go into a
pandas table (printed, and written as layer_study.csv) and a matplotlib figure
(layer_study.png) of the slab's and girder's midspan responses against k.

    python3 examples/python/layer_stiffness_study.py --out out/layer_study
"""

import argparse
try:
    import tomllib  # Python ≥ 3.11
except ImportError:  # pragma: no cover
    import tomli as tomllib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no window
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

import vbi  # noqa: E402

DECK = Path(__file__).resolve().parents[1] / "decks" / "ch7_v100.toml"
#: Multiples of the seed's passive layer stiffness.
FACTORS = (0.5, 0.75, 1.0, 1.5, 2.0, 4.0)


def study(out: Path, factors=FACTORS) -> pd.DataFrame:
    """One passive crossing per layer stiffness; the table of peaks."""
    with open(DECK, "rb") as f:
        base = tomllib.load(f)
    # the passive crossing alone: no controllers, no study of the full deck
    base["analysis"] = [a for a in base["analysis"] if a["name"] == "passive"]
    base.pop("study", None)
    base.pop("controller", None)
    k0 = base["layer"][0]["k"]
    rows = []
    for factor in factors:
        base["layer"][0]["k"] = k0 * factor
        r = vbi.Deck.from_dict(base, path=DECK).run(out=out / f"k{factor:g}")
        points = r.analyses["passive"]["points"]
        rows.append({
            "k_N_m2": k0 * factor,
            "slab_uz_max_mm": 1e3 * points["slab_mid"]["uz_abs_max_m"],
            "slab_az_max_m_s2": points["slab_mid"]["az_abs_max_m_s2"],
            "girder_uz_max_mm": 1e3 * points["girder_mid"]["uz_abs_max_m"],
            "girder_az_max_m_s2": points["girder_mid"]["az_abs_max_m_s2"],
            "girder_az_rms_m_s2": points["girder_mid"]["az_rms_m_s2"],
        })
    return pd.DataFrame(rows)


def figure(table: pd.DataFrame, path: Path) -> None:
    """Midspan peaks of slab and girder against the layer stiffness."""
    fig, (up, down) = plt.subplots(2, 1, sharex=True, figsize=(6, 6))
    k = table["k_N_m2"]
    up.plot(k, table["slab_uz_max_mm"], "o-", label="slab")
    up.plot(k, table["girder_uz_max_mm"], "s-", label="girder")
    up.set_ylabel("max |uz| at midspan (mm)")
    up.legend()
    down.plot(k, table["slab_az_max_m_s2"], "o-", label="slab")
    down.plot(k, table["girder_az_max_m_s2"], "s-", label="girder")
    down.set_ylabel("max |az| at midspan (m/s²)")
    down.set_xlabel("layer stiffness k (N/m²)")
    down.set_xscale("log")
    down.set_yscale("log")
    fig.suptitle("Chapter 7 bridge, 3 CRH5 trains at 100 m/s: passive layer stiffness")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=Path("out/layer_study"))
    args = p.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    table = study(args.out)
    table.to_csv(args.out / "layer_study.csv", index=False)
    figure(table, args.out / "layer_study.png")
    print(table.to_string(index=False))
    print(f"wrote {args.out / 'layer_study.csv'} and {args.out / 'layer_study.png'}")


if __name__ == "__main__":
    main()
