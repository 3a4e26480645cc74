"""Shared helpers of the Python package's tests: the repository, its example decks and
the `vbi` binary of the same workspace (built by `cargo test --release`, which runs
first in README's test command; built here when missing)."""

import os
import subprocess
import sys
try:
    import tomllib  # Python ≥ 3.11
except ImportError:  # pragma: no cover
    import tomli as tomllib
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
DECKS = REPO / "examples" / "decks"


def vbi_binary() -> Path:
    """target/release/vbi, built when missing."""
    binary = REPO / "target" / "release" / "vbi"
    if not binary.is_file():
        subprocess.run(["cargo", "build", "--release", "--bin", "vbi"], cwd=REPO, check=True)
    return binary


def cli(*args, check=True):
    """Runs `vbi ARGS`; the completed process (stdout and stderr as text)."""
    p = subprocess.run([str(vbi_binary()), *map(str, args)], capture_output=True, text=True,
                       cwd=REPO)
    if check and p.returncode != 0:
        raise AssertionError(f"vbi {' '.join(map(str, args))}: {p.returncode}\n{p.stderr}")
    return p


def deck_dict(name):
    """The example deck `name` as Python data (tomllib)."""
    with open(DECKS / name, "rb") as f:
        return tomllib.load(f)


@pytest.fixture
def fryba():
    """The moving-force deck of Frýba's §1.3, with one analysis (v50)."""
    d = deck_dict("moving_force_fryba.toml")
    d["analysis"] = [a for a in d["analysis"] if a["name"] == "v50"]
    return d
