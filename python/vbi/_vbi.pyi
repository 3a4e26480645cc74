"""Type stubs of the extension module vbi._vbi (python/src/lib.rs)."""

from typing import List, Optional, Tuple

__version__: str

#: Key path, line, column (1-based, None when not known), message.
IssueRow = Tuple[str, Optional[int], Optional[int], str]
#: Column pointers, row indices (little-endian int64) and values (little-endian float64).
Csc = Tuple[bytes, bytes, bytes]

def check(text: str, name: str) -> Optional[Tuple[str, List[IssueRow]]]:
    """None for a valid deck; else the CLI's message and the issues."""

def toml_from_json(json: str) -> str:
    """TOML text of a deck given as JSON; ValueError((key, message)) for None values."""

def run(
    text: str,
    name: str,
    out: str,
    threads: Optional[int] = None,
    progress: bool = False,
    strict: bool = False,
    checkpoint_every: Optional[int] = None,
    restart: bool = False,
) -> Tuple[int, str, List[str], List[str], List[str], List[str]]:
    """Exit status, summary.json text, tables, notes, warnings, errors of `vbi run`."""

def matrices(text: str, name: str, analysis: Optional[str] = None) -> Tuple[int, Csc, Csc, Csc, str]:
    """Order n, K, M, C (CSC) and the DOF table (dofs.csv text) of `vbi export`."""
