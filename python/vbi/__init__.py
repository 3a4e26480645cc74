"""vbi: finite-element dynamics of railway vehicle-track-bridge systems, from Python.

A thin layer over the same Rust code as the ``vbi`` command line: a :class:`Deck` is
the text of a TOML deck (from a file, a string or a dict); :meth:`Deck.check` is
``vbi check``, :meth:`Deck.run` is ``vbi run`` and :meth:`Deck.matrices` is
``vbi export``. Units are SI (N, m, kg, s), frequencies in rad/s and Hz, as in the
decks (docs/deck.md)::

    import vbi
    deck = vbi.Deck.from_file("examples/decks/ch2_case1.toml")
    results = deck.run()
    results.summary["analyses"]["K1e5"]["freq_hz"]

A parametric study is a loop over dicts::

    base = tomllib.load(open("examples/decks/ch7_v100.toml", "rb"))
    for k in (1e7, 1e8):
        base["layer"][0]["k"] = k
        vbi.Deck.from_dict(base).run(out=f"out/k{k:g}")
"""

from __future__ import annotations

import json
import os
import tempfile
import warnings
from pathlib import Path
from typing import Any, Dict, List, Optional, Union

import numpy as np

from . import _vbi
from .errors import (BY_STATUS, DeckError, DivergedError, EigenError, ImplausibleError,
                     ModelError, NotConvergedError, OutputError, VbiError, VbiWarning)
from .tables import Table, float_text, have_pandas, read_csv, to_csv

__version__: str = _vbi.__version__

__all__ = [
    "Deck", "Results", "Modes", "Matrices", "read_csv", "to_csv", "float_text",
    "VbiError", "DeckError", "ModelError", "OutputError", "DivergedError",
    "NotConvergedError", "EigenError", "ImplausibleError", "VbiWarning", "__version__",
]

PathLike = Union[str, os.PathLike]


class Deck:
    """A vbi deck: its TOML text and the file name that messages and relative paths in
    it (measured data, axle lists) refer to. Nothing is validated until
    :meth:`check`, :meth:`run` or :meth:`matrices`."""

    def __init__(self, text: str, path: Optional[PathLike] = None) -> None:
        #: The deck's TOML text.
        self.text = text
        #: The deck's file; relative paths in the deck are read from its folder
        #: (the working folder when the deck has no file).
        self.path = str(path) if path is not None else "<deck>"

    @classmethod
    def from_file(cls, path: PathLike) -> "Deck":
        """The deck in the TOML file ``path``."""
        return cls(Path(path).read_text(encoding="utf-8"), path)

    @classmethod
    def from_toml(cls, text: str, path: Optional[PathLike] = None) -> "Deck":
        """A deck from TOML text; ``path`` (optional) names it and is where relative
        paths in it are read from."""
        return cls(text, path)

    @classmethod
    def from_dict(cls, d: Dict[str, Any], path: Optional[PathLike] = None) -> "Deck":
        """A deck from Python data shaped as the TOML deck (``tomllib.load`` gives one):
        tables are dicts, arrays of tables lists of dicts. ``None`` is refused (leave
        the key out for its default). ``path`` (optional) is where relative paths in it
        are read from; the lines in error messages are those of the TOML made from the
        dict (``deck.text``)."""
        try:
            text = _vbi.toml_from_json(json.dumps(d, allow_nan=True))
        except ValueError as e:
            key, message = e.args if len(e.args) == 2 else ("", str(e))
            shown = key or "(top level)"
            raise DeckError(f"{path or '<dict>'}: key `{shown}`: {message}",
                            [{"key": shown, "line": None, "column": None,
                              "message": message}]) from None
        # messages give lines of the TOML made from the dict (``deck.text``), not of a file
        return cls(text, f"{path} (from a dict)" if path is not None else "<dict>")

    def check(self) -> None:
        """Validates the deck as ``vbi check`` does; raises :class:`DeckError` with
        every problem located (key path, line, column, message)."""
        found = _vbi.check(self.text, self.path)
        if found is not None:
            message, issues = found
            raise DeckError(message, [
                {"key": k, "line": line, "column": col, "message": m}
                for (k, line, col, m) in issues
            ])

    def run(self, out: Optional[PathLike] = None, threads: Optional[int] = None,
            progress: Optional[bool] = None, strict: bool = False) -> "Results":
        """Runs every analysis of the deck as ``vbi run`` does, into the folder ``out``
        (created; a new temporary folder when ``None``), and returns its
        :class:`Results`.

        ``threads``: the number of threads (default: all cores). ``progress``: show
        the progress bars on the terminal's stderr (default: no). ``strict``:
        plausibility warnings are errors (``vbi run --strict``).

        The GIL is released while it runs. Ctrl-C stops it at the end of the current
        time step, its outputs written, and raises ``KeyboardInterrupt``. A failed
        analysis raises the :mod:`vbi.errors` class of its failure, with the CLI's
        message and ``.results``; plausibility warnings are issued as
        :class:`VbiWarning` and listed in ``Results.warnings``.
        """
        self.check()
        if threads is not None and threads < 1:
            raise ValueError(f"threads: expected at least 1, found {threads}")
        folder = Path(out) if out is not None else Path(tempfile.mkdtemp(prefix="vbi-"))
        code, summary, tables, notes, warned, errors = _vbi.run(
            self.text, self.path, str(folder), threads=threads, progress=bool(progress),
            strict=strict)
        results = Results(folder, json.loads(summary), warned, errors, "".join(tables), notes)
        for w in warned:
            warnings.warn(w, VbiWarning, stacklevel=2)
        if code != 0:
            cls = BY_STATUS.get(code, VbiError)
            message = "\n".join(errors) or f"vbi run failed with exit status {code}"
            if cls is DeckError:
                raise DeckError(message, [])
            raise cls(message, results)
        return results

    def matrices(self, analysis: Optional[str] = None) -> "Matrices":
        """The model's stiffness K, mass M and element damping C on its free DOFs
        (scipy.sparse CSC; as ``vbi export`` writes them) and the DOF table, for the
        model as analysis ``analysis`` sees it (its layer overrides) or as defined."""
        self.check()
        try:
            n, k, m, c, dofs = _vbi.matrices(self.text, self.path, analysis)
        except ValueError as e:
            raise ModelError(str(e)) from None
        return Matrices(n, (k, m, c), dofs)


class Matrices:
    """K, M and C of a model (scipy.sparse CSC, N/m, kg, N·s/m and their rotational
    counterparts) on its free DOFs, and ``dofs``: the table of those DOFs in the
    matrices' order (eq 1-based, node, dof, beam, x_m, y_m, z_m), as dofs.csv."""

    def __init__(self, n: int, kmc: tuple, dofs: str) -> None:
        try:
            import scipy.sparse as sp
        except ImportError:  # pragma: no cover
            raise ImportError("Deck.matrices needs scipy (pip install scipy)") from None

        def csc(arrays: tuple) -> "sp.csc_matrix":
            ptr, idx, val = (np.frombuffer(a, dtype=t) for a, t in
                             zip(arrays, ("<i8", "<i8", "<f8")))
            return sp.csc_matrix((val.copy(), idx.copy(), ptr.copy()), shape=(n, n))

        #: Stiffness (N/m, N/rad, N·m/rad).
        self.K = csc(kmc[0])
        #: Mass (kg, kg·m²).
        self.M = csc(kmc[1])
        #: Element damping, without Rayleigh damping (N·s/m).
        self.C = csc(kmc[2])
        #: The DOFs in the matrices' order.
        self.dofs: Table = _read_text_csv(dofs)

    def __iter__(self):
        return iter((self.K, self.M, self.C, self.dofs))


def _read_text_csv(text: str) -> Table:
    """A CSV text as a table (via a temporary file, read as vbi's files are)."""
    with tempfile.TemporaryDirectory(prefix="vbi-") as d:
        p = Path(d) / "table.csv"
        p.write_text(text)
        return read_csv(p)


class Modes:
    """The modes of a modal analysis: ``omega_rad_s`` and ``freq_hz`` (numpy arrays,
    ascending) and ``shapes``, the mode-shape table (mass-normalised, m/sqrt(kg))."""

    def __init__(self, entry: Dict[str, Any], folder: Path) -> None:
        self.omega_rad_s = np.asarray(entry.get("omega_rad_s", []), dtype=float)
        self.freq_hz = np.asarray(entry.get("freq_hz", []), dtype=float)
        shapes = entry.get("mode_shapes_csv")
        self.shapes: Optional[Table] = read_csv(folder / shapes) if shapes else None

    def __repr__(self) -> str:
        return f"Modes({len(self.freq_hz)} modes, {self.freq_hz[:3]} Hz ...)"


class Results:
    """What a run left in its output folder: ``summary`` (summary.json as a dict),
    ``warnings`` and ``errors`` (the CLI's lines), ``tables`` (what ``vbi run`` prints),
    :meth:`history`, :meth:`sweep` and :attr:`modes`."""

    def __init__(self, folder: Path, summary: Dict[str, Any], warnings: List[str],
                 errors: List[str], tables: str, notes: Optional[List[str]] = None) -> None:
        #: The output folder.
        self.folder = Path(folder)
        #: summary.json.
        self.summary: Dict[str, Any] = summary or {}
        #: Plausibility warnings, as ``vbi run`` prints them.
        self.warnings = list(warnings)
        #: Errors of failed analyses, as ``vbi run`` prints them.
        self.errors = list(errors)
        #: The result tables ``vbi run`` prints.
        self.tables = tables
        #: What ``vbi run --verbose`` tells: the deck, then per analysis its model size,
        #: steps or modes or speeds, warnings and wall time.
        self.notes = list(notes or [])

    @property
    def analyses(self) -> Dict[str, Any]:
        """The summary entries of the analyses, by name."""
        return self.summary.get("analyses", {})

    def history(self, name: str) -> Table:
        """The time history of transient analysis ``name`` (``NAME_history.csv``; or
        any CSV of the folder by file name): a DataFrame where pandas is installed,
        else a dict of numpy arrays; every value exactly as written."""
        for file in (f"{name}_history.csv", f"{name}.csv", name):
            if (self.folder / file).is_file():
                return read_csv(self.folder / file)
        found = sorted(p.name for p in self.folder.glob("*_history.csv"))
        raise KeyError(f"no history {name!r} in {self.folder}; histories: {found}")

    def sweep(self, name: str) -> Table:
        """The peaks of speed sweep ``name`` at every speed (its ``envelope_csv``: speed
        in km/h and m/s, and per point the largest |uz|, |az|, filtered |az| and DAF)."""
        entry = self.analyses.get(name)
        if not isinstance(entry, dict) or "envelope_csv" not in entry:
            sweeps = [n for n, e in self.analyses.items()
                      if isinstance(e, dict) and "envelope_csv" in e]
            raise KeyError(f"no speed sweep {name!r}; sweeps: {sweeps}")
        return read_csv(self.folder / entry["envelope_csv"])

    @property
    def modes(self) -> Dict[str, Modes]:
        """The modes of every modal analysis, by analysis name."""
        return {
            name: Modes(entry, self.folder)
            for name, entry in self.analyses.items()
            if isinstance(entry, dict) and "omega_rad_s" in entry
        }

    def __repr__(self) -> str:
        return f"Results({str(self.folder)!r}, analyses={list(self.analyses)})"
