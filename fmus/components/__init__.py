"""pythonfmu shells, one script per component FMU (bundled by orchestrator.build, not imported as a package)."""
