"""Co-simulation master with explicit communication delays for the quadrotor FMUs of this project."""
__version__ = "0.1.0"
