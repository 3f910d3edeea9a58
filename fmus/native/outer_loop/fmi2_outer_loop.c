/* OuterLoopC: the FMI 2.0 co-simulation wrapper of outer_loop_model.c, the native twin of the pythonfmu OuterLoop
 * (fmus/components/outer_loop_fmu.py): the same variables, checks, messages (prefixed "OuterLoopC: "), design
 * warnings and outputs. Each step advances the integrator (if any) over the step with the inputs held, then
 * computes the outputs from the same inputs; outputs are valid in Initialization Mode. Tunable in Step Mode:
 * saturation (the integrator kept) and integral (switched on, xi starts at 0; off, it is dropped), with the
 * bounds phi_m, theta_m, T_max of the levels now in use at once. */

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define TWIN_GUID "{2d5f4508-1405-4066-952d-590c9d021829}"
#define MODEL "OuterLoopC"
#define N_VR 86
#define TWIN_STATE_MAGIC 0x4c544f51u /* "QOTL" */
#include "qcs_fmi2_twin.h"
#include "outer_loop_twin.h"

#define TWIN_DEFINE_FUNCTIONS
#include "qcs_fmi2_twin.h"
#include "outer_loop_twin.h"
