"""Co-simulation master with explicit communication delays for the quadrotor FMUs of this project.

The Python API (orchestrator/api.py) is imported on first use, so the command line starts without it:

    import orchestrator
    result = orchestrator.run("scenarios/chapter3/section_3_4_hover.yaml", set={"stop_time": 5})
"""
__all__ = ["load", "run", "Result", "UserError", "__version__"]


def _version() -> str:
    """The installed distribution's version (pyproject.toml is its one source); a checkout that was never
    installed has none."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("quadrotor-cosim")
    except PackageNotFoundError:
        return "0+unknown (not installed: pip install .)"


__version__ = _version()


def __getattr__(name):
    if name in ("load", "run", "Result"):
        try:
            from orchestrator import api
        except ModuleNotFoundError as exc:  # a checkout whose dependencies were never installed
            from orchestrator.extras import MissingDependencyError, install_friendly_hook, missing_module_message

            message = missing_module_message(exc)
            if message is None:
                raise
            install_friendly_hook()
            raise MissingDependencyError(message) from None
        return getattr(api, name)
    if name == "UserError":
        from orchestrator.errors import UserError

        return UserError
    raise AttributeError(f"module 'orchestrator' has no attribute {name!r}")
