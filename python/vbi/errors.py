"""The exceptions of vbi: one class per failure class of the command line.

Each carries the message the CLI prints; a run's exception also carries the
:class:`vbi.Results` of what ran (``exc.results``), whose files stay valid.

=====================  ===========  ==========================================
exception              CLI status   meaning
=====================  ===========  ==========================================
:class:`DeckError`     2            invalid deck (file, line, key, expectation)
:class:`ModelError`    3            the model cannot be solved as asked
:class:`OutputError`   4            output could not be written
:class:`DivergedError` 6            the solution diverged (not finite)
:class:`NotConvergedError` 7        Newton or contact iterations did not converge
:class:`EigenError`    8            the eigen solver did not converge
:class:`ImplausibleError` 9         ``strict=True``: implausible results
``KeyboardInterrupt``  130          stopped by Ctrl-C (outputs kept valid)
=====================  ===========  ==========================================
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional


class VbiError(RuntimeError):
    """Base class of vbi's errors; ``str(e)`` is the CLI's message."""

    #: The exit status of ``vbi run`` for this failure class.
    status = 1

    def __init__(self, message: str, results: Optional[Any] = None) -> None:
        super().__init__(message)
        #: The results of the run that failed (``None`` where nothing ran).
        self.results = results


class DeckError(VbiError, ValueError):
    """An invalid deck, with every problem located as ``vbi check`` prints it.

    ``issues`` is a list of dicts ``{"key": "beam[0].length", "line": 12,
    "column": 10, "message": "..."}`` (line and column 1-based, ``None`` when
    not known).
    """

    status = 2

    def __init__(self, message: str, issues: List[Dict[str, Any]]) -> None:
        super().__init__(message)
        #: The problems, in the order found.
        self.issues = issues


class ModelError(VbiError):
    """The model cannot be solved as asked (singular structure, mechanism, failed study)."""

    status = 3


class OutputError(VbiError, OSError):
    """An output file could not be written."""

    status = 4


class DivergedError(VbiError):
    """The solution diverged: a state that is not finite, named by step and time."""

    status = 6


class NotConvergedError(VbiError):
    """Newton or contact iterations did not converge."""

    status = 7


class EigenError(VbiError):
    """The eigen solver did not converge."""

    status = 8


class ImplausibleError(VbiError):
    """``strict=True``: an analysis gave results the plausibility checks flag."""

    status = 9


class VbiWarning(UserWarning):
    """A plausibility warning of a run (docs/diagnostics.md)."""


#: The exception class of each exit status.
BY_STATUS = {
    cls.status: cls
    for cls in (DeckError, ModelError, OutputError, DivergedError, NotConvergedError,
                EigenError, ImplausibleError)
}
