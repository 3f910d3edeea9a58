/* SignalSourceC as an FMI 3.0 co-simulation FMU (issue 22): signal_source_model.c on qcs_fmi3_twin.h, with the
 * variables and hooks of the FMI 2 wrapper (signal_source_twin.h); its indexed variables are FMI 3 arrays
 * (the model description is generated from modelDescription.xml by orchestrator/fmi/fmi3_description.py).
 * Not a source of the FMI 2 FMU (orchestrator/fmi/build.py leaves fmi3_*.c out of it). */

/* The instantiation token of the generated FMI 3 model description: the FMI 2 guid, the model being the same. */
#define TWIN_GUID "{4debb9c9-d849-4a2d-a5db-edee91e5ee68}"
#define MODEL "SignalSourceC"
#define N_VR 7
#define TWIN_STATE_MAGIC 0x33535351u /* "QSS3" */
#include "qcs_fmi3_twin.h"
#include "signal_source_twin.h"

#define TWIN3_DEFINE_FUNCTIONS
#define TWIN_NO_TUNABLE_PARAMETERS
#include "qcs_fmi3_twin.h"
#include "signal_source_twin.h"
