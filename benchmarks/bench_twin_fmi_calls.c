/* The master's per-step FMI calls on one native twin, timed bare: fmi2SetReal of its inputs (one call), fmi2DoStep,
 * fmi2GetReal of its outputs (one call), each in a loop of its own and then the three as the master makes them
 * (a cycle). Driven by benchmarks/bench_twin_fmi_calls.py, which compiles this against fmpy's FMI headers.
 *
 * Usage: bench_twin_fmi_calls LIBRARY GUID CALLS REPEATS STEP FIRST_INPUT N_INPUTS FIRST_OUTPUT N_OUTPUTS
 *                             [INPUT_VALUE ...]
 * The inputs are the consecutive value references FIRST_INPUT.., set to the INPUT_VALUEs (0 for those not given);
 * the outputs FIRST_OUTPUT... Prints "set_ns", "step_ns", "get_ns", "cycle_ns" (the best of REPEATS loops of CALLS
 * calls, per call) and "outputs" (the outputs after the last cycle, as the hex of their bits). Exit 1 on an FMI
 * error, 2 on bad usage. */
#include <dlfcn.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi2Functions.h"

#define MAX_VARIABLES 64

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env, (void)category;
    if (status != fmi2OK) fprintf(stderr, "[%s] %d %s\n", instance, (int)status, message);
}

static double now_ns(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static void *symbol(void *library, const char *name) {
    void *f = dlsym(library, name);
    if (!f) {
        fprintf(stderr, "bench_twin_fmi_calls: %s is not exported\n", name);
        exit(1);
    }
    return f;
}

#define CHECK(call)                                                                 \
    do {                                                                            \
        if ((call) != fmi2OK) {                                                     \
            fprintf(stderr, "bench_twin_fmi_calls: %s failed\n", #call);            \
            exit(1);                                                                \
        }                                                                           \
    } while (0)

int main(int argc, char **argv) {
    if (argc < 10) {
        fprintf(stderr, "usage: %s LIBRARY GUID CALLS REPEATS STEP FIRST_INPUT N_INPUTS FIRST_OUTPUT N_OUTPUTS "
                        "[INPUT_VALUE ...]\n", argv[0]);
        return 2;
    }
    const long calls = atol(argv[3]), repeats = atol(argv[4]);
    const double h = atof(argv[5]);
    const int first_in = atoi(argv[6]), n_in = atoi(argv[7]), first_out = atoi(argv[8]), n_out = atoi(argv[9]);
    if (calls < 1 || repeats < 1 || !(h > 0) || n_in < 0 || n_in > MAX_VARIABLES || n_out < 1 ||
        n_out > MAX_VARIABLES || argc - 10 > n_in) {
        fprintf(stderr, "bench_twin_fmi_calls: bad arguments\n");
        return 2;
    }
    void *library = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!library) {
        fprintf(stderr, "bench_twin_fmi_calls: %s\n", dlerror());
        return 1;
    }
    fmi2InstantiateTYPE *instantiate = (fmi2InstantiateTYPE *)symbol(library, "fmi2Instantiate");
    fmi2SetupExperimentTYPE *setup = (fmi2SetupExperimentTYPE *)symbol(library, "fmi2SetupExperiment");
    fmi2EnterInitializationModeTYPE *enter = (fmi2EnterInitializationModeTYPE *)symbol(library,
                                                                                         "fmi2EnterInitializationMode");
    fmi2ExitInitializationModeTYPE *exit_init = (fmi2ExitInitializationModeTYPE *)symbol(library,
                                                                                         "fmi2ExitInitializationMode");
    fmi2SetRealTYPE *set_real = (fmi2SetRealTYPE *)symbol(library, "fmi2SetReal");
    fmi2GetRealTYPE *get_real = (fmi2GetRealTYPE *)symbol(library, "fmi2GetReal");
    fmi2DoStepTYPE *do_step = (fmi2DoStepTYPE *)symbol(library, "fmi2DoStep");
    fmi2FreeInstanceTYPE *free_instance = (fmi2FreeInstanceTYPE *)symbol(library, "fmi2FreeInstance");

    const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("bench", fmi2CoSimulation, argv[2], "", &callbacks, fmi2False, fmi2False);
    if (!c) {
        fprintf(stderr, "bench_twin_fmi_calls: fmi2Instantiate failed\n");
        return 1;
    }
    fmi2ValueReference in_vr[MAX_VARIABLES], out_vr[MAX_VARIABLES];
    fmi2Real in[MAX_VARIABLES] = {0}, out[MAX_VARIABLES];
    for (int i = 0; i < n_in; i++) in_vr[i] = (fmi2ValueReference)(first_in + i);
    for (int i = 0; i < n_out; i++) out_vr[i] = (fmi2ValueReference)(first_out + i);
    for (int i = 0; i + 10 < argc; i++) in[i] = atof(argv[10 + i]);

    CHECK(setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    CHECK(enter(c));
    CHECK(set_real(c, in_vr, (size_t)n_in, in));
    CHECK(exit_init(c));

    double best[4] = {1e300, 1e300, 1e300, 1e300};
    double t = 0.0;
    for (long r = 0; r < repeats; r++) {
        double t0 = now_ns();
        for (long k = 0; k < calls; k++) CHECK(set_real(c, in_vr, (size_t)n_in, in));
        double t1 = now_ns();
        for (long k = 0; k < calls; k++, t += h) CHECK(do_step(c, t, h, fmi2True));
        double t2 = now_ns();
        for (long k = 0; k < calls; k++) CHECK(get_real(c, out_vr, (size_t)n_out, out));
        double t3 = now_ns();
        for (long k = 0; k < calls; k++, t += h) {
            CHECK(set_real(c, in_vr, (size_t)n_in, in));
            CHECK(do_step(c, t, h, fmi2True));
            CHECK(get_real(c, out_vr, (size_t)n_out, out));
        }
        double t4 = now_ns();
        const double each[4] = {t1 - t0, t2 - t1, t3 - t2, t4 - t3};
        for (int i = 0; i < 4; i++)
            if (each[i] / (double)calls < best[i]) best[i] = each[i] / (double)calls;
    }
    printf("set_ns %.2f\nstep_ns %.2f\nget_ns %.2f\ncycle_ns %.2f\noutputs", best[0], best[1], best[2], best[3]);
    for (int i = 0; i < n_out; i++) {
        uint64_t bits;
        memcpy(&bits, &out[i], sizeof bits);
        printf(" %016" PRIx64, bits);
    }
    printf("\n");
    free_instance(c);
    dlclose(library);
    return 0;
}
