/* A bare FMI 2.0 co-simulation host, as a C/C++ tool (libcosim, OMSimulator, Simulink) would be:
 * no Python in the process until the FMU brings it.
 *
 *   fmi2_host BINARY GUID RESOURCE_URI STEPS STEP_SIZE SETS GETS [ROUNDS [STEP_SETS]]
 *
 * BINARY        the FMU's binaries/linux64/<modelIdentifier>.so
 * SETS          "vr=value,vr=value" parameters/inputs set before initialization ("" for none)
 * GETS          "vr,vr" Real values printed after initialization and after every step
 * STEP_SETS     "K:vr=value,vr=value" set in Step Mode just before step K (a scenario event); the status is
 *               printed as "round R set K status S" and the run goes on whatever it is, unless fmi2Fatal
 *
 * Each round dlopens the binary, runs instantiate / setupExperiment / enter+exit initialization /
 * STEPS doSteps / getReal / terminate / freeInstance, and dlcloses it, so that a second round exercises
 * what a tool that unloads an FMU between simulations does.  Output lines: "round R t v1 v2 ...", %.17g.
 * Exit status 0 only if every call returned fmi2OK; the first failing call is named on stderr.
 */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#define MAX_VARS 256

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...)
{
    (void)env;
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s] status %d %s: ", instance ? instance : "?", (int)status, category ? category : "");
    vfprintf(stderr, message, args);
    fputc('\n', stderr);
    va_end(args);
}

static void *resolve(void *lib, const char *name)
{
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "fmi2_host: %s missing from the FMU binary: %s\n", name, dlerror());
        exit(3);
    }
    return f;
}

#define CHECK(call)                                                        \
    do {                                                                   \
        fmi2Status s_ = (call);                                            \
        if (s_ != fmi2OK) {                                                \
            fprintf(stderr, "fmi2_host: %s returned status %d\n", #call, (int)s_); \
            return 1;                                                      \
        }                                                                  \
    } while (0)

static size_t parse_sets(const char *text, fmi2ValueReference *vr, fmi2Real *value)
{
    size_t n = 0;
    const char *p = text;
    while (*p && n < MAX_VARS) {
        char *end;
        vr[n] = (fmi2ValueReference)strtoul(p, &end, 10);
        if (*end != '=') {
            fprintf(stderr, "fmi2_host: SETS must look like vr=value,vr=value; got %s\n", text);
            exit(2);
        }
        value[n++] = strtod(end + 1, &end);
        p = (*end == ',') ? end + 1 : end;
    }
    return n;
}

static size_t parse_gets(const char *text, fmi2ValueReference *vr)
{
    size_t n = 0;
    const char *p = text;
    while (*p && n < MAX_VARS) {
        char *end;
        vr[n++] = (fmi2ValueReference)strtoul(p, &end, 10);
        p = (*end == ',') ? end + 1 : end;
    }
    return n;
}

static void print_values(int round, double t, const fmi2Real *v, size_t n)
{
    printf("round %d %.17g", round, t);
    for (size_t i = 0; i < n; i++) printf(" %.17g", v[i]);
    putchar('\n');
}

static int run_round(int round, const char *binary, const char *guid, const char *resources, long steps,
                     double h, const char *sets, const char *gets, const char *step_sets)
{
    fmi2ValueReference set_vr[MAX_VARS], get_vr[MAX_VARS];
    fmi2Real set_value[MAX_VARS], got[MAX_VARS];
    size_t n_set = parse_sets(sets, set_vr, set_value), n_get = parse_gets(gets, get_vr);
    fmi2ValueReference event_vr[MAX_VARS];
    fmi2Real event_value[MAX_VARS];
    long event_step = -1;
    size_t n_event = 0;
    if (step_sets && *step_sets) {
        char *colon;
        event_step = strtol(step_sets, &colon, 10);
        if (*colon != ':') {
            fprintf(stderr, "fmi2_host: STEP_SETS must look like K:vr=value,vr=value; got %s\n", step_sets);
            exit(2);
        }
        n_event = parse_sets(colon + 1, event_vr, event_value);
    }

    void *lib = dlopen(binary, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "fmi2_host: dlopen %s: %s\n", binary, dlerror());
        return 1;
    }
    fmi2InstantiateTYPE *instantiate = resolve(lib, "fmi2Instantiate");
    fmi2SetupExperimentTYPE *setup = resolve(lib, "fmi2SetupExperiment");
    fmi2EnterInitializationModeTYPE *enter = resolve(lib, "fmi2EnterInitializationMode");
    fmi2ExitInitializationModeTYPE *exit_init = resolve(lib, "fmi2ExitInitializationMode");
    fmi2SetRealTYPE *set_real = resolve(lib, "fmi2SetReal");
    fmi2GetRealTYPE *get_real = resolve(lib, "fmi2GetReal");
    fmi2DoStepTYPE *do_step = resolve(lib, "fmi2DoStep");
    fmi2TerminateTYPE *terminate = resolve(lib, "fmi2Terminate");
    fmi2FreeInstanceTYPE *free_instance = resolve(lib, "fmi2FreeInstance");

    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    char name[32];
    snprintf(name, sizeof name, "host_round_%d", round);
    fmi2Component c = instantiate(name, fmi2CoSimulation, guid, resources, &callbacks, fmi2False, fmi2True);
    if (!c) {
        fprintf(stderr, "fmi2_host: fmi2Instantiate returned NULL in round %d\n", round);
        return 1;
    }
    double t = 0.0;
    CHECK(setup(c, fmi2False, 0.0, 0.0, fmi2True, steps * h));
    CHECK(enter(c));
    if (n_set) CHECK(set_real(c, set_vr, n_set, set_value));
    CHECK(exit_init(c));
    CHECK(get_real(c, get_vr, n_get, got));
    print_values(round, t, got, n_get);
    for (long k = 0; k < steps; k++) {
        if (k == event_step) {
            fmi2Status status = set_real(c, event_vr, n_event, event_value);
            printf("round %d set %ld status %d\n", round, k, (int)status);
            if (status == fmi2Fatal) return 1;
        }
        CHECK(do_step(c, t, h, fmi2True));
        t = (double)(k + 1) * h;
        CHECK(get_real(c, get_vr, n_get, got));
        print_values(round, t, got, n_get);
    }
    CHECK(terminate(c));
    free_instance(c);
    fflush(stdout);
    if (dlclose(lib) != 0) {
        fprintf(stderr, "fmi2_host: dlclose: %s\n", dlerror());
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 8 || argc > 10) {
        fprintf(stderr, "usage: %s BINARY GUID RESOURCE_URI STEPS STEP_SIZE SETS GETS [ROUNDS [STEP_SETS]]\n",
                argv[0]);
        return 2;
    }
    long steps = strtol(argv[4], NULL, 10);
    double h = strtod(argv[5], NULL);
    int rounds = argc >= 9 ? atoi(argv[8]) : 2;
    const char *step_sets = argc == 10 ? argv[9] : NULL;
    for (int r = 1; r <= rounds; r++)
        if (run_round(r, argv[1], argv[2], argv[3], steps, h, argv[6], argv[7], step_sets) != 0) return 1;
    return 0;
}
