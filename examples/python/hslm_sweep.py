"""The EN 1991-2 HSLM check of a 32 m girder (hslm_32m.toml) from Python: the ten HSLM-A
trains swept over 150–420 km/h in parallel, the peaks of every speed read into one
pandas DataFrame (train, speed, midspan deflection, acceleration, DAF) and the worst
case per train printed, with the EN 1990 A2 deck-acceleration verdict of summary.json.

    python3 examples/python/hslm_sweep.py --out out/hslm            # the whole check
    python3 examples/python/hslm_sweep.py --out out/hslm --quick    # 2 trains, 30 km/h steps
"""

import argparse
try:
    import tomllib  # Python ≥ 3.11
except ImportError:  # pragma: no cover
    import tomli as tomllib
from pathlib import Path

import pandas as pd

import vbi

DECK = Path(__file__).resolve().parents[1] / "decks" / "hslm_32m.toml"


def sweep(out: Path, quick: bool = False, threads=None) -> pd.DataFrame:
    """Every speed of every train of the deck: one row each."""
    with open(DECK, "rb") as f:
        deck = tomllib.load(f)
    deck.pop("output", None)  # no plots: the table is the result here
    if quick:
        # two trains in 30 km/h steps (not the EN check: the line speed's 1.2 x is kept)
        deck["analysis"] = [a for a in deck["analysis"] if a["name"] in ("A1", "A10")]
        for a in deck["analysis"]:
            a["speeds_kmh"] = [150, 420, 30]
    r = vbi.Deck.from_dict(deck, path=DECK).run(out=out, threads=threads)
    frames = []
    for name, entry in r.analyses.items():
        table = r.sweep(name)
        table.insert(0, "train", name)
        table["acceleration_pass"] = entry["points"]["midspan"]["checks"]["acceleration_pass"]
        frames.append(table)
    return pd.concat(frames, ignore_index=True)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=Path("out/hslm"))
    p.add_argument("--quick", action="store_true", help="2 trains, 30 km/h steps")
    args = p.parse_args()
    table = sweep(args.out, args.quick)
    table.to_csv(args.out / "hslm_speeds.csv", index=False)
    worst = table.loc[table.groupby("train")["midspan_az_filtered_abs_max_m_s2"].idxmax()]
    print(worst[["train", "speed_kmh", "midspan_uz_abs_max_m", "midspan_az_filtered_abs_max_m_s2",
                 "midspan_daf", "acceleration_pass"]].to_string(index=False))
    print(f"{len(table)} cases; all speeds in {args.out / 'hslm_speeds.csv'}")


if __name__ == "__main__":
    main()
