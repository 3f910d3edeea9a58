"""The FMI layer: everything that touches an FMU. :mod:`.fmu` loads and validates FMU archives and steps their
instances (with the compiled step kernel ``_fmi_step.c``), :mod:`.build` builds the project's FMUs into the
cache, :mod:`.remote` and :mod:`.remote_server` step an FMU in another process over ZeroMQ, :mod:`.isolation`
runs work in a process of its own and names the signals that stop it. Above errors/files, below everything else
(docs/explanation/architecture.md)."""
