"""Run shipped scenarios (shortened) and print the SHA-256 of each result's bits, as JSON on the last line.

Used by tests/test_portable_bits.py in subprocesses whose environment selects other BLAS kernels and numpy SIMD
paths (what another CPU would select); also a BLAS product's bits, which show whether a variant took effect.
Usage: python tests/bits_probe.py STOP_TIME SCENARIO.yaml...
"""
from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import numpy as np


def blas_probe() -> str:
    """Bits of BLAS/LAPACK and SIMD-dispatched results, which do differ between kernels."""
    rng = np.random.Generator(np.random.PCG64(12345))
    a, x = rng.standard_normal((6, 6)), rng.standard_normal(6)
    parts = [a @ x, a @ a, np.linalg.solve(a, x), np.exp(np.linspace(0.0, 3.0, 4096))]
    return hashlib.sha256(b"".join(np.ascontiguousarray(p).tobytes() for p in parts)).hexdigest()


def result_digest(result) -> str:
    h = hashlib.sha256("\0".join(result.labels).encode())
    h.update(result.outcome.status.encode())
    h.update(np.ascontiguousarray(result.rows, dtype=float).tobytes())
    return h.hexdigest()


def main(argv: list[str]) -> None:
    import orchestrator

    stop = float(argv[0])
    digests = {"blas_probe": blas_probe()}
    for name in argv[1:]:
        path = Path(name)
        result = orchestrator.run(path, set={"stop_time": stop})
        digests[f"{path.parent.name}/{path.stem}"] = result_digest(result)
    print(json.dumps(digests))


if __name__ == "__main__":
    main(sys.argv[1:])
