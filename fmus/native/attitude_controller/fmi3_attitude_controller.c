/* AttitudeControllerC as an FMI 3.0 co-simulation FMU (issue 22): attitude_controller_model.c on qcs_fmi3_twin.h, with the
 * variables and hooks of the FMI 2 wrapper (attitude_controller_twin.h); its indexed variables are FMI 3 arrays
 * (the model description is generated from modelDescription.xml by orchestrator/fmi/fmi3_description.py).
 * Not a source of the FMI 2 FMU (orchestrator/fmi/build.py leaves fmi3_*.c out of it). */

/* The instantiation token of the generated FMI 3 model description: the FMI 2 guid, the model being the same. */
#define TWIN_GUID "{3b8f6d52-9c1e-4a7b-b0d4-6e2a91c5f873}"
#define MODEL "AttitudeControllerC"
#define N_VR 37
#define TWIN_STATE_MAGIC 0x33544151u /* "QAT3" */
#include "qcs_fmi3_twin.h"
#include "attitude_controller_twin.h"

#define TWIN3_DEFINE_FUNCTIONS
#define TWIN_NO_TUNABLE_PARAMETERS
#include "qcs_fmi3_twin.h"
#include "attitude_controller_twin.h"
