"""Co-simulation master with explicit communication delays for the quadrotor FMUs of this project.

The Python API (orchestrator/api.py) is imported on first use, so the command line starts without it:

    import orchestrator
    result = orchestrator.run("scenarios/chapter3/section_3_4_hover.yaml", set={"stop_time": 5})
"""
__version__ = "0.1.0"
__all__ = ["load", "run", "Result", "UserError"]


def __getattr__(name):
    if name in ("load", "run", "Result"):
        from orchestrator import api

        return getattr(api, name)
    if name == "UserError":
        from orchestrator.errors import UserError

        return UserError
    raise AttributeError(f"module 'orchestrator' has no attribute {name!r}")
