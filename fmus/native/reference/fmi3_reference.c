/* ReferenceC as an FMI 3.0 co-simulation FMU (issue 22): reference_model.c on qcs_fmi3_twin.h, with the
 * variables and hooks of the FMI 2 wrapper (reference_twin.h); its indexed variables are FMI 3 arrays
 * (the model description is generated from modelDescription.xml by orchestrator/fmi/fmi3_description.py).
 * Not a source of the FMI 2 FMU (orchestrator/fmi/build.py leaves fmi3_*.c out of it). */

/* The instantiation token of the generated FMI 3 model description: the FMI 2 guid, the model being the same. */
#define TWIN_GUID "{d52607b4-2b70-4a12-a1f1-cddb8b32c5e4}"
#define MODEL "ReferenceC"
#define N_VR 58
#define TWIN_STATE_MAGIC 0x33455251u /* "QRE3" */
#include "qcs_fmi3_twin.h"
#include "reference_twin.h"

#define TWIN3_DEFINE_FUNCTIONS
#include "qcs_fmi3_twin.h"
#include "reference_twin.h"
