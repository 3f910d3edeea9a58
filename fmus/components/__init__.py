"""pythonfmu shells, one script per component FMU (bundled by orchestrator.fmi.build, not imported as a package)."""
