"""Model math of the component FMUs: plain numpy modules, imported directly by tests and bundled into the FMUs.

Modules here import each other only relatively (``from .matrix_exponential import expm``) so that the build
step can bundle them under a per-FMU package name.
"""
