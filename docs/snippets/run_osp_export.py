"""Run an OSP export of this project with libcosim (libcosimpy) and print plant.p at the end.

    orchestrator export scenarios/chapter4/section_4_5_1_known_delay_predictor.yaml --format osp osp_out
    python run_osp_export.py osp_out 2.0          # the OSP folder, the seconds to run
"""
import sys

from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver

folder, seconds = sys.argv[1], float(sys.argv[2])
log_output_level(CosimLogLevel.ERROR)
ex = CosimExecution.from_osp_config_file(f"{folder}/OspSystemStructure.xml")
observer = CosimObserver.create_last_value()
ex.add_observer(observer)
plant = ex.slave_index_from_instance_name("plant")
refs = {v.name.decode(): v.reference for v in ex.slave_variables(plant)}
ex.simulate_until(int(round(seconds * 1e9)))  # libcosim counts time in nanoseconds
print(" ".join(repr(x) for x in observer.last_real_values(plant, [refs[f"p[{i}]"] for i in (1, 2, 3)])))
