"""Component FMUs: model math in ``fmus.models``, thin pythonfmu shells in ``fmus.components``, and native C
FMUs in ``fmus/native/<name>/`` (modelDescription.xml and C sources).

``COMPONENTS`` maps each built-in FMU name (its FMI model identifier) to what it is built from: the shell
script of a pythonfmu FMU, or the source folder of a native FMU.
"""
from pathlib import Path

ROOT = Path(__file__).resolve().parent

COMPONENTS: dict[str, Path] = {
    "LinearStateSpace": ROOT / "components" / "linear_state_space_fmu.py",
    "LinearStateSpaceC": ROOT / "native" / "linear_state_space",
    "GainSum": ROOT / "components" / "gain_sum_fmu.py",
    "GainSumC": ROOT / "native" / "gain_sum",
    "SignalSource": ROOT / "components" / "signal_source_fmu.py",
    "SignalSourceC": ROOT / "native" / "signal_source",
    "QuadrotorPlant": ROOT / "components" / "quadrotor_plant_fmu.py",
    "QuadrotorPlantC": ROOT / "native" / "quadrotor_plant",
    "AttitudeController": ROOT / "components" / "attitude_controller_fmu.py",
    "AttitudeControllerC": ROOT / "native" / "attitude_controller",
    "Reference": ROOT / "components" / "reference_fmu.py",
    "ReferenceC": ROOT / "native" / "reference",
    "OuterLoop": ROOT / "components" / "outer_loop_fmu.py",
    "OuterLoopC": ROOT / "native" / "outer_loop",
    "Measurements": ROOT / "components" / "measurements_fmu.py",
    "MeasurementsC": ROOT / "native" / "measurements",
    "Wind": ROOT / "components" / "wind_fmu.py",
    "WindC": ROOT / "native" / "wind",
    "Predictor": ROOT / "components" / "predictor_fmu.py",
    "PredictorC": ROOT / "native" / "predictor",
    "Camera": ROOT / "components" / "camera_fmu.py",
    "CameraC": ROOT / "native" / "camera",
    "IbvsController": ROOT / "components" / "ibvs_controller_fmu.py",
    "IbvsControllerC": ROOT / "native" / "ibvs_controller",
    "DelayLine": ROOT / "native" / "delay_line",
    "MavlinkBridge": ROOT / "components" / "mavlink_bridge_fmu.py",
}
