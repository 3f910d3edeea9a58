"""Reading the files a user names: scenario, campaign and events files, CSV tables, key files, results.

A path in a scenario can name anything: /dev/zero (endless), a FIFO (blocks until a writer comes), a directory,
a file of gigabytes. Each of these is read here only if it is a regular file, and only up to a limit chosen per
kind of file, so that it is refused with one sentence naming the file instead of hanging, filling the memory or
parsing for minutes.
"""
from __future__ import annotations

import csv
import io
import os
import stat
from pathlib import Path

import numpy as np

from orchestrator.errors import InputFileError

#: CSV tables of numbers (inputs_from tables, jitter histograms, recorded time series): tens of MB is far more
#: than a measured trace needs, and still parses in seconds into a few hundred MB at most
MAX_TABLE_BYTES = 64 << 20

_READ_CHUNK = 1 << 20

_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
          (stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISSOCK, "a socket"))


def memory_bytes() -> int:
    """The machine's physical memory in bytes (0 where the system does not say)."""
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return 0


def file_kind(mode: int) -> str | None:
    """What a non-regular file is ('a character device', ...), or None for a regular file."""
    if stat.S_ISREG(mode):
        return None
    return next((text for test, text in _KINDS if test(mode)), "not a file")


def check_regular(path: Path, limit: int, what: str) -> int:
    """The size of ``path`` after checking that it is a regular file of at most ``limit`` bytes, for readers
    that open the file themselves (a library's loader); InputFileError naming the file otherwise."""
    path = Path(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise InputFileError(f"{what} {path} does not exist") from None
    except OSError as exc:
        raise InputFileError(f"cannot read {what} {path}: {exc.strerror or exc}") from None
    _check_stat(path, st, limit, what)
    return st.st_size


def read_bounded(path: Path, limit: int, what: str) -> bytes:
    """The bytes of ``path``, a regular file of at most ``limit`` bytes. The file is checked before it is opened
    (a FIFO is never opened), opened without blocking and checked again on the open descriptor (it may have
    been replaced in between), then read up to one byte past the limit (a file still growing is refused too).
    ``what`` names the kind of file in the messages ("scenario file", "histogram file")."""
    path = Path(path)
    check_regular(path, limit, what)
    flags = os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_CLOEXEC", 0)
    try:
        fd = os.open(path, flags)
        try:
            _check_stat(path, os.fstat(fd), limit, what)
            chunks, total = [], 0
            while True:
                chunk = os.read(fd, min(_READ_CHUNK, limit + 1 - total))
                if not chunk:
                    break
                chunks.append(chunk)
                total += len(chunk)
                if total > limit:
                    raise InputFileError(_too_large(path, total, limit, what, growing=True))
        finally:
            os.close(fd)
    except FileNotFoundError:
        raise InputFileError(f"{what} {path} does not exist") from None
    except OSError as exc:
        raise InputFileError(f"cannot read {what} {path}: {exc.strerror or exc}") from None
    return b"".join(chunks)


def _check_stat(path: Path, st: os.stat_result, limit: int, what: str) -> None:
    kind = file_kind(st.st_mode)
    if kind is not None:
        raise InputFileError(f"{what} {path} is {kind}, not a regular file")
    if st.st_size > limit:
        raise InputFileError(_too_large(path, st.st_size, limit, what))


def _too_large(path: Path, size: int, limit: int, what: str, growing: bool = False) -> str:
    size_text = f"more than {limit} bytes (it grows while being read)" if growing else f"{size} bytes"
    return f"{path}: {size_text} is too large for a {what} (limit {limit} bytes)"


def read_csv_table(path: Path, what: str) -> tuple[list[str], np.ndarray]:
    """(column names, rows x columns of floats) of a CSV table of numbers with one header line, read within
    MAX_TABLE_BYTES and parsed in C (numpy's loadtxt: about 8 bytes of memory per value); blank lines are
    skipped. InputFileError naming the file, and for a bad row its line, otherwise."""
    path = Path(path)
    data = read_bounded(path, MAX_TABLE_BYTES, what)
    try:
        text = data.decode("utf-8-sig")  # a spreadsheet's byte order mark is not part of the first name
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise InputFileError(f"{path}:{line}: the {what} is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                             f"{exc.start})") from None
    del data
    header_line, _, body = text.partition("\n")
    names = [name.strip() for name in next(csv.reader([header_line]), [])]
    if not names or not any(names):
        raise InputFileError(f"{path}:1: the {what} needs a header line naming its columns")
    if not body.strip():
        return names, np.empty((0, len(names)))
    try:
        rows = np.loadtxt(io.StringIO(body, newline=None), delimiter=",", ndmin=2, dtype=float, comments=None)
    except ValueError:
        raise InputFileError(_first_bad_row(path, body, len(names), what)) from None
    if rows.shape[1] != len(names):
        raise InputFileError(f"{path}: the header names {len(names)} column(s) and the rows have {rows.shape[1]}")
    return names, rows


def _first_bad_row(path: Path, body: str, width: int, what: str) -> str:
    """The message for the first line numpy could not read (found again line by line, once)."""
    for line, row in enumerate(body.splitlines(), start=2):
        if not row.strip():
            continue
        fields = row.split(",")
        try:
            [float(x) for x in fields]
        except ValueError:
            return (f"{path}:{line}: the {what} is not a CSV table of numbers: {row[:80]!r} is not {width} "
                    f"number(s) separated by commas")
        if len(fields) != width:
            return f"{path}:{line}: {row[:80]!r} has {len(fields)} value(s); the header names {width} column(s)"
    return f"{path}: the {what} is not a CSV table of numbers with a header line"
