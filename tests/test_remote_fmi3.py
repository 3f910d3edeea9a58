"""`orchestrator serve` of an FMI 3.0 FMU (issue 22): a remote component served from an FMI 3 FMU runs as the local
one does, bit for bit. Real processes on loopback, as in tests/test_remote.py (one server per FMU, module-scoped).

Subject: Oscillator3, written in C against the FMI 3 headers (tests/fmi3_test_fmu): a Float64 array parameter
(x0), array input and output (u, x), an Int32 and a Boolean output, a Float32 input; and the mixed hover with its
FMI 3.0 plant served (its arrays connected element by element to FMI 2.0 and FMI 3.0 components)."""
from __future__ import annotations

import numpy as np
import pytest
import yaml

import orchestrator
from orchestrator.fmi import build
from tests.conftest import ROOT
from tests.fmi3_test_libraries import OSCILLATOR, compiled
from tests.test_fmi3_import import SOURCES as OSCILLATOR_SOURCES, _zip_fmu
from tests.test_remote import Server

HOVER = ROOT / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
STEP = 2.0 ** -7


@pytest.fixture(scope="module")
def oscillator(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("remote_fmi3")
    library = compiled(OSCILLATOR)  # oscillator.c with the FMI 3 functions it leaves out
    fmu = _zip_fmu(tmp / "Oscillator3.fmu", (OSCILLATOR_SOURCES / "modelDescription.xml").read_bytes(), library,
                   "Oscillator3")
    server = Server(fmu, "--bind", "127.0.0.1:0")
    yield {"fmu": fmu, "server": server}
    server.stop()


def _alone(where: str, parameters: str, stop: float = 0.5) -> dict:
    return yaml.safe_load(f"""
base_step: {STEP!r}
stop_time: {stop}
components:
  osc:
    {where}
    parameters: {parameters}
    start: {{f: 0.375, 'u[2]': 0.25}}
record:
  interval: {STEP!r}
  variables: [osc.x, osc.steps, osc.rising]
""")


def test_a_served_fmi3_fmu_runs_bit_for_bit_as_the_local_one(oscillator):
    parameters = "{omega: 3.0, zeta: 0.2, x0: [0.5, 0.2]}"
    local = orchestrator.run(_alone(f"fmu: {oscillator['fmu']}", parameters))
    served = orchestrator.run(_alone(f"remote: {oscillator['server'].address}", parameters))
    assert local.outcome.status == served.outcome.status == "completed", served.outcome.reason
    assert served.labels == local.labels == ["osc.x[1]", "osc.x[2]", "osc.steps", "osc.rising"]
    a, b = np.asarray(local.rows, dtype=float), np.asarray(served.rows, dtype=float)
    assert a.shape == b.shape == (65, 5) and a.tobytes() == b.tobytes()
    assert served.summary["remote"]["osc"]["steps"] == 64
    # the values went through the wire: x0 (an array), the Int32 step count, the Boolean that turns
    assert b[0, 1:3].tolist() == [0.5, 0.2] and b[:, 3].tolist() == list(range(65))
    assert b[0, 4] == 1 and b[-1, 4] == 0


def test_a_served_fmi3_fmus_failure_and_end_are_named_as_local_ones_are(oscillator):
    address = oscillator["server"].address
    failed = orchestrator.run(_alone(f"remote: {address}", "{omega: 0.0}", 0.0625)).outcome
    assert failed.status == "failed" and failed.component == "osc"
    assert failed.reason.startswith("fmi3ExitInitializationMode returned error in osc"), failed.reason
    assert failed.fmu_log == ["[error] Oscillator3: parameter omega = 0: must be > 0"]
    local = orchestrator.run(_alone(f"fmu: {oscillator['fmu']}", "{stop_after: 7}"))
    served = orchestrator.run(_alone(f"remote: {address}", "{stop_after: 7}"))
    assert local.outcome.status == served.outcome.status == "terminated", served.outcome.reason
    assert np.asarray(local.rows).tobytes() == np.asarray(served.rows).tobytes() and len(served.rows) == 7


@pytest.mark.slow  # a second server process: 2-3 s
def test_the_mixed_hover_with_its_fmi3_plant_served_equals_the_local_run():
    raw = yaml.safe_load(yaml.safe_dump(orchestrator.load(HOVER).raw))
    raw.update(implementation="native", stop_time=0.3)
    for name, twin in (("plant", "QuadrotorPlantC"), ("outer", "OuterLoopC")):
        raw["components"][name]["fmu"] = str(build.build_fmi3_fmu(twin).path)
    local = orchestrator.run(raw)
    server = Server(raw["components"]["plant"]["fmu"], "--bind", "127.0.0.1:0")
    try:
        plant = raw["components"]["plant"]
        plant["remote"] = server.address
        del plant["fmu"]
        served = orchestrator.run(raw)
    finally:
        said = server.stop()
    assert local.outcome.status == served.outcome.status == "completed", served.outcome.reason
    assert served.labels == local.labels and "plant.p[3]" in served.labels
    assert np.asarray(local.rows).tobytes() == np.asarray(served.rows).tobytes()
    assert served.summary["remote"]["plant"]["steps"] == 300
    assert "instantiated 'plant'" in said
