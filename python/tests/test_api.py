"""The Python API of vbi against the command line it wraps: every call of the package,
its results equal to the CLI's files (byte for byte where the files are vbi's own
notation), its failures raised as the CLI's failure classes with the CLI's messages."""

import _thread
import json
import threading
import time
import warnings

import numpy as np
import pandas as pd
import pytest
import scipy.io
import scipy.sparse
import scipy.sparse.linalg

import vbi
from conftest import DECKS, cli, deck_dict


def numbers(summary):
    """The analyses of a summary without what names the deck's file."""
    return json.dumps(summary["analyses"], sort_keys=True)


def test_the_package_imports_and_names_its_version():
    assert vbi.__version__ == cli("--version").stdout.split()[-1]


def test_file_text_and_dict_give_the_same_results(tmp_path):
    path = DECKS / "ch2_case1.toml"
    a = vbi.Deck.from_file(path).run(out=tmp_path / "file")
    b = vbi.Deck.from_toml(path.read_text(), path=path).run(out=tmp_path / "text")
    c = vbi.Deck.from_dict(deck_dict("ch2_case1.toml")).run(out=tmp_path / "dict")
    assert numbers(a.summary) == numbers(b.summary) == numbers(c.summary)
    # and the CLI's summary.json
    cli("run", path, "--out", tmp_path / "cli", "-q")
    with open(tmp_path / "cli" / "summary.json") as f:
        assert numbers(json.load(f)) == numbers(a.summary)


def test_check_raises_the_located_messages_of_vbi_check(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text((DECKS / "ch2_case1.toml").read_text().replace("\nE = 1e10", '\nE = "x"', 1))
    with pytest.raises(vbi.DeckError) as e:
        vbi.Deck.from_file(bad).check()
    p = cli("check", bad, check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == f"error: {e.value}"
    issue = e.value.issues[0]
    assert issue["key"] == "section[0].E"
    assert issue["line"] == next(n for n, line in enumerate(bad.read_text().splitlines(), 1)
                                 if 'E = "x"' in line)
    assert "expected f64" in issue["message"]
    assert isinstance(e.value, ValueError)


def test_a_dict_with_none_is_a_deck_error_at_its_key(fryba):
    fryba["analysis"][0]["dt"] = None
    with pytest.raises(vbi.DeckError) as e:
        vbi.Deck.from_dict(fryba)
    assert e.value.issues[0]["key"] == "analysis[0].dt"


def test_a_history_written_back_equals_the_cli_csv_byte_for_byte(tmp_path, fryba):
    r = vbi.Deck.from_dict(fryba, path=tmp_path / "fryba.toml").run(out=tmp_path / "py")
    frame = r.history("v50")
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == ["t_s", "mid_uz_m", "mid_vz_m_s", "mid_az_m_s2", "mid_my_Nm"]
    cli("run", DECKS / "moving_force_fryba.toml", "--out", tmp_path / "cli", "-q")
    expected = (tmp_path / "cli" / "v50_history.csv").read_bytes()
    vbi.to_csv(frame, tmp_path / "back.csv")
    assert (tmp_path / "back.csv").read_bytes() == expected
    # without pandas: a dict of numpy arrays, written back the same
    plain = vbi.read_csv(r.folder / "v50_history.csv", frame=False)
    assert isinstance(plain["t_s"], np.ndarray)
    assert vbi.to_csv(plain).encode() == expected


def test_modes_are_the_summary_s_and_the_mode_shape_file_s():
    r = vbi.Deck.from_file(DECKS / "ch2_case1.toml").run()
    modes = r.modes
    assert list(modes) == list(r.analyses)
    m = modes["K1e5"]
    np.testing.assert_array_equal(m.freq_hz, r.analyses["K1e5"]["freq_hz"])
    np.testing.assert_array_equal(m.omega_rad_s, 2 * np.pi * m.freq_hz)
    assert "uz_mode1" in m.shapes.columns


def test_warnings_are_issued_and_listed_and_strict_raises(tmp_path, fryba):
    fryba["analysis"][0]["rho_inf"] = 0.5
    deck = vbi.Deck.from_dict(fryba)
    with pytest.warns(vbi.VbiWarning, match="`rho_inf` does not apply"):
        r = deck.run(out=tmp_path / "warned")
    assert len(r.warnings) == 1 and r.warnings[0].startswith('analysis "v50": ')
    with pytest.raises(vbi.ImplausibleError) as e:
        deck.run(out=tmp_path / "strict", strict=True)
    assert "`rho_inf` does not apply" in str(e.value)
    assert e.value.results.analyses["v50"]["error"].startswith("implausible results")


def test_a_singular_model_raises_model_error_with_the_cli_message(tmp_path):
    text = (DECKS / "ch2_case1.toml").read_text()
    text = text.replace('"simply_supported"', '"free"')
    deck_file = tmp_path / "free.toml"
    deck_file.write_text(text + '\n[[load]]\ntype = "point"\nbeam = "upper"\nx = 5.0\nfz = -1.0\n'
                         '[[analysis]]\nname = "st"\ntype = "static"\n')
    with pytest.raises(vbi.ModelError) as e:
        vbi.Deck.from_file(deck_file).run(out=tmp_path / "py")
    p = cli("run", deck_file, "--out", tmp_path / "cli", "-q", check=False)
    assert p.returncode == 3
    assert str(e.value) in p.stderr
    assert "error" in e.value.results.analyses["st"]


def test_threads_change_nothing_in_the_results(fryba):
    deck = vbi.Deck.from_dict(fryba)
    assert numbers(deck.run(threads=1).summary) == numbers(deck.run(threads=2).summary)


def test_matrices_equal_the_exported_matrix_market_files(tmp_path):
    path = DECKS / "ch2_case1.toml"
    k, m, c, dofs = vbi.Deck.from_file(path).matrices()
    cli("export", path, "--out", tmp_path)
    for name, a in (("K", k), ("M", m), ("C", c)):
        assert scipy.sparse.isspmatrix_csc(a)
        b = scipy.io.mmread(tmp_path / f"{name}.mtx").tocsc()
        assert (a != b).nnz == 0, name
    pd.testing.assert_frame_equal(dofs, vbi.read_csv(tmp_path / "dofs.csv"))
    assert list(dofs.columns) == ["eq", "node", "dof", "beam", "x_m", "y_m", "z_m"]


def test_eigsh_of_the_exported_matrices_gives_the_cli_frequencies(tmp_path):
    """scipy's shift-invert Lanczos of the exported K, M against the modal analysis."""
    path = DECKS / "ch2_case1.toml"
    cli("export", path, "--out", tmp_path / "m")
    cli("run", path, "--out", tmp_path / "r", "-q")
    with open(tmp_path / "r" / "summary.json") as f:
        expected = np.array(json.load(f)["analyses"]["K1e5"]["omega_rad_s"])
    k = scipy.io.mmread(tmp_path / "m" / "K.mtx").tocsc()
    m = scipy.io.mmread(tmp_path / "m" / "M.mtx").tocsc()
    w2 = scipy.sparse.linalg.eigsh(k, k=6, M=m, sigma=0.0, which="LM",
                                   return_eigenvectors=False)
    omega = np.sqrt(np.sort(w2))
    np.testing.assert_allclose(omega, expected, rtol=1e-8, atol=0)


def long_run(fryba):
    """The v50 crossing on 400 elements at Δt = 1e-6 s: 200 000 steps, about 15 s on
    one core, every 1000th written."""
    fryba["beam"][0]["elements"] = 400
    fryba["analysis"][0].update(dt=1e-6, output_every=1000)
    return vbi.Deck.from_dict(fryba)


def test_the_gil_is_released_while_it_runs(tmp_path, fryba):
    fryba["analysis"][0]["dt"] = 2e-5
    counted = []
    running = threading.Event()

    def count():
        running.set()
        while len(counted) < 10 ** 7 and not done.is_set():
            counted.append(1)

    done = threading.Event()
    t = threading.Thread(target=count)
    t.start()
    running.wait()
    vbi.Deck.from_dict(fryba).run(out=tmp_path)
    seen = len(counted)
    done.set()
    t.join()
    assert seen > 1000, seen


def test_ctrl_c_stops_a_running_study_cleanly(tmp_path, fryba):
    deck = long_run(fryba)
    timer = threading.Timer(0.5, _thread.interrupt_main)
    timer.start()
    clock = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        deck.run(out=tmp_path)
    assert time.monotonic() - clock < 30
    with open(tmp_path / "summary.json") as f:
        summary = json.load(f)
    assert "interrupted by the user" in summary["analyses"]["v50"]["error"]
    history = vbi.read_csv(tmp_path / "v50_history.csv")
    assert 0 < len(history) < 201
    # the next run starts afresh
    fryba["analysis"][0].update(dt=1e-4, output_every=1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        vbi.Deck.from_dict(fryba).run(out=tmp_path / "after")


def test_a_divergent_run_raises_diverged_error_and_keeps_its_history(tmp_path, fryba):
    # Newmark with β = 1e-6 at Δt = 1e-3 s on 100 elements (tests/transient.rs)
    fryba["beam"][0]["elements"] = 100
    fryba["analysis"][0].update(dt=1e-3, duration=1.0, beta=1e-6)
    with pytest.raises(vbi.DivergedError) as e:
        vbi.Deck.from_dict(fryba).run(out=tmp_path)
    assert "at step" in str(e.value) and "t = " in str(e.value)
    assert e.value.status == 6
    history = e.value.results.history("v50")
    assert len(history) > 1 and np.isfinite(history["mid_uz_m"]).all()


def test_an_output_folder_that_cannot_be_made_raises_output_error(tmp_path, fryba):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(vbi.OutputError) as e:
        vbi.Deck.from_dict(fryba).run(out=blocker / "out")
    assert "cannot create the output folder" in str(e.value)
    assert isinstance(e.value, OSError)


def test_every_exit_status_has_its_exception_class():
    assert {s: c.__name__ for s, c in vbi.errors.BY_STATUS.items()} == {
        2: "DeckError", 3: "ModelError", 4: "OutputError", 6: "DivergedError",
        7: "NotConvergedError", 8: "EigenError", 9: "ImplausibleError"}
    assert all(issubclass(c, vbi.VbiError) for c in vbi.errors.BY_STATUS.values())


def test_progress_bars_change_nothing_in_the_results(fryba):
    deck = vbi.Deck.from_dict(fryba)
    assert numbers(deck.run(progress=True).summary) == numbers(deck.run().summary)


def test_results_name_their_speed_sweeps(tmp_path):
    d = deck_dict("hslm_32m.toml")
    d["analysis"] = [a for a in d["analysis"] if a["name"] == "A1"]
    d["analysis"][0]["speeds_kmh"] = [300, 320, 10]
    d["analysis"][0].pop("line_speed_kmh")
    d.pop("output")
    r = vbi.Deck.from_dict(d, path=DECKS / "hslm_32m.toml").run(out=tmp_path)
    table = r.sweep("A1")
    assert list(table["speed_kmh"]) == [300, 310, 320]
    with pytest.raises(KeyError, match="sweeps: \\['A1'\\]"):
        r.sweep("A2")
