/* SampledPI3: a sampled-data component for FMI 3.0 co-simulation with Event Mode, written by hand against the
 * standard's headers (fmpy ships them), the independent subject of tests/test_fmi3_clocks.py. A discrete PI
 * controller ticking on the time-based periodic input Clock `tick` (period T = `period`, first tick at the start
 * time plus `shift`): at tick k, in Event Mode (computed when a clocked output is got, or else in
 * fmi3UpdateDiscreteStates, as the standard's clocked partitions are),
 *     e_k = r_k - u(t_k),   I_k = I_{k-1} + T e_k,   y_k = kp e_k + ki I_k,   ticks = k + 1,
 * with r a clocked input (set in Event Mode only while `tick` is active) and y, ticks clocked outputs; between
 * ticks y is held (zero-order hold) and integrated in Step Mode, z(t) = integral of y from the start time.
 * A Binary parameter `tag` is summarized in the Int32 output tag_sum = sum over i of (i + 1) byte_i.
 * A periodic output Clock `slow` ticks every SLOW_INTERVAL from the start time plus SLOW_INTERVAL: the fmi3DoStep
 * that reaches a tick returns eventHandlingNeeded, and in that Event Mode the clocked output slow_ticks counts
 * it; a doStep before the event is handled, or across a tick, answers fmi3Error.
 * The FMU checks its importer: a tick set at another time than the one due, a doStep that crosses a tick or
 * starts at one not handled, a clocked input set while its clock is inactive, each answers fmi3Error. The model
 * description declares `tick` constant (intervalDecimal) or fixed (fmi3GetIntervalDecimal gives `period` after
 * initialization); an FMU state is a copy of the instance (fmi3_test_fmu.c); everything else (model exchange,
 * other types) answers fmi3Error
 * (tests/fmi3_test_fmu/fmi3_test_fmu.c, with what it shares with the oscillator). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../fmi3_test_fmu/fmi3_test_fmu.h"

enum { VR_TIME = 0, VR_TICK = 1, VR_KP = 2, VR_KI = 3, VR_PERIOD = 4, VR_U = 5, VR_R = 6, VR_Y = 7, VR_TICKS = 8,
       VR_Z = 9, VR_TAG = 10, VR_TAG_SUM = 11, VR_SHIFT = 12, VR_SLOW = 13, VR_SLOW_TICKS = 14 };
#define SLOW_INTERVAL 0.04 /* the output clock's intervalDecimal and shiftDecimal */
#define TAG_MAX 64

typedef struct {
    TestInstance base;
    double kp, ki, period, shift, u, r, y, integral, z;
    fmi3Int32 ticks, tag_sum, slow_ticks;
    fmi3Byte tag[TAG_MAX];
    size_t tag_size;
    fmi3Boolean active, computed, interval_reported, slow_active, slow_computed;
} Sampler;

static void start(void *fmu) {
    Sampler *s = fmu;
    s->kp = 2.0;
    s->ki = 5.0;
    s->period = 0.02;
    s->r = 1.0;
    s->tag[0] = 0x0a; s->tag[1] = 0x0b; s->tag[2] = 0x0c; /* its start value, 0a0b0c */
    s->tag_size = 3;
}

const TestModel test_model = {"SampledPI3", "{8d2b6f40-3c1e-4a57-9b0d-5e7f6a1c2b3d}", sizeof(Sampler),
                              fmi3True /* its clock ticks in Event Mode only */, start};

/* the time of tick k, computed from k (never accumulated) */
static double tick_time(const Sampler *s, fmi3Int32 k) { return s->base.start + s->shift + (double)k * s->period; }
static int same_time(double a, double b) { return fabs(a - b) <= 1e-9 * (1.0 + fabs(a) + fabs(b)); }

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    Sampler *s = instance;
    if (s->base.mode != INITIALIZATION)
        return test_unsupported(instance, "fmi3ExitInitializationMode outside Initialization");
    if (!(s->period > 0.0)) {
        test_log(s, fmi3Error, "SampledPI3: parameter period = %g: must be > 0", s->period);
        return fmi3Error;
    }
    s->tag_sum = 0;
    for (size_t i = 0; i < s->tag_size; i++) s->tag_sum += (fmi3Int32)((i + 1) * s->tag[i]);
    s->base.mode = EVENT; /* FMI 3.0: with eventModeUsed, co-simulation leaves initialization into Event Mode */
    return fmi3OK;
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    Sampler *s = instance;
    if (s->base.mode != STEP) return test_unsupported(instance, "fmi3EnterEventMode outside Step Mode");
    s->base.mode = EVENT;
    return fmi3OK;
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        const fmi3Clock values[]) {
    Sampler *s = instance;
    char text[160];
    if (s->base.mode != EVENT) return test_refuse(s, "fmi3SetClock outside Event Mode");
    for (size_t i = 0; i < nValueReferences; i++) {
        if (valueReferences[i] != VR_TICK) return test_refuse(s, "fmi3SetClock of a variable that is not a clock");
        if (!values[i]) continue;
        if (!same_time(s->base.time, tick_time(s, s->ticks))) {
            snprintf(text, sizeof text, "tick set at t = %.17g, but tick %d is due at t = %.17g", s->base.time,
                     (int)s->ticks, tick_time(s, s->ticks));
            return test_refuse(s, text);
        }
        s->active = fmi3True;
    }
    return fmi3OK;
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Clock values[]) {
    Sampler *s = instance;
    for (size_t i = 0; i < nValueReferences; i++) {
        if (valueReferences[i] == VR_TICK) values[i] = s->active;
        else if (valueReferences[i] == VR_SLOW) values[i] = s->slow_active;
        else return test_refuse(s, "fmi3GetClock of a variable that is not a clock");
    }
    return fmi3OK;
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[]) {
    Sampler *s = instance;
    for (size_t i = 0; i < nValueReferences; i++) {
        if (valueReferences[i] != VR_TICK)
            return test_refuse(s, "fmi3GetIntervalDecimal of a variable that is not a clock");
        intervals[i] = s->period;
        qualifiers[i] = s->interval_reported ? fmi3IntervalUnchanged : fmi3IntervalChanged;
    }
    s->interval_reported = fmi3True;
    return fmi3OK;
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, fmi3Float64 shifts[]) {
    Sampler *s = instance;
    for (size_t i = 0; i < nValueReferences; i++) {
        if (valueReferences[i] != VR_TICK)
            return test_refuse(s, "fmi3GetShiftDecimal of a variable that is not a clock");
        shifts[i] = s->shift;
    }
    return fmi3OK;
}

/* the clocked partitions of the active clocks, once per Event Mode */
static void compute(Sampler *s) {
    if (s->base.mode != EVENT) return;
    if (s->active && !s->computed) {
        const double e = s->r - s->u;
        s->integral += s->period * e;
        s->y = s->kp * e + s->ki * s->integral;
        s->ticks += 1;
        s->computed = fmi3True;
    }
    if (s->slow_active && !s->slow_computed) {
        s->slow_ticks += 1;
        s->slow_computed = fmi3True;
    }
}

static double slow_time(const Sampler *s, fmi3Int32 k) { return s->base.start + (double)(k + 1) * SLOW_INTERVAL; }

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    Sampler *s = instance;
    if (s->base.mode != EVENT) return test_refuse(s, "fmi3UpdateDiscreteStates outside Event Mode");
    compute(s);
    *discreteStatesNeedUpdate = fmi3False;
    *terminateSimulation = fmi3False;
    *nominalsOfContinuousStatesChanged = fmi3False;
    *valuesOfContinuousStatesChanged = fmi3False;
    *nextEventTimeDefined = fmi3False; /* an input clock: the importer knows when it ticks */
    *nextEventTime = 0.0;
    return fmi3OK;
}

fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    Sampler *s = instance;
    if (s->base.mode != EVENT) return test_unsupported(instance, "fmi3EnterStepMode outside Event Mode");
    s->active = s->computed = s->slow_active = s->slow_computed = fmi3False;
    s->base.mode = STEP;
    return fmi3OK;
}

static int is_parameter(fmi3ValueReference vr) {
    return vr == VR_KP || vr == VR_KI || vr == VR_PERIOD || vr == VR_SHIFT || vr == VR_TAG;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues) {
    Sampler *s = instance;
    if (nValueReferences != nValues) return test_refuse(s, "fmi3GetFloat64 with nValues != nValueReferences");
    for (size_t i = 0; i < nValueReferences; i++) {
        switch (valueReferences[i]) {
        case VR_TIME: values[i] = s->base.time; break;
        case VR_KP: values[i] = s->kp; break;
        case VR_KI: values[i] = s->ki; break;
        case VR_PERIOD: values[i] = s->period; break;
        case VR_SHIFT: values[i] = s->shift; break;
        case VR_U: values[i] = s->u; break;
        case VR_R: values[i] = s->r; break;
        case VR_Y: compute(s); values[i] = s->y; break;
        case VR_Z: values[i] = s->z; break;
        default: return test_refuse(s, "fmi3GetFloat64 of a value reference that is not a Float64");
        }
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[], size_t nValues) {
    Sampler *s = instance;
    if (nValueReferences != nValues) return test_refuse(s, "fmi3SetFloat64 with nValues != nValueReferences");
    for (size_t i = 0; i < nValueReferences; i++) {
        fmi3ValueReference vr = valueReferences[i];
        if (is_parameter(vr) && s->base.mode != INSTANTIATED && s->base.mode != INITIALIZATION)
            return test_refuse(s, "fmi3SetFloat64: a fixed parameter set after initialization");
        /* a clocked input changes only at its clock's ticks (its start value holds before the first) */
        if (vr == VR_R &&
            !(s->base.mode == INSTANTIATED || s->base.mode == INITIALIZATION || (s->base.mode == EVENT && s->active)))
            return test_refuse(s, "fmi3SetFloat64: the clocked input r set while its clock tick is inactive");
        switch (vr) {
        case VR_KP: s->kp = values[i]; break;
        case VR_KI: s->ki = values[i]; break;
        case VR_PERIOD: s->period = values[i]; break;
        case VR_SHIFT: s->shift = values[i]; break;
        case VR_U: s->u = values[i]; break;
        case VR_R: s->r = values[i]; break;
        default: return test_refuse(s, "fmi3SetFloat64 of a value reference that cannot be set");
        }
    }
    return fmi3OK;
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Int32 values[], size_t nValues) {
    Sampler *s = instance;
    if (nValueReferences != nValues) return test_refuse(s, "fmi3GetInt32 with nValues != nValueReferences");
    for (size_t i = 0; i < nValueReferences; i++) {
        if (valueReferences[i] == VR_TICKS) { compute(s); values[i] = s->ticks; }
        else if (valueReferences[i] == VR_SLOW_TICKS) { compute(s); values[i] = s->slow_ticks; }
        else if (valueReferences[i] == VR_TAG_SUM) values[i] = s->tag_sum;
        else return test_refuse(s, "fmi3GetInt32 of a value reference that is not an Int32");
    }
    return fmi3OK;
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         const size_t valueSizes[], const fmi3Binary values[], size_t nValues) {
    Sampler *s = instance;
    if (nValueReferences != nValues) return test_refuse(s, "fmi3SetBinary with nValues != nValueReferences");
    for (size_t i = 0; i < nValueReferences; i++) {
        if (valueReferences[i] != VR_TAG || (s->base.mode != INSTANTIATED && s->base.mode != INITIALIZATION))
            return test_refuse(s, "fmi3SetBinary of other than the parameter tag before initialization ends");
        if (valueSizes[i] > TAG_MAX) return test_refuse(s, "fmi3SetBinary: tag holds at most 64 bytes");
        memcpy(s->tag, values[i], valueSizes[i]);
        s->tag_size = valueSizes[i];
    }
    return fmi3OK;
}

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         size_t valueSizes[], fmi3Binary values[], size_t nValues) {
    Sampler *s = instance;
    if (nValueReferences != nValues) return test_refuse(s, "fmi3GetBinary with nValues != nValueReferences");
    for (size_t i = 0; i < nValueReferences; i++) {
        if (valueReferences[i] != VR_TAG) return test_refuse(s, "fmi3GetBinary of other than tag");
        valueSizes[i] = s->tag_size;
        values[i] = s->tag;
    }
    return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime) {
    Sampler *s = instance;
    const double due = tick_time(s, s->ticks), end = currentCommunicationPoint + communicationStepSize;
    double slow_due;
    char text[200];
    (void)noSetFMUStatePriorToCurrentPoint;
    if (s->base.mode != STEP) return test_unsupported(instance, "fmi3DoStep outside Step Mode");
    if (same_time(currentCommunicationPoint, due) || currentCommunicationPoint > due) {
        snprintf(text, sizeof text, "fmi3DoStep from t = %.17g: tick %d due at t = %.17g was not handled",
                 currentCommunicationPoint, (int)s->ticks, due);
        return test_refuse(s, text);
    }
    if (end > due && !same_time(end, due)) {
        snprintf(text, sizeof text, "fmi3DoStep from t = %.17g to %.17g crosses tick %d at t = %.17g",
                 currentCommunicationPoint, end, (int)s->ticks, due);
        return test_refuse(s, text);
    }
    if (s->slow_active)
        return test_refuse(s, "fmi3DoStep before the event it asked for (eventHandlingNeeded) was handled");
    slow_due = slow_time(s, s->slow_ticks);
    if (end > slow_due && !same_time(end, slow_due)) {
        snprintf(text, sizeof text, "fmi3DoStep from t = %.17g to %.17g crosses output clock tick %d at t = %.17g",
                 currentCommunicationPoint, end, (int)s->slow_ticks, slow_due);
        return test_refuse(s, text);
    }
    s->z += communicationStepSize * s->y; /* y is held between ticks: z is its exact integral */
    s->base.time = end;
    /* the output clock ticks at the end of this step: the importer is to enter Event Mode there */
    s->slow_active = *eventHandlingNeeded = same_time(end, slow_due);
    *earlyReturn = fmi3False;
    *terminateSimulation = fmi3False;
    *lastSuccessfulTime = s->base.time;
    return fmi3OK;
}
