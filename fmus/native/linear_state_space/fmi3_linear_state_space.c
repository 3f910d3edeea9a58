/* LinearStateSpaceC as an FMI 3.0 co-simulation FMU (issue 22): linear_state_space_model.c on qcs_fmi3_twin.h, with the
 * variables and hooks of the FMI 2 wrapper (linear_state_space_twin.h); its indexed variables are FMI 3 arrays
 * (the model description is generated from modelDescription.xml by orchestrator/fmi/fmi3_description.py).
 * Not a source of the FMI 2 FMU (orchestrator/fmi/build.py leaves fmi3_*.c out of it). */

/* The instantiation token of the generated FMI 3 model description: the FMI 2 guid, the model being the same. */
#define TWIN_GUID "{a5e04711-edef-4506-9ea4-7272230193cb}"
#define MODEL "LinearStateSpaceC"
#define N_VR 291
#define TWIN_STATE_MAGIC 0x33534c51u /* "QLS3" */
#include "qcs_fmi3_twin.h"
#include "linear_state_space_twin.h"

#define TWIN3_DEFINE_FUNCTIONS
#define TWIN_NO_TUNABLE_PARAMETERS
#define TWIN_STEP_CAN_FAIL
#include "qcs_fmi3_twin.h"
#include "linear_state_space_twin.h"
