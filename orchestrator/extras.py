"""What to install when an import fails: the core dependencies and the optional extras of pyproject.toml.

A feature that needs an extra imports it through :func:`require`, which raises :class:`MissingExtraError` (a
UserError, exit 2, and an ImportError) naming the extra and the pip command. :func:`missing_module_message` turns
any ModuleNotFoundError of a known module into that paragraph, for the command line's last-resort handler and for
``import orchestrator`` in a checkout whose dependencies were never installed. Keep this table in step with
pyproject.toml (tests/test_install_extras.py compares them).
"""
from __future__ import annotations

import importlib
import sys

from orchestrator.errors import UserError

DISTRIBUTION = "quadrotor-cosim"

#: importable top-level module -> (extra, the distribution that provides it)
EXTRAS = {
    "dask": ("campaign", "dask[distributed]"),
    "distributed": ("campaign", "dask[distributed]"),
    "zmq": ("remote", "pyzmq"),
    "pymavlink": ("hil", "pymavlink"),
    "pandas": ("frame", "pandas"),
}

#: importable top-level module -> distribution, for what every run needs (pyproject.toml's dependencies)
CORE = {
    "fmpy": "fmpy",
    "pythonfmu": "pythonfmu",
    "numpy": "numpy",
    "scipy": "scipy",
    "cvxpy": "cvxpy",
    "yaml": "PyYAML",
    "pydantic": "pydantic",
    "matplotlib": "matplotlib",
    "lxml": "lxml",
    "tqdm": "tqdm",
}


#: built-in FMUs whose Python model imports an extra's module when the FMU starts, in the master's interpreter
FMU_EXTRAS = {"MavlinkBridge": "pymavlink"}


class MissingExtraError(UserError, ImportError):
    """A feature needs an optional dependency that is not installed; the message names the extra to install."""


class MissingDependencyError(UserError, ImportError):
    """A core dependency is not installed (the package was used from a checkout without ``pip install``)."""


def extra_message(module: str, feature: str, instead: str | None = None) -> str:
    extra, dist = EXTRAS[module.split(".")[0]]
    return (f"{feature} needs {dist}, which this Python ({sys.executable}) cannot import; it comes with the "
            f"'{extra}' extra: pip install '{DISTRIBUTION}[{extra}]' (in a checkout: pip install '.[{extra}]'), "
            f"or every extra at once with [all]" + (f"; without it, {instead}" if instead else ""))


def core_message(module: str) -> str:
    dist = CORE[module.split(".")[0]]
    return (f"{DISTRIBUTION} needs {dist}, which this Python ({sys.executable}) cannot import: its dependencies "
            f"are not installed (a checkout used without installing it?). Install the package with them: "
            f"pip install . in the checkout (pip install -e '.[test]' to develop and run the tests)")


def missing_module_message(exc: ImportError) -> str | None:
    """The paragraph for a failed import of a core dependency or of an extra's module, None for anything else."""
    name = (getattr(exc, "name", None) or "").split(".")[0]
    if name in EXTRAS:
        return extra_message(name, "this feature")
    if name in CORE:
        return core_message(name)
    return None


def require(module: str, feature: str, instead: str | None = None):
    """Import ``module`` (of an extra) for ``feature`` ("Result.frame()", "--scheduler"); MissingExtraError
    naming the extra (and what to do ``instead``, if anything) when it is not installed."""
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if (exc.name or "").split(".")[0] != module.split(".")[0]:
            raise  # the extra is there and something it needs is not: its own message says what
        install_friendly_hook()
        raise MissingExtraError(extra_message(module, feature, instead)) from None


def require_for_fmu(model_identifier: str) -> None:
    """Before a run: MissingExtraError when an FMU of ``model_identifier`` needs an extra that is not installed
    (without this check its initialization fails mid-run with the same advice in its log)."""
    module = FMU_EXTRAS.get(model_identifier)
    if module is not None:
        require(module, f"the {model_identifier} FMU")


def install_friendly_hook() -> None:
    """Before one of the two errors above propagates out of the API: if nothing catches it, the script run with
    ``python`` ends with its paragraph instead of a traceback. Other exceptions go to the previous hook;
    interactive shells (IPython, Jupyter) do not use sys.excepthook and show the exception as usual."""
    previous = sys.excepthook
    if getattr(previous, "_orchestrator_friendly", False):
        return

    def hook(kind, value, tb):
        if isinstance(value, (MissingExtraError, MissingDependencyError)):
            print(f"orchestrator: error: {value}", file=sys.stderr)
        else:
            previous(kind, value, tb)

    hook._orchestrator_friendly = True
    sys.excepthook = hook
