"""The compiled step kernel of the master (orchestrator/fmi/_fmi_step.c). It is optional: without a C compiler the
package installs anyway and orchestrator.fmi.fmu.StepKernel runs its Python implementation, with the same results
and about 1.5 times the time per FMU step. Everything else is configured in pyproject.toml."""
from setuptools import Extension, setup

setup(ext_modules=[Extension("orchestrator.fmi._fmi_step", ["orchestrator/fmi/_fmi_step.c"], optional=True)])
