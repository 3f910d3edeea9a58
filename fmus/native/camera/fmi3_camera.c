/* CameraC as an FMI 3.0 co-simulation FMU (issue 22): camera_model.c on qcs_fmi3_twin.h, with the
 * variables and hooks of the FMI 2 wrapper (camera_twin.h); its indexed variables are FMI 3 arrays
 * (the model description is generated from modelDescription.xml by orchestrator/fmi/fmi3_description.py).
 * Not a source of the FMI 2 FMU (orchestrator/fmi/build.py leaves fmi3_*.c out of it). */

/* The instantiation token of the generated FMI 3 model description: the FMI 2 guid, the model being the same. */
#define TWIN_GUID "{fb0fabf3-6b6a-40ba-a200-76f6a43bf817}"
#define MODEL "CameraC"
#define N_VR 220
#define TWIN_STATE_MAGIC 0x33414351u /* "QCA3" */
#include "qcs_fmi3_twin.h"
#include "camera_twin.h"

#define TWIN3_DEFINE_FUNCTIONS
#include "qcs_fmi3_twin.h"
#include "camera_twin.h"
