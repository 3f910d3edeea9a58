"""Shared test helpers."""
import os
import sys
from pathlib import Path


def run_cli(*args: str, cwd: Path | None = None):
    """Run the orchestrator CLI in a subprocess (real exit code, real stderr)."""
    import subprocess

    return subprocess.run([sys.executable, "-m", "orchestrator.cli", *args], capture_output=True, text=True,
                          cwd=cwd, env=os.environ.copy(), timeout=300)


def fmu_in_initialization(path, name, values=None, stop_time=10.0, start_time=0.0):
    """(model, instance) of an FMU file, parameters set, in initialization mode (call exit_initialization_mode)."""
    from orchestrator.fmu import FmuInstance, load_model

    model = load_model(path)
    inst = FmuInstance(model, name)
    inst.setup_experiment(start_time, stop_time)
    inst.set_values(values or {})
    inst.enter_initialization_mode()
    return model, inst


def real_port(model, names):
    """A RealPort of the named variables of a model."""
    from orchestrator.fmu import RealPort

    return RealPort([model.variables[n].vr for n in names])


def scalar_loop_with(scenario_text: str, name: str, fmu) -> str:
    """The scalar-delay validation scenario's text with a component ``name`` (an echo FMU y = u) put between
    plant.y[1] and feedback.u[1]."""
    return scenario_text.replace("""  feedback:
    fmu: GainSum""", f"""  {name}:
    fmu: {fmu}
  feedback:
    fmu: GainSum""").replace("""  - from: plant.y[1]
    to: feedback.u[1]""", f"""  - from: plant.y[1]
    to: {name}.u[1]
  - from: {name}.y[1]
    to: feedback.u[1]""")
