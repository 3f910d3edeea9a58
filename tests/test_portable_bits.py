"""Same scenario, same bits, whatever kernels the machine's libraries select (issue 19).

Another CPU makes OpenBLAS choose other kernels (SSE3, AVX, AVX2 with fused multiply-adds, AVX-512), numpy other
SIMD loops and glibc other variants of sin, cos, exp. All three can be chosen by environment variables, so one
machine can play several: OPENBLAS_CORETYPE, OPENBLAS_NUM_THREADS, NPY_DISABLE_CPU_FEATURES, GLIBC_TUNABLES.
The shipped scenarios are run in subprocesses under such variants (tests/bits_probe.py) and must give the same
bits; the same probe also returns the bits of a BLAS product and of numpy's exp, which do differ between the
variants, so a variant that took no effect is seen. glibc's libm variants change results in the last bit (the
models call math.sin and friends), which the regression test allows to rounding; that that allowance is enough
is checked here too.
"""
from __future__ import annotations

import json
import os
import platform
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fmus.models import turbulence
from fmus.models.portable_linalg import cholesky_psd, inv, matmul, matvec, pivoted_cholesky, solve

ROOT = Path(__file__).resolve().parent.parent
PROBE = ROOT / "tests" / "bits_probe.py"
# wind + sensors + sample delays; wind on the Chapter 5 loop; the predictor; camera and IBVS; channel jitter and loss
QUICK_SCENARIOS = ("chapter3/section_3_4_hover_disturbed", "chapter5/section_5_4_hover_delay_125_disturbed",
                   "chapter4/section_4_6_circle", "chapter4/section_4_5_2_visual_servoing",
                   "chapter4/section_4_5_1_known_delay_predictor_jitter_loss")
QUICK_STOP = 0.3


def cpu_flags() -> set[str]:
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return set()
    for line in text.splitlines():
        if line.startswith("flags"):
            return set(line.split(":", 1)[1].split())
    return set()


def numpy_dispatch_features() -> str:
    """The SIMD targets numpy dispatches to on this CPU beyond its baseline (to disable them all)."""
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    return " ".join(f for f in __cpu_dispatch__ if __cpu_features__.get(f))


def openblas_linked() -> bool:
    config = getattr(np, "__config__", None)
    info = getattr(config, "CONFIG", {}) if config is not None else {}
    blas = info.get("Build Dependencies", {}).get("blas", {})
    return "openblas" in str(blas.get("name", "")).lower()


def variants() -> dict[str, dict[str, str]]:
    """Environments that select other kernels on this machine: each must give the default's bits."""
    out: dict[str, dict[str, str]] = {"default": {}}
    simd = numpy_dispatch_features()
    out["numpy baseline SIMD, 2 BLAS threads"] = {"NPY_DISABLE_CPU_FEATURES": simd, "OPENBLAS_NUM_THREADS": "2"}
    if platform.machine() in ("x86_64", "AMD64"):
        flags = cpu_flags()
        out["OpenBLAS SSE3 kernels"] = {"OPENBLAS_CORETYPE": "Prescott", "NPY_DISABLE_CPU_FEATURES": simd}
        if {"avx2", "fma"} <= flags:
            out["OpenBLAS AVX2+FMA kernels"] = {"OPENBLAS_CORETYPE": "Haswell"}
        if "avx512f" in flags:
            out["OpenBLAS AVX-512 kernels"] = {"OPENBLAS_CORETYPE": "SkylakeX"}
    # a variant that only repeats the environment's own choice shows nothing new
    return {name: env for name, env in out.items()
            if name == "default" or any(os.environ.get(k) != v for k, v in env.items())}


def start_probe(env_changes: dict[str, str], stop: float, scenarios) -> subprocess.Popen:
    paths = [str(ROOT / "scenarios" / f"{name}.yaml") for name in scenarios]
    return subprocess.Popen([sys.executable, str(PROBE), str(stop), *paths], env={**os.environ, **env_changes},
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def finish_probe(name: str, process: subprocess.Popen) -> dict[str, str]:
    out, err = process.communicate(timeout=900)
    assert process.returncode == 0, f"{name}: {err[-3000:]}"
    return json.loads(out.strip().splitlines()[-1])


def all_scenarios() -> list[str]:
    return sorted(f"{p.parent.name}/{p.stem}" for d in ("chapter3", "chapter4", "chapter5", "validation")
                  for p in (ROOT / "scenarios" / d).glob("*.yaml"))


def assert_same_bits(stop: float, scenarios) -> None:
    started = {name: start_probe(env, stop, scenarios) for name, env in variants().items()}  # side by side
    runs = {name: finish_probe(name, process) for name, process in started.items()}
    reference = runs.pop("default")
    for name, digests in runs.items():
        differing = [s for s in scenarios if digests[s] != reference[s]]
        assert not differing, f"under '{name}' these scenarios give other bits: {differing}"
    if platform.machine() in ("x86_64", "AMD64") and openblas_linked():
        # the variants must have selected other kernels, or this test showed nothing
        assert len({reference["blas_probe"], *(d["blas_probe"] for d in runs.values())}) > 1


def test_shipped_scenarios_give_the_same_bits_under_other_kernels():
    assert_same_bits(QUICK_STOP, QUICK_SCENARIOS)


@pytest.mark.exhaustive
@pytest.mark.slow
def test_every_shipped_scenario_gives_the_same_bits_under_other_kernels():
    assert_same_bits(0.6, all_scenarios())


@pytest.mark.slow
@pytest.mark.skipif(platform.system() != "Linux" or platform.machine() != "x86_64" or "fma" not in cpu_flags(),
                    reason="glibc's FMA variants of libm exist on x86_64 CPUs with FMA only")
def test_a_libm_without_fma_changes_results_only_within_the_regression_tolerance():
    """glibc's non-FMA sin/cos/exp differ in the last bit: the regression test must see it (its fingerprint) and
    still pass, through its tolerance branch; that is, the tolerance covers a libm variant."""
    env = {**os.environ, "GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA", "OPENBLAS_CORETYPE": "Prescott"}
    code = "import sys; sys.path.insert(0, 'tests'); import test_regression as t; print(t.libm_fingerprint())"
    here = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    there = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True,
                           check=True)
    assert here.stdout != there.stdout, "GLIBC_TUNABLES selected no other libm variant"
    selected = "test_results_equal_the_recorded_ones and (" + " or ".join(
        ["section_3_4_hover]", "known_delay_predictor]", "unknown_delay]"]) + ")"
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "no:xdist",
                           "tests/test_regression.py", "-k", selected], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=900)
    assert done.returncode == 0, done.stdout[-3000:]
    assert re.search(r"\b3 passed\b", done.stdout), done.stdout[-3000:]


# ------------------------------------------------------------------------- the wind's covariance factor
def wind_bank(seed: int = 5):
    return turbulence.WindModel("von_karman", W20=3.0, V=0.05, height=1.0, seed=seed).bank


def test_the_wind_factor_does_not_depend_on_the_eigendecomposition(monkeypatch):
    """An eigendecomposition is unique only up to the signs (and, for repeated eigenvalues, the basis) of its
    vectors; LAPACK kernels choose differently. The wind must come out the same under any valid choice."""
    h = 0.001

    def run(bank):
        bank.transition(h)
        out = [bank.step(h) for _ in range(500)]
        return np.concatenate([bank.covariance.ravel(), np.ravel(out)])

    reference = run(wind_bank())
    true_eigh = np.linalg.eigh

    def flipped_eigh(a, *args, **kwargs):
        w, v = true_eigh(a, *args, **kwargs)
        order = np.arange(len(w))[::-1]
        signs = np.where(np.arange(len(w)) % 2 == 0, -1.0, 1.0)
        return w[order], v[:, order] * signs

    monkeypatch.setattr(np.linalg, "eigh", flipped_eigh)
    assert np.linalg.eigh(np.diag([1.0, 2.0]))[0].tolist() == [2.0, 1.0]  # the patch is in force
    assert run(wind_bank()).tobytes() == reference.tobytes()


def test_the_covariance_factor_is_a_pivoted_cholesky_factor():
    rng = np.random.Generator(np.random.PCG64(7))
    m = rng.standard_normal((5, 5))
    q = m @ m.T + 0.1 * np.eye(5)
    low, perm, rank = pivoted_cholesky(q)
    assert rank == 5 and sorted(perm) == list(range(5))
    assert np.array_equal(low, np.tril(low)) and np.all(np.diag(low) > 0.0)
    # the largest remaining diagonal first: LAPACK's rule, so L is numpy's Cholesky factor of the permuted Q
    np.testing.assert_allclose(low, np.linalg.cholesky(q[np.ix_(perm, perm)]), rtol=1e-12, atol=1e-14)
    assert q[perm[0], perm[0]] == q.diagonal().max()
    f = cholesky_psd(q)
    np.testing.assert_allclose(f @ f.T, q, rtol=0, atol=1e-14 * np.abs(q).max())
    # the wind's own step covariances, whose eigenvalues span 1e-7 to 1e-31: F F^T = Qd to n eps max|Qd|
    bank = wind_bank()
    for g in bank.groups:
        _, qd = turbulence.discretize(bank.A[np.ix_(g, g)], bank.B[g], 0.001)
        f = turbulence.covariance_factor(qd)
        np.testing.assert_allclose(f @ f.T, qd, rtol=0, atol=4 * len(g) * 2.3e-16 * np.abs(qd).max())


def test_a_singular_covariance_has_its_rank_and_no_nan():
    v = np.array([[1.0], [2.0], [3.0]])
    q = v @ v.T  # rank one
    low, perm, rank = pivoted_cholesky(q)
    assert rank == 1 and perm[0] == 2  # the largest diagonal entry, 9, first
    f = cholesky_psd(q)
    assert np.all(np.isfinite(f))
    np.testing.assert_allclose(f @ f.T, q, rtol=0, atol=1e-15 * 9.0)


def test_portable_products_and_solves_agree_with_numpy_to_rounding():
    rng = np.random.Generator(np.random.PCG64(3))
    for n in (1, 3, 6, 9, 12):  # below and above the size where matvec changes representation
        a, b, x = rng.standard_normal((n, n)), rng.standard_normal((n, 4)), rng.standard_normal(n)
        np.testing.assert_allclose(matvec(a, x), a @ x, rtol=1e-12, atol=1e-13)
        np.testing.assert_allclose(matmul(a, b), a @ b, rtol=1e-12, atol=1e-13)
        np.testing.assert_allclose(matmul(x, a), x @ a, rtol=1e-12, atol=1e-13)
        assert matmul(x, x) == pytest.approx(float(x @ x), rel=1e-12)
        np.testing.assert_allclose(solve(a, x), np.linalg.solve(a, x), rtol=1e-9, atol=1e-10)
        np.testing.assert_allclose(inv(a) @ a, np.eye(n), atol=1e-9)
    with pytest.raises(np.linalg.LinAlgError):
        solve(np.zeros((2, 2)), np.ones(2))


def test_matvec_gives_the_same_bits_in_both_of_its_representations():
    """Small matrices go through Python floats, large ones through numpy columns: the same operations, the same
    order, so the bits must agree (else a model's result would depend on a matrix's size)."""
    from fmus.models import portable_linalg

    rng = np.random.Generator(np.random.PCG64(11))
    a, x = rng.standard_normal((7, 7)), rng.standard_normal(7)
    small = portable_linalg.matvec(a, x)
    saved = portable_linalg._SMALL
    try:
        portable_linalg._SMALL = 0
        large = portable_linalg.matvec(a, x)
    finally:
        portable_linalg._SMALL = saved
    assert small.tobytes() == large.tobytes()
