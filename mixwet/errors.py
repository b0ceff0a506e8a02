"""The one error hierarchy of mixwet.

``MixwetError`` is the base of every error the library raises on purpose.

* :class:`InputError` (also a :class:`ValueError`): bad input. The message names the
  parameter, the value received and the valid range.
* :class:`DataError` (an :class:`InputError`): a malformed data file; names the file,
  the line and the column.
* :class:`DataFileError`: a data file that mixwet itself reads (its bundled data, or the
  folder named by ``MIXWET_DATA``) is missing or unreadable; names the file. Not an input
  error: the installation is at fault, not the user's input.
* :class:`ConvergenceError` (also a :class:`RuntimeError`): a solver did not reach its
  tolerance. It carries the state: iterations, residual and the point it stopped at.
* :class:`ClusterError` (also a :class:`RuntimeError`): the scheduler or a worker running a
  sweep was lost; what was solved before is in the run's checkpoint store.
* :class:`MixwetWarning`: the class of every warning mixwet emits.

Only the CLI turns these into exit codes and one-line messages.
"""

from __future__ import annotations

from pathlib import PurePath
from typing import Any

__all__ = [
    "MixwetError",
    "InputError",
    "DataError",
    "DataFileError",
    "ConvergenceError",
    "ClusterError",
    "MixwetWarning",
]


class MixwetError(Exception):
    """Base class of all mixwet errors."""


class InputError(MixwetError, ValueError):
    """Invalid input: names the parameter, its value and the valid range.

    Parameters
    ----------
    parameter : str
        Name of the offending parameter as the user spelled it.
    value : object
        The value received.
    valid : str
        Human-readable description of what is accepted, e.g. ``"0 < theta < 180 [deg]"``.
    detail : str, optional
        Extra context.

    Examples
    --------
    >>> e = InputError("volume", -1.0, "> 0 [m^3]")
    >>> str(e)
    'volume = -1.0 is invalid; valid: > 0 [m^3]'
    >>> isinstance(e, ValueError)
    True
    """

    def __init__(self, parameter: str, value: Any, valid: str, detail: str | None = None):
        self.parameter = parameter
        self.value = value
        self.valid = valid
        self.detail = detail
        msg = f"{parameter} = {_short(value)} is invalid; valid: {valid}"
        if detail:
            msg += f" ({detail})"
        super().__init__(msg)


class DataError(InputError):
    """A malformed data file: names the file, the line (1-based, header is line 1) and the column.

    Examples
    --------
    >>> str(DataError("m.csv", 3, "sigma_N_per_m", "abc", "a finite number"))
    "m.csv line 3, column 'sigma_N_per_m': 'abc' is invalid; valid: a finite number"
    """

    def __init__(self, path: Any, line: int | None, column: str | None, value: Any, valid: str):
        self.path = str(path)
        self.line = line
        self.column = column
        where = self.path
        if line is not None:
            where += f" line {line}"
        if column is not None:
            where += f", column {column!r}"
        MixwetError.__init__(self, f"{where}: {_short(value)!r} is invalid; valid: {valid}")
        self.parameter = column or "file"
        self.value = value
        self.valid = valid
        self.detail = None


class DataFileError(MixwetError):
    """A data file that mixwet reads (bundled, or in the folder named by ``MIXWET_DATA``) is
    missing or unreadable: names the file and the problem.

    Not an :class:`InputError`, so no caller reports it as a problem with the user's input.

    Examples
    --------
    >>> str(DataFileError("/site-packages/mixwet/_data/substrates.csv", "missing file"))
    '/site-packages/mixwet/_data/substrates.csv: missing file (a data file mixwet reads; the installation is incomplete or MIXWET_DATA names the wrong folder)'
    """

    def __init__(self, path: Any, problem: str):
        self.path = str(path)
        self.problem = problem
        super().__init__(f"{self.path}: {problem} (a data file mixwet reads; the installation is "
                         "incomplete or MIXWET_DATA names the wrong folder)")


class ConvergenceError(MixwetError, RuntimeError):
    """A solver failed to converge; carries its state.

    Parameters
    ----------
    message : str
        What failed.
    iterations : int
        Iterations taken.
    residual : float
        Last residual or error estimate.
    state : dict, optional
        The point it stopped at (scene parameters, last iterate, ...).
    """

    def __init__(self, message: str, iterations: int = 0, residual: float = float("nan"),
                 state: dict | None = None):
        self.iterations = iterations
        self.residual = residual
        self.state = dict(state or {})
        super().__init__(f"{message} (iterations={iterations}, residual={residual:.3g})")


class MixwetWarning(UserWarning):
    """Class of every warning mixwet emits."""


def _short(value: Any, n: int = 200) -> str:
    """The value as the message shows it: strings (and paths) as written, anything else as
    its ``repr``; longer than ``n`` characters it is cut in the middle, so that both the
    start and the end (for a path, the file name) survive.

    Examples
    --------
    >>> _short("/data/run1/my_measurements.csv")
    '/data/run1/my_measurements.csv'
    >>> s = _short("/" + "a" * 300 + "/my_measurements.csv", n=60)
    >>> len(s), s.startswith("/aaa"), s.endswith("/my_measurements.csv")
    (60, True, True)
    """
    if isinstance(value, str):
        s = value
    elif isinstance(value, PurePath):
        s = str(value)
    else:
        s = repr(value)
    if len(s) <= n:
        return s
    keep = n - 3
    head = keep // 2
    tail = keep - head
    return s[:head] + "..." + s[len(s) - tail:]


class ClusterError(MixwetError, RuntimeError):
    """The machinery running a sweep failed: the Dask scheduler went away or could not be
    reached, or a local worker process died. Points solved before it are in the checkpoint
    store (when the run has one); rerunning resumes from there."""
