"""The campaign store: one SQLite file (WAL journal) in the campaign's results folder.

Every finished run is committed in its own transaction as it arrives, so a campaign killed at any moment (even
``kill -9``) loses only the runs still executing, and a rerun resumes from what is stored: the search replays
from the stored verdicts (orchestrator/campaign/search.py), so nothing stored is run again.

Schema (``SCHEMA_VERSION`` 2; a version-1 store, without repetitions, is migrated when a campaign resumes it
and read as repetition 0 by the report):

* ``meta(key, value)``: ``campaign_hash`` (sha256 of everything that decides what runs: scenario text, overrides
  of every variation, delay grid and search, stability criterion, FMU GUIDs), ``name``, ``created_at``,
  ``schema_version``, ``report`` (JSON: names, dimensions, criterion; refreshed at every run, like labels and
  theory numbers, which do not change what runs);
* ``variations(id, label, params, theory, search, resolution_s, info)``: params/theory/search/info JSON;
* ``runs(variation, delay_units, repetition, delay_s, verdict, status, reason, metrics, error, time_reached_s,
  stop_time_s, steps, wall_time_s, worker, session, finished_at)``, primary key (variation, delay_units,
  repetition): ``delay_units`` is the grid index of the searched value (a delay, or the parameter of a
  ``search:`` campaign), ``delay_s`` that value, ``repetition`` the Monte-Carlo repetition (0 .. count - 1);
* ``sessions(id, started_at, finished_at, executor, workers, runs_done, outcome)``: one row per invocation.
"""
from __future__ import annotations

import datetime as _dt
import json
import sqlite3
from pathlib import Path
from typing import Any

from orchestrator.errors import UserError

STORE_FILE = "campaign.sqlite"
SCHEMA_VERSION = 2

_SCHEMA = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE variations (id INTEGER PRIMARY KEY, label TEXT NOT NULL, params TEXT NOT NULL, theory TEXT NOT NULL,
                         search TEXT NOT NULL, resolution_s REAL NOT NULL, info TEXT NOT NULL);
CREATE TABLE runs (variation INTEGER NOT NULL REFERENCES variations(id), delay_units INTEGER NOT NULL,
                   repetition INTEGER NOT NULL DEFAULT 0,
                   delay_s REAL NOT NULL, verdict TEXT NOT NULL, status TEXT NOT NULL, reason TEXT NOT NULL,
                   metrics TEXT NOT NULL, error TEXT, time_reached_s REAL, stop_time_s REAL, steps INTEGER,
                   wall_time_s REAL NOT NULL, worker TEXT NOT NULL, session INTEGER, finished_at TEXT NOT NULL,
                   PRIMARY KEY (variation, delay_units, repetition));
CREATE TABLE sessions (id INTEGER PRIMARY KEY, started_at TEXT NOT NULL, finished_at TEXT, executor TEXT NOT NULL,
                       workers INTEGER NOT NULL, runs_done INTEGER NOT NULL DEFAULT 0, outcome TEXT);
"""


def _rollback(conn: sqlite3.Connection) -> None:
    """Roll back if a transaction is still open. SQLite rolls back by itself after some errors (a full disk), and
    a ROLLBACK then would replace the real error with 'cannot rollback - no transaction is active'."""
    if conn.in_transaction:
        try:
            conn.execute("ROLLBACK")
        except sqlite3.Error:
            pass


def disk_full(exc: BaseException) -> bool:
    """Whether an error is a full disk (or quota, or file size limit) rather than something else."""
    import errno

    if isinstance(exc, sqlite3.Error):
        return getattr(exc, "sqlite_errorcode", None) == sqlite3.SQLITE_FULL or "disk is full" in str(exc)
    return isinstance(exc, OSError) and exc.errno in (errno.ENOSPC, errno.EDQUOT, errno.EFBIG)


class StoreWriteError(UserError):
    """The store could not be written (a full disk, a read-only file system); what it holds is intact."""


def _write_error(path: Path, exc: BaseException) -> StoreWriteError:
    if disk_full(exc):
        return StoreWriteError(f"no space left on device: cannot write the campaign store {path} ({exc}). The "
                               f"runs stored so far are intact; free some space and rerun the same command to "
                               f"resume")
    return StoreWriteError(f"cannot write the campaign store {path}: {exc}. The runs stored so far are intact; "
                           f"fix the cause and rerun the same command to resume")


def _damaged(path: Path, exc: BaseException) -> UserError:
    return UserError(f"{path} is not a readable campaign store ({exc}): the file is damaged or is not a campaign "
                     f"store. Move it away (and the folder's report) to run the campaign again from the start")


def _reads(method):
    """A read of the store: a damaged file is a clear error, not a traceback."""
    import functools

    @functools.wraps(method)
    def wrapper(self, *args, **kwargs):
        try:
            return method(self, *args, **kwargs)
        except (sqlite3.DatabaseError, ValueError) as exc:  # ValueError: a damaged JSON column
            raise _damaged(self.path, exc) from None

    return wrapper


def _writes(method):
    """A write to the store: a full disk (or any other refusal) is a clear error; the transaction is undone."""
    import functools

    @functools.wraps(method)
    def wrapper(self, *args, **kwargs):
        try:
            return method(self, *args, **kwargs)
        except (sqlite3.Error, OSError) as exc:
            _rollback(self.conn)
            raise _write_error(self.path, exc) from None

    return wrapper


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="milliseconds")


def _json(value: Any) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=True)


class Store:
    def __init__(self, path: Path, conn: sqlite3.Connection):
        self.path = path
        self.conn = conn
        self.session: int | None = None

    # ------------------------------------------------------------------ opening
    @staticmethod
    def _connect(path: Path, readonly: bool = False) -> sqlite3.Connection:
        if readonly:
            conn = sqlite3.connect(f"file:{path}?mode=ro", uri=True, isolation_level=None, timeout=30)
        else:
            conn = sqlite3.connect(str(path), isolation_level=None, timeout=30)
            try:
                conn.execute("PRAGMA journal_mode=WAL")
                conn.execute("PRAGMA synchronous=FULL")
            except sqlite3.Error:
                conn.close()
                raise
        conn.execute("PRAGMA foreign_keys=ON")
        return conn

    @classmethod
    def open(cls, folder: Path, readonly: bool = False) -> "Store":
        path = Path(folder) / STORE_FILE
        if not path.is_file():
            raise UserError(f"{folder} is not a campaign results folder (no {STORE_FILE})")
        try:
            return cls(path, cls._connect(path, readonly))
        except sqlite3.DatabaseError as exc:
            raise _damaged(path, exc) from None

    @_reads
    def initialized(self) -> bool:
        row = self.conn.execute("SELECT name FROM sqlite_master WHERE type='table' AND name='meta'").fetchone()
        return row is not None and self.meta("campaign_hash") is not None

    @_writes
    def initialize(self, prepared) -> None:
        """Tables, meta and variations in one transaction: a store killed while being created has none of them."""
        c = self.conn
        c.execute("BEGIN IMMEDIATE")
        try:
            for table in ("runs", "variations", "sessions", "meta"):
                c.execute(f"DROP TABLE IF EXISTS {table}")
            for stmt in _SCHEMA.strip().split(";"):
                if stmt.strip():
                    c.execute(stmt)
            for key, value in (("campaign_hash", prepared.hash), ("name", prepared.name),
                               ("created_at", _now()), ("schema_version", str(SCHEMA_VERSION))):
                c.execute("INSERT INTO meta VALUES (?, ?)", (key, value))
            for v in prepared.variations:
                c.execute("INSERT INTO variations VALUES (?, ?, ?, ?, ?, ?, ?)",
                          (v.index, v.label, _json(v.params), _json(v.theory), _json(list(v.search.key())),
                           v.resolution, _json(v.info)))
            self._refresh(prepared)
            c.execute("COMMIT")
        except BaseException:
            _rollback(c)
            raise

    @_writes
    def refresh(self, prepared) -> None:
        """Labels, theory numbers and report settings from the current campaign file (they do not change what
        runs, so editing them does not make it a different campaign)."""
        self.conn.execute("BEGIN IMMEDIATE")
        try:
            if not self._has_repetitions():
                self._migrate_v1()
            self._refresh(prepared)
            self.conn.execute("COMMIT")
        except BaseException:
            _rollback(self.conn)
            raise

    def _has_repetitions(self) -> bool:
        return any(row[1] == "repetition" for row in self.conn.execute("PRAGMA table_info(runs)"))

    def _migrate_v1(self) -> None:
        """Version 1 -> 2 inside the caller's transaction: the runs table gains the repetition column (0 for
        every stored run, the only one a version-1 campaign had) in its primary key."""
        c = self.conn
        cols = ("variation, delay_units, delay_s, verdict, status, reason, metrics, error, time_reached_s, "
                "stop_time_s, steps, wall_time_s, worker, session, finished_at")
        c.execute("ALTER TABLE runs RENAME TO runs_v1")
        c.execute(next(stmt for stmt in _SCHEMA.split(";") if "CREATE TABLE runs" in stmt))
        c.execute(f"INSERT INTO runs ({cols}) SELECT {cols} FROM runs_v1")
        c.execute("DROP TABLE runs_v1")
        c.execute("UPDATE meta SET value = ? WHERE key = 'schema_version'", (str(SCHEMA_VERSION),))

    def _refresh(self, prepared) -> None:
        c = self.conn
        c.execute("INSERT OR REPLACE INTO meta VALUES ('report', ?)", (_json(prepared.report_meta()),))
        for v in prepared.variations:
            c.execute("UPDATE variations SET label = ?, params = ?, theory = ?, info = ? WHERE id = ?",
                      (v.label, _json(v.params), _json(v.theory), _json(v.info), v.index))

    # ------------------------------------------------------------------ reading
    @_reads
    def meta(self, key: str) -> str | None:
        try:
            row = self.conn.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        except sqlite3.OperationalError as exc:
            if "no such table" in str(exc):
                return None
            raise
        return row[0] if row else None

    @_reads
    def variations(self) -> list[dict[str, Any]]:
        out = []
        for row in self.conn.execute("SELECT id, label, params, theory, search, resolution_s, info FROM variations "
                                     "ORDER BY id"):
            out.append({"id": row[0], "label": row[1], "params": json.loads(row[2]), "theory": json.loads(row[3]),
                        "search": json.loads(row[4]), "resolution_s": row[5], "info": json.loads(row[6])})
        return out

    @_reads
    def runs(self) -> list[dict[str, Any]]:
        cols = ("variation", "delay_units", "repetition", "delay_s", "verdict", "status", "reason", "metrics",
                "error", "time_reached_s", "stop_time_s", "steps", "wall_time_s", "worker", "session", "finished_at")
        v2 = self._has_repetitions()
        names = [c if c != "repetition" or v2 else "0 AS repetition" for c in cols]  # a version-1 store
        out = []
        for row in self.conn.execute(f"SELECT {', '.join(names)} FROM runs ORDER BY variation, delay_units"
                                     + (", repetition" if v2 else "")):
            r = dict(zip(cols, row))
            r["metrics"] = json.loads(r["metrics"])
            out.append(r)
        return out

    @_reads
    def count(self) -> int:
        return self.conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0]

    # ------------------------------------------------------------------ writing
    @_writes
    def start_session(self, executor: str, workers: int) -> None:
        cur = self.conn.execute("INSERT INTO sessions (started_at, executor, workers) VALUES (?, ?, ?)",
                                (_now(), executor, workers))
        self.session = cur.lastrowid

    @_writes
    def end_session(self, outcome: str) -> None:
        if self.session is not None:
            self.conn.execute("UPDATE sessions SET finished_at = ?, outcome = ? WHERE id = ?",
                              (_now(), outcome, self.session))

    @_writes
    def add(self, result: dict[str, Any]) -> bool:
        """Commit one finished run (atomically; a run already stored is left as it is). True if it was new."""
        metrics = dict(result.get("metrics") or {})
        c = self.conn
        c.execute("BEGIN IMMEDIATE")
        try:
            cur = c.execute(
                "INSERT OR IGNORE INTO runs VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (result["variation"], result["units"], result.get("repetition", 0), result["delay_s"],
                 result["verdict"], result["status"],
                 result.get("reason") or "", _json(metrics), result.get("error"), result.get("time_reached_s"),
                 result.get("stop_time_s"), result.get("steps"), float(result.get("wall_time_s") or 0.0),
                 result.get("worker") or "", self.session, _now()))
            new = cur.rowcount == 1
            if new and self.session is not None:
                c.execute("UPDATE sessions SET runs_done = runs_done + 1 WHERE id = ?", (self.session,))
            c.execute("COMMIT")
        except BaseException:
            _rollback(c)
            raise
        return new

    @_writes
    def forget(self, keys: list[tuple[int, int, int]]) -> None:
        """Delete the stored runs (variation, delay_units, repetition), in one transaction, so that they run
        again."""
        c = self.conn
        c.execute("BEGIN IMMEDIATE")
        try:
            c.executemany("DELETE FROM runs WHERE variation = ? AND delay_units = ? AND repetition = ?", keys)
            c.execute("COMMIT")
        except BaseException:
            _rollback(c)
            raise

    def close(self) -> None:
        try:
            self.conn.close()
        except Exception:
            pass
