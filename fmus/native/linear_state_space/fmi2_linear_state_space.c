/* LinearStateSpaceC: the FMI 2.0 co-simulation wrapper of linear_state_space_model.c, the native twin of the
 * pythonfmu LinearStateSpace (fmus/components/linear_state_space_fmu.py): the same variables
 * (modelDescription.xml), the same parameter checks with the same messages (prefixed "LinearStateSpaceC: "), the
 * same states and outputs bit for bit, FMU state get/set/serialize (qcs_fmi2_twin.h; the state x and the
 * discretisation with it). The step sequence is the Python shell's: fmi2DoStep advances x over the step with u
 * held, then evaluates y = C x + D u on the same u; in Initialization Mode a read computes the outputs from the
 * parameters and inputs set so far. */

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define TWIN_GUID "{a5e04711-edef-4506-9ea4-7272230193cb}"
#define MODEL "LinearStateSpaceC"
#define N_VR 291
#define TWIN_STATE_MAGIC 0x53534C51u /* "QLSS" */
#include "qcs_fmi2_twin.h"
#include "linear_state_space_twin.h"

#define TWIN_DEFINE_FUNCTIONS
#define TWIN_NO_TUNABLE_PARAMETERS
#define TWIN_STEP_CAN_FAIL
#include "qcs_fmi2_twin.h"
#include "linear_state_space_twin.h"
