/* OuterLoopC as an FMI 3.0 co-simulation FMU (issue 22): outer_loop_model.c on qcs_fmi3_twin.h, with the
 * variables and hooks of the FMI 2 wrapper (outer_loop_twin.h); its indexed variables are FMI 3 arrays
 * (the model description is generated from modelDescription.xml by orchestrator/fmi/fmi3_description.py).
 * Not a source of the FMI 2 FMU (orchestrator/fmi/build.py leaves fmi3_*.c out of it). */

/* The instantiation token of the generated FMI 3 model description: the FMI 2 guid, the model being the same. */
#define TWIN_GUID "{2d5f4508-1405-4066-952d-590c9d021829}"
#define MODEL "OuterLoopC"
#define N_VR 86
#define TWIN_STATE_MAGIC 0x33544f51u /* "QOT3" */
#include "qcs_fmi3_twin.h"
#include "outer_loop_twin.h"

#define TWIN3_DEFINE_FUNCTIONS
#include "qcs_fmi3_twin.h"
#include "outer_loop_twin.h"
