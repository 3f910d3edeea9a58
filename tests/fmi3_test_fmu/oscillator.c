/* Oscillator3: a small FMI 3.0 co-simulation FMU written by hand against the standard's headers (fmpy ships
 * them), the independent subject of tests/test_fmi3_import.py. A damped second-order system with an array state
 * and array input,
 *     x1' = x2 + u1,   x2' = -omega^2 x1 - 2 zeta omega x2 + u2 + f,
 * stepped by symplectic Euler in SUBSTEPS substeps per communication step, with an Int32 output (the steps done)
 * and a Boolean output (x2 > 0). Float64 arrays x0[2], u[2], x[2]; a Float32 input f; an Int32 parameter
 * stop_after: when that many steps are done, fmi3DoStep returns terminateSimulation (0: never).
 * Everything not needed for that (model exchange, scheduled execution, clocks, the other types; FMU states, which
 * its description does not declare, are fmi3_test_fmu.c's copies of the instance)
 * answers fmi3Error, so an importer that calls it is caught; that and what it shares with the clocked test FMU
 * are in fmi3_test_fmu.c. */
#include "fmi3_test_fmu.h"

#define SUBSTEPS 10
enum { VR_TIME = 0, VR_OMEGA = 1, VR_ZETA = 2, VR_X0 = 3, VR_U = 4, VR_X = 5, VR_STEPS = 6, VR_RISING = 7,
       VR_F = 8, VR_STOP_AFTER = 9 };

typedef struct {
    TestInstance base;
    double omega, zeta, x0[2], u[2], x[2];
    float f;
    fmi3Int32 steps, stop_after;
} Oscillator;

static void start(void *fmu) {
    Oscillator *o = fmu;
    o->omega = 2.0;
    o->zeta = 0.3;
    o->x0[0] = 1.0;
}

const TestModel test_model = {"Oscillator3", "{5f0c7a52-9d3e-4b8a-a6f1-0e2b3c4d5e6f}", sizeof(Oscillator),
                              fmi3False /* the FMU has no events: hasEventMode="false" */, start};

/* nValues must equal what the value references hold: 2 for the arrays, 1 for scalars */
static size_t count_of(fmi3ValueReference vr) { return vr == VR_X0 || vr == VR_U || vr == VR_X ? 2 : 1; }

static fmi3Status check_count(Oscillator *o, const char *function, const fmi3ValueReference vrs[], size_t nvr,
                              size_t nValues) {
    size_t n = 0;
    for (size_t i = 0; i < nvr; i++) n += count_of(vrs[i]);
    if (n != nValues) {
        test_log(o, fmi3Error, "Oscillator3: %s: nValues = %zu, but the value references hold %zu values", function,
              nValues, n);
        return fmi3Error;
    }
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    Oscillator *o = instance;
    if (o->base.mode != INITIALIZATION)
        return test_unsupported(instance, "fmi3ExitInitializationMode outside Initialization");
    if (!(o->omega > 0.0)) {
        test_log(o, fmi3Error, "Oscillator3: parameter omega = %g: must be > 0", o->omega);
        return fmi3Error;
    }
    o->x[0] = o->x0[0];
    o->x[1] = o->x0[1];
    o->base.mode = STEP;
    return fmi3OK;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues) {
    Oscillator *o = instance;
    size_t k = 0;
    if (check_count(o, "fmi3GetFloat64", valueReferences, nValueReferences, nValues)) return fmi3Error;
    for (size_t i = 0; i < nValueReferences; i++) {
        switch (valueReferences[i]) {
        case VR_TIME: values[k++] = o->base.time; break;
        case VR_OMEGA: values[k++] = o->omega; break;
        case VR_ZETA: values[k++] = o->zeta; break;
        case VR_X0: values[k++] = o->x0[0]; values[k++] = o->x0[1]; break;
        case VR_U: values[k++] = o->u[0]; values[k++] = o->u[1]; break;
        case VR_X:
            /* before initialization ends the state is its start x0 */
            values[k++] = o->base.mode == STEP || o->base.mode == TERMINATED ? o->x[0] : o->x0[0];
            values[k++] = o->base.mode == STEP || o->base.mode == TERMINATED ? o->x[1] : o->x0[1];
            break;
        default:
            test_log(o, fmi3Error, "Oscillator3: fmi3GetFloat64: no Float64 variable has value reference %u",
                  valueReferences[i]);
            return fmi3Error;
        }
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[], size_t nValues) {
    Oscillator *o = instance;
    size_t k = 0;
    if (check_count(o, "fmi3SetFloat64", valueReferences, nValueReferences, nValues)) return fmi3Error;
    for (size_t i = 0; i < nValueReferences; i++) {
        fmi3ValueReference vr = valueReferences[i];
        if ((vr == VR_OMEGA || vr == VR_ZETA || vr == VR_X0) &&
            o->base.mode != INSTANTIATED && o->base.mode != INITIALIZATION) {
            test_log(o, fmi3Error, "Oscillator3: fmi3SetFloat64: value reference %u is a fixed parameter", vr);
            return fmi3Error;
        }
        switch (vr) {
        case VR_OMEGA: o->omega = values[k++]; break;
        case VR_ZETA: o->zeta = values[k++]; break;
        case VR_X0: o->x0[0] = values[k++]; o->x0[1] = values[k++]; break;
        case VR_U: o->u[0] = values[k++]; o->u[1] = values[k++]; break;
        default:
            test_log(o, fmi3Error, "Oscillator3: fmi3SetFloat64: value reference %u cannot be set", vr);
            return fmi3Error;
        }
    }
    return fmi3OK;
}

fmi3Status fmi3GetFloat32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float32 values[], size_t nValues) {
    Oscillator *o = instance;
    if (nValueReferences != nValues)
        return test_unsupported(instance, "fmi3GetFloat32 with nValues != nValueReferences");
    for (size_t i = 0; i < nValueReferences; i++) {
        if (valueReferences[i] != VR_F) return test_unsupported(instance, "fmi3GetFloat32 of a non-Float32 variable");
        values[i] = o->f;
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float32 values[], size_t nValues) {
    Oscillator *o = instance;
    if (nValueReferences != nValues)
        return test_unsupported(instance, "fmi3SetFloat32 with nValues != nValueReferences");
    for (size_t i = 0; i < nValueReferences; i++) {
        if (valueReferences[i] != VR_F) return test_unsupported(instance, "fmi3SetFloat32 of a non-Float32 variable");
        o->f = values[i];
    }
    return fmi3OK;
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Int32 values[], size_t nValues) {
    Oscillator *o = instance;
    if (nValueReferences != nValues) return test_unsupported(instance, "fmi3GetInt32 with nValues != nValueReferences");
    for (size_t i = 0; i < nValueReferences; i++) {
        if (valueReferences[i] == VR_STEPS) values[i] = o->steps;
        else if (valueReferences[i] == VR_STOP_AFTER) values[i] = o->stop_after;
        else return test_unsupported(instance, "fmi3GetInt32 of a non-Int32 variable");
    }
    return fmi3OK;
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        const fmi3Int32 values[], size_t nValues) {
    Oscillator *o = instance;
    if (nValueReferences != nValues) return test_unsupported(instance, "fmi3SetInt32 with nValues != nValueReferences");
    for (size_t i = 0; i < nValueReferences; i++) {
        if (valueReferences[i] != VR_STOP_AFTER || o->base.mode == STEP)
            return test_unsupported(instance, "fmi3SetInt32 of other than the parameter stop_after");
        o->stop_after = values[i];
    }
    return fmi3OK;
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Boolean values[], size_t nValues) {
    Oscillator *o = instance;
    if (nValueReferences != nValues)
        return test_unsupported(instance, "fmi3GetBoolean with nValues != nValueReferences");
    for (size_t i = 0; i < nValueReferences; i++) {
        if (valueReferences[i] != VR_RISING)
            return test_unsupported(instance, "fmi3GetBoolean of a non-Boolean variable");
        values[i] = (o->base.mode == STEP || o->base.mode == TERMINATED ? o->x[1] : o->x0[1]) > 0.0;
    }
    return fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Boolean values[], size_t nValues) {
    (void)valueReferences; (void)nValueReferences; (void)values; (void)nValues;
    return test_unsupported(instance, "fmi3SetBoolean (the Boolean variable is an output)");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime) {
    Oscillator *o = instance;
    const double dt = communicationStepSize / SUBSTEPS, w2 = o->omega * o->omega, d = 2.0 * o->zeta * o->omega;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (o->base.mode != STEP) return test_unsupported(instance, "fmi3DoStep outside Step Mode");
    for (int i = 0; i < SUBSTEPS; i++) {
        o->x[1] += dt * (-w2 * o->x[0] - d * o->x[1] + o->u[1] + (double)o->f);
        o->x[0] += dt * (o->x[1] + o->u[0]);
    }
    o->steps += 1;
    o->base.time = currentCommunicationPoint + communicationStepSize;
    *eventHandlingNeeded = fmi3False;
    *earlyReturn = fmi3False;
    *terminateSimulation = o->stop_after > 0 && o->steps >= o->stop_after;
    *lastSuccessfulTime = o->base.time;
    return fmi3OK;
}
