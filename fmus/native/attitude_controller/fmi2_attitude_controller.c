/* AttitudeControllerC: the FMI 2.0 co-simulation wrapper of attitude_controller_model.c, the inner loop of
 * fmus/components/attitude_controller_fmu.py (model math in fmus/models/attitude_pid.py) as a native FMU, for a
 * real-time target: the same variables (names, value references, causality, variability, start values, units,
 * bounds), the same parameter checks with the same one-line messages (prefixed "AttitudeControllerC: "), FMU
 * state get/set/serialize (qcs_fmi2_twin.h). The step sequence is the Python shell's: fmi2DoStep integrates over
 * the step with the inputs held, then evaluates tau on the same inputs; outputs are computed in Initialization
 * Mode from the inputs set so far. */

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define TWIN_GUID "{3b8f6d52-9c1e-4a7b-b0d4-6e2a91c5f873}"
#define MODEL "AttitudeControllerC"
#define N_VR 37
#define TWIN_STATE_MAGIC 0x43544151u /* "QATC" */
#include "qcs_fmi2_twin.h"
#include "attitude_controller_twin.h"

#define TWIN_DEFINE_FUNCTIONS
#define TWIN_NO_TUNABLE_PARAMETERS
#include "qcs_fmi2_twin.h"
#include "attitude_controller_twin.h"
