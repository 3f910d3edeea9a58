/* GainSumC as an FMI 3.0 co-simulation FMU (issue 22): gain_sum_model.c on qcs_fmi3_twin.h, with the variables
 * and hooks of the FMI 2 wrapper (gain_sum_twin.h); K, c, u and y are FMI 3 arrays (the model description is
 * generated from modelDescription.xml by orchestrator/fmi/fmi3_description.py). Not a source of the FMI 2 FMU
 * (orchestrator/fmi/build.py leaves fmi3_*.c out of it). */

/* The instantiation token of the generated FMI 3 model description: the FMI 2 guid, the model being the same. */
#define TWIN_GUID "{ce2e1180-f772-4911-a246-d498a3812871}"
#define MODEL "GainSumC"
#define N_VR 90
#define TWIN_STATE_MAGIC 0x33474351u /* "QCG3" */
#include "qcs_fmi3_twin.h"
#include "gain_sum_twin.h"

#define TWIN3_DEFINE_FUNCTIONS
#define TWIN_NO_TUNABLE_PARAMETERS
#include "qcs_fmi3_twin.h"
#include "gain_sum_twin.h"
