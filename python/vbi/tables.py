"""vbi's CSV files as tables: pandas DataFrames where pandas is installed, else dicts of
numpy arrays (one per column, floats where every value is a number, else strings).

vbi writes its time histories with every value in Rust's shortest round-trip
scientific notation (``1e-4``, ``-2.206e-3``, ``0e0``); :func:`to_csv` writes a table
back the same way, so a history read with :func:`read_csv` and written back equals the
file byte for byte.
"""

from __future__ import annotations

import csv
import math
import os
from typing import Any, Dict, Union

import numpy as np

try:  # pandas is optional
    import pandas as _pd
except ImportError:  # pragma: no cover - exercised where pandas is absent
    _pd = None

#: A table: a pandas DataFrame, or a dict of column name to numpy array.
Table = Union["_pd.DataFrame", Dict[str, np.ndarray]]


def have_pandas() -> bool:
    """Whether tables are pandas DataFrames here."""
    return _pd is not None


def read_csv(path: Union[str, os.PathLike], frame: bool = True) -> Table:
    """The CSV file ``path`` as a table, every number exactly as written.

    A DataFrame when pandas is installed and ``frame`` is true (every number parsed to
    the nearest double: ``float_precision="round_trip"`` before pandas 3), else a dict
    of numpy arrays.
    """
    if frame and _pd is not None:
        # pandas 3 parses to the nearest double by default (and deprecates the option)
        exact = {} if int(_pd.__version__.split(".")[0]) >= 3 else {
            "float_precision": "round_trip"}
        return _pd.read_csv(path, keep_default_na=False, na_values=["NaN"], **exact)
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    columns = {}
    for i, name in enumerate(header):
        cells = [r[i] if i < len(r) else "" for r in body]
        try:
            columns[name] = np.array([float(c) for c in cells], dtype=float)
        except ValueError:
            columns[name] = np.array(cells, dtype=str)
    return columns


def float_text(x: float) -> str:
    """``x`` as vbi writes it: Rust's ``{:e}``, the shortest digits that read back to
    ``x``, without a ``+`` or leading zeros in the exponent (``1e-4``, ``2.5e2``,
    ``0e0``, ``NaN``, ``inf``)."""
    x = float(x)
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return np.format_float_scientific(x, unique=True, trim="-", exp_digits=1).replace("e+", "e")


def _cell(v: Any) -> str:
    if isinstance(v, (float, np.floating)):
        return float_text(v)
    return str(v)


def to_csv(table: Table, path: Union[str, os.PathLike, None] = None) -> str:
    """Writes ``table`` (a DataFrame or a dict of arrays) as vbi writes its histories:
    a header of the column names, one line per row, floats by :func:`float_text`,
    ``\\n`` line ends. Returns the text, and writes it to ``path`` when given."""
    if _pd is not None and isinstance(table, _pd.DataFrame):
        names = [str(c) for c in table.columns]
        columns = [table[c].to_numpy() for c in table.columns]
    else:
        names = list(table)
        columns = [np.asarray(table[c]) for c in names]
    lines = [",".join(names)]
    for row in zip(*columns):
        lines.append(",".join(_cell(v) for v in row))
    text = "\n".join(lines) + "\n"
    if path is not None:
        with open(path, "w", newline="") as f:
            f.write(text)
    return text
