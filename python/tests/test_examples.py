"""examples/python/ run end to end: the Chapter 7 layer-stiffness study (a loop over
dicts, a pandas table, a matplotlib figure) and an HSLM sweep read into a DataFrame."""

import json
import subprocess
import sys

import pandas as pd

from conftest import REPO

EXAMPLES = REPO / "examples" / "python"


def run_example(name, *args):
    p = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)],
                       capture_output=True, text=True, cwd=REPO)
    assert p.returncode == 0, p.stderr
    return p


def test_the_layer_stiffness_study_tabulates_and_plots_every_case(tmp_path):
    run_example("layer_stiffness_study.py", "--out", tmp_path)
    table = pd.read_csv(tmp_path / "layer_study.csv")
    assert len(table) == 6
    assert table["k_N_m2"].is_monotonic_increasing
    # each row is its run's summary
    with open(tmp_path / "k1" / "summary.json") as f:
        peaks = json.load(f)["analyses"]["passive"]["points"]
    row = table[table["k_N_m2"] == table["k_N_m2"][2]].iloc[0]
    assert row["girder_uz_max_mm"] == 1e3 * peaks["girder_mid"]["uz_abs_max_m"]
    # a softer layer lets the slab move more over the girder
    assert table["slab_uz_max_mm"].is_monotonic_decreasing
    png = (tmp_path / "layer_study.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000


def test_the_hslm_sweep_reads_every_speed_into_one_frame(tmp_path):
    p = run_example("hslm_sweep.py", "--out", tmp_path, "--quick")
    table = pd.read_csv(tmp_path / "hslm_speeds.csv")
    assert set(table["train"]) == {"A1", "A10"}
    assert len(table) == 2 * 10  # 150 … 420 km/h in 30 km/h steps
    with open(tmp_path / "summary.json") as f:
        a1 = json.load(f)["analyses"]["A1"]["points"]["midspan"]
    assert table[table["train"] == "A1"]["midspan_uz_abs_max_m"].max() == a1["uz_abs_max_m"]
    assert "A10" in p.stdout
