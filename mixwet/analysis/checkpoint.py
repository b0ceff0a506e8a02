"""Checkpoint store of a long run: every solved point is written, as it completes, to a SQLite
file, so that an interrupted run resumes where it stopped and a finished one is never redone.

Why SQLite (the standard library's :mod:`sqlite3`) and how it stays whole:

* One transaction per point. A commit is atomic: a process killed at any instant (SIGINT,
  SIGTERM or SIGKILL) leaves the store at its last committed point, never with half a row.
  An append-only text file (CSV, JSON lines) would need its own repair of a torn last line;
  an append-only Parquet dataset needs one file per point (10^4 small files) or a writer that
  must be closed before anything is readable.
* WAL journal (``journal_mode=WAL``): a commit appends to ``<store>-wal`` instead of rewriting
  the database, and the next open replays it. Keep the ``-wal`` file next to the store while
  a run is stopped; it is folded in and removed when a run closes the store normally.
* ``synchronous=NORMAL``: in WAL mode a committed point survives the death of the process
  (it is in the operating system's cache); an operating-system crash or power cut can lose
  the last commits but cannot corrupt the file.
* Lossless: a row is stored as JSON text; Python writes floats in their shortest
  round-trip form, so every float comes back bit for bit (NaN and inf as ``NaN`` and
  ``Infinity``). Rows are dicts of ``float``, ``int``, ``bool``, ``str`` and ``None``.

Keys. The *run key* hashes the kind of run, everything that determines its points (inputs,
tier, tol, models) and the mixwet version; a store opened with another run key is replaced
and the run says so (a :class:`~mixwet.errors.MixwetWarning`). Each point has its own
*point key* (the same, for that point alone), checked when the store is read back.

Layering: the analysis layer (sweeps, deviations) owns the ``checkpoint=`` argument, and
io and cli sit above analysis, so the store lives here and imports only the standard
library and :mod:`mixwet.errors` (pandas when a table is built).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import sqlite3
import tempfile
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from .._validate import output_path
from ..errors import InputError, MixwetWarning

__all__ = ["Checkpoint", "canonical", "digest", "writable_file", "atomic_write"]

FORMAT = 1  # layout of the tables; part of the run key
_MAGIC = "mixwet-checkpoint"


def canonical(value: Any) -> Any:
    """A JSON-able canonical form of an input: numbers as Python floats/ints, numpy arrays as
    lists, dataclasses (substrate objects) as their type name and fields, anything else as
    its ``repr``. Two inputs that determine the same point have the same canonical form.

    Examples
    --------
    >>> canonical({"x": (0.5, 1), "name": "glass"})
    {'name': 'glass', 'x': [0.5, 1]}
    """
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        return float(value)
    if isinstance(value, dict):
        return {str(k): canonical(v) for k, v in sorted(value.items(), key=lambda kv: str(kv[0]))}
    if isinstance(value, (list, tuple)):
        return [canonical(v) for v in value]
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        d = {f.name: canonical(getattr(value, f.name)) for f in dataclasses.fields(value)}
        return {"__type__": f"{type(value).__module__}.{type(value).__qualname__}", **d}
    tolist = getattr(value, "tolist", None)  # numpy arrays and scalars
    if callable(tolist):
        return canonical(tolist())
    return {"__repr__": repr(value)}


def digest(value: Any) -> str:
    """SHA-256 (hex) of the canonical JSON of ``value``.

    Examples
    --------
    >>> digest({"a": 1.0, "b": [1, 2]}) == digest({"b": (1, 2), "a": 1.0})
    True
    """
    text = json.dumps(canonical(value), sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


def _plain(v):
    """numpy scalars -> Python scalars, for the JSON encoder."""
    item = getattr(v, "item", None)
    if callable(item):
        return item()
    raise TypeError(f"cannot store a {type(v).__name__} in a checkpoint row")


def _encode(row: dict) -> str:
    return json.dumps(row, separators=(",", ":"), allow_nan=True, default=_plain)


def writable_file(name: str, path) -> Path:
    """Check, before any work, that the file ``path`` can be written: its folder exists or is
    created, and a probe file can be written in it and removed. Raises InputError naming
    ``name`` otherwise. Returns ``path`` as a :class:`pathlib.Path`.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = tempfile.mkdtemp()
    >>> writable_file("--out", pathlib.Path(d) / "new" / "table.csv").parent.is_dir()
    True
    """
    p = output_path(name, path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".probe", dir=p.parent)
        os.close(fd)
        os.remove(probe)
    except OSError as e:
        raise InputError(name, str(path), "a location this process can write to "
                         f"({p.parent}: {e.strerror or e})") from None
    return p


def atomic_write(path, write) -> None:
    """Write a file all at once: ``write(tmp_path)`` fills a temporary file in the same
    folder, which then replaces ``path`` (:func:`os.replace`, atomic on one filesystem). An
    interruption leaves ``path`` as it was, never half-written; the temporary file is removed
    (after SIGKILL a hidden ``.<name>.*.tmp`` may remain, never ``path`` itself)."""
    p = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    os.close(fd)
    try:
        umask = os.umask(0o022)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # the permissions of a file opened for writing, not mkstemp's 0600
        write(Path(tmp))
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp, p)
    except BaseException:
        try:
            os.remove(tmp)
        except OSError:
            pass
        raise


class Checkpoint:
    """A store of solved points (see the module docstring).

    Use :meth:`open`; then :meth:`done` for the keys already stored, :meth:`put` for every
    new point, :meth:`rows` / :meth:`frames` to read them back in grid order, :meth:`close`.

    Attributes
    ----------
    path : Path or None
        The store file (None for a temporary store, removed on close).
    status : {"new", "resumed", "replaced", "fresh"}
        What :meth:`open` found: no store, a store of this run, a store of another run
        (replaced, with a warning), or a store ignored because ``fresh=True``.
    message : str
        One line saying what happened to the store (for the CLI).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "run.sqlite"
    >>> ck = Checkpoint.open(p, "demo", {"tol": 1e-6})
    >>> ck.put(0, "k0", {"x": 0.1, "y": 1 / 3})
    >>> ck.close()
    >>> ck = Checkpoint.open(p, "demo", {"tol": 1e-6})
    >>> ck.status, ck.done(), list(ck.rows())
    ('resumed', {'k0'}, [{'x': 0.1, 'y': 0.3333333333333333}])
    >>> ck.close()
    """

    def __init__(self, conn: sqlite3.Connection, path: Path | None, run_key: str, status: str,
                 message: str, tmpdir: str | None = None):
        self._conn = conn
        self.path = path
        self.run_key = run_key
        self.status = status
        self.message = message
        self._tmpdir = tmpdir
        self.resumed = 0  # points found already solved (set by the run)

    # --- opening ---------------------------------------------------------------------------
    @classmethod
    def open(cls, path, kind: str, spec: dict, *, fresh: bool = False) -> Checkpoint:
        """Open (or create) the store of the run ``kind`` with arguments ``spec``.

        Parameters
        ----------
        path : str, path or None
            Store file; None makes a temporary store (removed on :meth:`close`).
        kind : str
            What is run (``"sweep"``, ``"deviations"``).
        spec : dict
            Everything that determines the points (canonicalised, with the mixwet version).
        fresh : bool
            Ignore (replace) an existing store of this run.
        """
        from .. import __version__

        full = {"format": FORMAT, "kind": kind, "mixwet": __version__, "spec": canonical(spec)}
        key = digest(full)
        tmpdir = None
        if path is None:
            tmpdir = tempfile.mkdtemp(prefix="mixwet-run-")
            p = Path(tmpdir) / "points.sqlite"
        else:
            p = writable_file("checkpoint", path)  # its folder exists or is made, and is writable
        status, message = "new", f"checkpoint: {p} (new)"
        if p.exists() and (p.stat().st_size == 0 or cls._read_meta(p) == {}):
            _remove_store(p)  # empty (a run killed while creating it): nothing to resume or lose
        if p.exists() and tmpdir is None:
            old = cls._read_meta(p)
            if not old:
                raise InputError("checkpoint", str(p), "a mixwet checkpoint store (this file is "
                                 "not one: move it away or choose another checkpoint path)")
            if fresh:
                status, message = "fresh", f"checkpoint: {p} ignored (--fresh); starting a fresh store"
            elif old.get("run_key") == key:
                status = "resumed"
            else:
                changed = _changed(old.get("spec_full", {}), full)
                status = "replaced"
                message = (f"checkpoint: {p} holds a run with other arguments (changed: "
                           f"{changed}); starting a fresh store")
                warnings.warn(message, MixwetWarning, stacklevel=3)
            if status != "resumed":
                _remove_store(p)
        try:
            conn = cls._connect(p)
        except sqlite3.Error as e:
            raise InputError("checkpoint", str(p), f"a writable SQLite store ({e})") from None
        try:  # tables and meta in one transaction: a store has both or is empty
            conn.execute("BEGIN IMMEDIATE")
            conn.execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
            conn.execute("CREATE TABLE IF NOT EXISTS points (idx INTEGER PRIMARY KEY, "
                         "key TEXT NOT NULL UNIQUE, ok INTEGER NOT NULL, row TEXT NOT NULL)")
            conn.execute("CREATE TABLE IF NOT EXISTS objects (key TEXT PRIMARY KEY, blob BLOB NOT NULL)")
            meta = {"magic": _MAGIC, "run_key": key, "spec_full": json.dumps(full, sort_keys=True)}
            conn.executemany("INSERT OR IGNORE INTO meta VALUES (?, ?)", meta.items())
            conn.execute("COMMIT")
        except sqlite3.DatabaseError as e:
            conn.close()
            raise InputError("checkpoint", str(p), f"a writable SQLite store ({e})") from None
        ck = cls(conn, None if tmpdir else p, key, status, message, tmpdir)
        if status == "resumed":
            ck.message = f"checkpoint: {p} (resuming: {ck.count()} points already solved)"
        return ck

    @staticmethod
    def _connect(p: Path) -> sqlite3.Connection:
        # autocommit mode: every statement is its own transaction unless BEGIN says otherwise
        conn = sqlite3.connect(p, timeout=30, isolation_level=None)
        conn.execute("PRAGMA journal_mode=WAL")
        conn.execute("PRAGMA synchronous=NORMAL")
        return conn

    @staticmethod
    def _read_meta(p: Path) -> dict | None:
        """The meta table of an existing store; ``{}`` for an SQLite file without any table;
        None if ``p`` is not a mixwet store."""
        try:
            conn = sqlite3.connect(f"file:{p}?mode=ro", uri=True, timeout=30)
        except sqlite3.Error:
            return None
        try:
            if conn.execute("SELECT COUNT(*) FROM sqlite_master").fetchone()[0] == 0:
                return {}
            meta = dict(conn.execute("SELECT key, value FROM meta").fetchall())
        except sqlite3.Error:
            return None
        finally:
            conn.close()
        if meta.get("magic") != _MAGIC:
            return None
        try:
            meta["spec_full"] = json.loads(meta.get("spec_full", "{}"))
        except ValueError:
            meta["spec_full"] = {}
        return meta

    # --- writing and reading -----------------------------------------------------------------
    def put(self, idx: int, key: str, row: dict, ok: bool = True) -> None:
        """Store the point number ``idx`` (grid order) with point key ``key``: one transaction."""
        text = _encode(row)  # one statement in autocommit mode: one atomic transaction
        self._conn.execute("INSERT OR REPLACE INTO points VALUES (?, ?, ?, ?)",
                           (int(idx), key, int(bool(ok)), text))

    def done(self) -> set[str]:
        """Point keys already stored."""
        return {k for (k,) in self._conn.execute("SELECT key FROM points")}

    def count(self, ok: bool | None = None) -> int:
        """Number of stored points (only the converged ones with ``ok=True``, the others with
        ``ok=False``)."""
        if ok is None:
            return self._conn.execute("SELECT COUNT(*) FROM points").fetchone()[0]
        return self._conn.execute("SELECT COUNT(*) FROM points WHERE ok = ?", (int(ok),)).fetchone()[0]

    def rows(self, *, ok: bool | None = None, limit: int | None = None, batch: int = 1000) -> Iterator[dict]:
        """The stored rows in grid order (index ``idx``), read ``batch`` at a time."""
        sql = "SELECT row FROM points" + ("" if ok is None else " WHERE ok = ?") + " ORDER BY idx"
        args: tuple = () if ok is None else (int(ok),)
        if limit is not None:
            sql += f" LIMIT {int(limit)}"
        cur = self._conn.execute(sql, args)
        while True:
            got = cur.fetchmany(batch)
            if not got:
                return
            for (text,) in got:
                yield json.loads(text)

    def frames(self, chunk: int = 500):
        """The table in pieces of ``chunk`` rows (pandas DataFrames, grid order).

        Every piece has the column order and dtypes that ``pandas.DataFrame(all_rows)`` would
        give the whole table (found in a first pass over the store), so the pieces written one
        after another, or concatenated, equal the table built at once.
        """
        import pandas as pd

        cols, dtypes = self._schema()
        buf: list[dict] = []
        for r in self.rows(batch=chunk):
            buf.append(r)
            if len(buf) == chunk:
                yield pd.DataFrame(buf, columns=cols).astype(dtypes)
                buf = []
        if buf or not cols:
            yield pd.DataFrame(buf, columns=cols).astype(dtypes)

    def table(self, chunk: int = 500):
        """The whole table: the :meth:`frames` concatenated."""
        import pandas as pd

        parts = list(self.frames(chunk))
        return parts[0] if len(parts) == 1 else pd.concat(parts, ignore_index=True)

    def _schema(self):
        """Column order (first appearance, as pandas orders the keys of a list of dicts) and the
        dtype pandas infers for each whole column. The inference depends only on which Python
        types occur in a column and whether a row lacks it, so one witness value per type is
        enough to find it without holding the table."""
        import pandas as pd

        cols: dict[str, dict] = {}
        n = 0
        for r in self.rows():
            n += 1
            for k, v in r.items():
                w = cols.setdefault(k, {"seen": 0})
                w["seen"] += 1
                t = _typename(v)
                if t not in w:
                    w[t] = v
        names = list(cols)
        if not names:
            return [], {}
        # witness rows: column k takes its witness values in turn, and is absent in one row
        # if some stored row lacks it
        wits = {k: [v for t, v in w.items() if t != "seen"] for k, w in cols.items()}
        missing = {k for k, w in cols.items() if w["seen"] < n}
        depth = max(len(v) for v in wits.values()) + 1
        rows = []
        for i in range(depth):
            row = {}
            for k in names:
                vals = wits[k]
                if i < len(vals):
                    row[k] = vals[i]
                elif not (k in missing and i == len(vals)):
                    row[k] = vals[0]
            rows.append(row)
        w = pd.DataFrame(rows, columns=names)
        return names, dict(w.dtypes)

    def put_object(self, key: str, obj) -> None:
        """Store a solved result object (a :class:`~mixwet.DropResult`, a footprint result, a
        failure value ...) under its task key: one transaction. Pickled, so arrays and nested
        objects come back bit for bit; read back only as mixwet, numpy and builtin types."""
        import pickle

        self._conn.execute("INSERT OR REPLACE INTO objects VALUES (?, ?)",
                           (key, sqlite3.Binary(pickle.dumps(obj, protocol=5))))

    def get_objects(self, keys) -> dict:
        """The stored objects among ``keys``: ``{key: object}``."""
        want = list(dict.fromkeys(keys))
        out = {}
        for j in range(0, len(want), 500):  # SQLite's limit on bound parameters
            part = want[j:j + 500]
            q = f"SELECT key, blob FROM objects WHERE key IN ({','.join('?' * len(part))})"
            for k, blob in self._conn.execute(q, part):
                out[k] = _loads(blob)
        return out

    def count_objects(self) -> int:
        """Number of stored objects."""
        return self._conn.execute("SELECT COUNT(*) FROM objects").fetchone()[0]

    # --- closing -------------------------------------------------------------------------------
    def close(self) -> None:
        """Close the store (a temporary one is removed)."""
        try:
            self._conn.close()
        finally:
            if self._tmpdir is not None:
                import shutil

                shutil.rmtree(self._tmpdir, ignore_errors=True)
                self._tmpdir = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


# what a stored object may be rebuilt from: mixwet's own classes (never its functions), numpy
# arrays, dtypes and scalars, and plain containers; anything else in a store (one not written
# by mixwet) is refused, not called
_SAFE = {("builtins", n) for n in ("dict", "list", "tuple", "set", "frozenset", "complex", "float",
                                   "int", "str", "bytes", "bytearray", "bool", "slice", "range",
                                   "object")}
_SAFE |= {("copyreg", "_reconstructor"), ("collections", "OrderedDict")}
_NUMPY = {"dtype", "ndarray", "scalar", "_frombuffer", "_reconstruct"}


def _loads(blob: bytes):
    import io
    import pickle

    class Restricted(pickle.Unpickler):
        def find_class(self, module, name):
            top = module.split(".")[0]
            if (module, name) in _SAFE or (top == "numpy" and name in _NUMPY):
                return super().find_class(module, name)
            if top == "mixwet" or (top == "numpy" and name.endswith("DType")):
                obj = super().find_class(module, name)
                if isinstance(obj, type):
                    return obj
            raise pickle.UnpicklingError(f"a checkpoint object may not hold {module}.{name}")

    try:
        return Restricted(io.BytesIO(blob)).load()
    except (pickle.UnpicklingError, AttributeError, ImportError, EOFError, ValueError, TypeError) as e:
        raise InputError("checkpoint", "an object in the store", "objects written by this "
                         f"version of mixwet ({e}); rerun with fresh=True (--fresh)") from None


def _typename(v) -> str:
    if isinstance(v, float) and math.isnan(v):
        return "nan"
    return type(v).__name__


def _remove_store(p: Path) -> None:
    for suffix in ("", "-wal", "-shm", "-journal"):
        try:
            os.remove(f"{p}{suffix}")
        except FileNotFoundError:
            pass


def _changed(old: dict, new: dict) -> str:
    """Which arguments differ between two run specs, for the message."""
    diff = []
    if old.get("mixwet") != new.get("mixwet"):
        diff.append(f"mixwet version {old.get('mixwet')} -> {new.get('mixwet')}")
    if old.get("format") != new.get("format"):
        diff.append("store format")
    a, b = old.get("spec", {}) or {}, new.get("spec", {}) or {}
    for k in sorted(set(a) | set(b)):
        if a.get(k) != b.get(k):
            diff.append(k)
    return ", ".join(diff) or "run kind"
