"""Hardware in the loop: :mod:`.peer` is the MAVLink peer autopilot (``python -m orchestrator.hil.peer``)."""
