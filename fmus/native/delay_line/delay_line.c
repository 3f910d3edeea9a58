/* DelayLine: an FMI 2.0 co-simulation FMU that delays up to 16 Real signals by `delay` seconds, exactly on its
 * step grid (see modelDescription.xml and the README, section "The FMUs").
 *
 * The step h is fixed by the first fmi2DoStep and `delay` must be d * h for an integer d >= 1. The input set
 * before fmi2DoStep(t_k, h) is the sample u_k; after that step the output is y(t_{k+1}) = u_{k+1-d}, or the
 * initial value while k+1-d < 0. So a host that sets inputs at t_k and then steps (Jacobi) sees at y exactly
 * the input of `delay` seconds earlier. The output has no direct feedthrough; only before the first step (in
 * Initialization Mode too) is y computed from the current u, when hold_first_sample makes u_0 the initial value.
 *
 * Written for this project against the FMI 2.0 headers; compiled by orchestrator/build.py.
 */
#include <math.h>
#include <stdint.h>

#define MODEL "DelayLine"
#include "qcs_fmi2_common.h"

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define DELAY_LINE_GUID "{5f0c2a8e-7d1b-4c3e-9a61-d1e7a0b4c916}"

#define MAX_WIDTH 16
/* Relative tolerance of "delay is a multiple of h" and "h is the first step size": a decimal delay and step
 * (0.2 and 0.001) are rarely exact multiples in binary. */
#define GRID_RTOL 1e-9
/* The samples of the longest delay line we agree to hold: 2^27 doubles, 1 GiB. */
#define MAX_SAMPLES ((size_t)1 << 27)

/* Value references, as in modelDescription.xml: unique across types, so no host can confuse them. */
#define VR_N 1
#define VR_HOLD_FIRST_SAMPLE 2
#define VR_DELAY 3
#define VR_INITIAL 100 /* initial[i] is VR_INITIAL + i, i = 1..16 */
#define VR_U 200       /* u[i] */
#define VR_Y 300       /* y[i] */

/* Everything that an FMU state holds besides the samples; plain values, so a state is a memcpy. */
typedef struct {
    fmi2Integer n;
    fmi2Boolean hold_first_sample;
    fmi2Real delay;
    fmi2Real initial[MAX_WIDTH];
    fmi2Real u[MAX_WIDTH];
    fmi2Real y[MAX_WIDTH];  /* valid once steps_done > 0 */
    Phase phase;
    fmi2Real time;
    fmi2Real step_size;     /* h of the first fmi2DoStep; 0 before it */
    uint64_t delay_steps;   /* d */
    uint64_t steps_done;    /* k of the next fmi2DoStep */
} Values;

typedef struct {
    Values v;
    fmi2Real *samples; /* the last d inputs, slot k % d holding u_k: samples[slot * n + i] */
    size_t n_samples;  /* d * n once stepping, else 0 */
    fmi2CallbackFunctions callbacks;
    char *instance_name;
    fmi2Boolean logging_on;
} Instance;

typedef struct {
    Values v;
    fmi2Real *samples;
    size_t n_samples;
} State;

/* The serialized form: this header, the Values, then the samples. Read back only by this same binary. */
#define STATE_MAGIC 0x314c4451u /* "QDL1" */
typedef struct {
    uint32_t magic;
    uint32_t values_size;
    uint64_t n_samples;
} StateHeader;


static void set_defaults(Values *v) {
    memset(v, 0, sizeof *v);
    v->n = 1;
    v->hold_first_sample = fmi2True;
    v->delay = 0.1;
    v->phase = INSTANTIATED;
}

/* The output until the first delayed sample arrives. */
static fmi2Real initial_output(const Values *v, int i) {
    if (i >= v->n) return 0.0;
    return v->hold_first_sample ? v->u[i] : v->initial[i];
}

static fmi2Real output(const Values *v, int i) {
    if (i >= v->n) return 0.0;
    return v->steps_done > 0 ? v->y[i] : initial_output(v, i);
}

static void free_samples(Instance *inst) {
    if (inst->samples) inst->callbacks.freeMemory(inst->samples);
    inst->samples = NULL;
    inst->n_samples = 0;
}

/* ------------------------------------------------------------------------------------------- instance */
static void init_instance(Instance *inst) {
    inst->samples = NULL;
    inst->n_samples = 0;
    set_defaults(&inst->v);
}

QCS_FMI2_INSTANCE_FUNCTIONS(DELAY_LINE_GUID, init_instance, free_samples)

QCS_FMI2_SETUP_AND_TERMINATE()

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2EnterInitializationMode", IN(INSTANTIATED))) return fmi2Error;
    inst->v.phase = INITIALIZATION;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2ExitInitializationMode", IN(INITIALIZATION))) return fmi2Error;
    inst->v.phase = STEPPING;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    free_samples(inst);
    set_defaults(&inst->v);
    return fmi2OK;
}

/* ------------------------------------------------------------------------------------------- values */
static int element(fmi2ValueReference vr, fmi2ValueReference base) {
    return vr > base && vr <= base + MAX_WIDTH ? (int)(vr - base - 1) : -1;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2GetReal", ANY_PHASE)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        int i;
        if (vr[j] == VR_DELAY) value[j] = inst->v.delay;
        else if ((i = element(vr[j], VR_INITIAL)) >= 0) value[j] = inst->v.initial[i];
        else if ((i = element(vr[j], VR_U)) >= 0) value[j] = inst->v.u[i];
        else if ((i = element(vr[j], VR_Y)) >= 0) value[j] = output(&inst->v, i);
        else {
            log_error(inst, "DelayLine: fmi2GetReal: no Real variable has value reference %u", vr[j]);
            return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2SetReal", BEFORE_STEPPING | IN(STEPPING))) return fmi2Error;
    /* Check everything first: a refused call changes nothing. */
    for (size_t j = 0; j < nvr; j++) {
        if (element(vr[j], VR_U) >= 0) continue;
        if (vr[j] != VR_DELAY && element(vr[j], VR_INITIAL) < 0) {
            log_error(inst, "DelayLine: fmi2SetReal: no Real input or parameter has value reference %u", vr[j]);
            return fmi2Error;
        }
        if (inst->v.phase == STEPPING) {
            log_error(inst, "DelayLine: the parameters delay and initial[] are fixed after initialization");
            return fmi2Error;
        }
        if (vr[j] == VR_DELAY && !(value[j] >= 0.0 && isfinite(value[j]))) {
            log_error(inst, "DelayLine: parameter delay = %g s: must be >= 0 and finite", value[j]);
            return fmi2Error;
        }
    }
    for (size_t j = 0; j < nvr; j++) {
        int i;
        if ((i = element(vr[j], VR_U)) >= 0) inst->v.u[i] = value[j];
        else if ((i = element(vr[j], VR_INITIAL)) >= 0) inst->v.initial[i] = value[j];
        else inst->v.delay = value[j];
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2GetInteger", ANY_PHASE)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] != VR_N) {
            log_error(inst, "DelayLine: fmi2GetInteger: no Integer variable has value reference %u", vr[j]);
            return fmi2Error;
        }
        value[j] = inst->v.n;
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2SetInteger (parameter n)", BEFORE_STEPPING)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] != VR_N) {
            log_error(inst, "DelayLine: fmi2SetInteger: no Integer parameter has value reference %u", vr[j]);
            return fmi2Error;
        }
        if (value[j] < 1 || value[j] > MAX_WIDTH) {
            log_error(inst, "DelayLine: parameter n = %d: must be in 1..%d", (int)value[j], MAX_WIDTH);
            return fmi2Error;
        }
    }
    for (size_t j = 0; j < nvr; j++) inst->v.n = value[j];
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2GetBoolean", ANY_PHASE)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] != VR_HOLD_FIRST_SAMPLE) {
            log_error(inst, "DelayLine: fmi2GetBoolean: no Boolean variable has value reference %u", vr[j]);
            return fmi2Error;
        }
        value[j] = inst->v.hold_first_sample;
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2SetBoolean (parameter hold_first_sample)", BEFORE_STEPPING))
        return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] != VR_HOLD_FIRST_SAMPLE) {
            log_error(inst, "DelayLine: fmi2SetBoolean: no Boolean parameter has value reference %u", vr[j]);
            return fmi2Error;
        }
    }
    for (size_t j = 0; j < nvr; j++) inst->v.hold_first_sample = value[j] ? fmi2True : fmi2False;
    return fmi2OK;
}

QCS_FMI2_NO_VARIABLES(String)

/* ------------------------------------------------------------------------------------------- stepping */
/* d for the first step size h, or 0 (logged) when delay is not a positive multiple of h. */
static uint64_t delay_steps(Instance *inst, fmi2Real h) {
    const fmi2Real ratio = inst->v.delay / h;
    const fmi2Real d = nearbyint(ratio);
    if (!(d >= 1.0) || fabs(ratio - d) > GRID_RTOL * ratio) {
        log_error(inst, "DelayLine: delay = %.15g s is not a positive multiple of the step size %.15g s (the "
                  "first fmi2DoStep sets the grid; delay / step = %.15g)", inst->v.delay, h, ratio);
        return 0;
    }
    if (d * inst->v.n > (fmi2Real)MAX_SAMPLES) {
        log_error(inst, "DelayLine: delay = %.15g s at step size %.15g s is %.15g steps of %d signals: more than "
                  "the %zu samples a DelayLine holds", inst->v.delay, h, d, (int)inst->v.n, MAX_SAMPLES);
        return 0;
    }
    return (uint64_t)d;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2DoStep", IN(STEPPING))) return fmi2Error;
    Values *v = &inst->v;
    const fmi2Real h = communicationStepSize;
    const size_t n = (size_t)v->n;
    if (!(h > 0.0)) {
        log_error(inst, "DelayLine: fmi2DoStep with step size %.15g s: must be > 0", h);
        return fmi2Error;
    }
    if (v->steps_done == 0) {
        const uint64_t d = delay_steps(inst, h);
        if (d == 0) return fmi2Error;
        fmi2Real *samples = inst->callbacks.allocateMemory((size_t)d * n, sizeof(fmi2Real));
        if (!samples) {
            log_error(inst, "DelayLine: cannot allocate %zu samples for delay = %.15g s at step size %.15g s",
                      (size_t)d * n, v->delay, h);
            return fmi2Error;
        }
        free_samples(inst);
        inst->samples = samples;
        inst->n_samples = (size_t)d * n;
        for (size_t slot = 0; slot < d; slot++)
            for (size_t i = 0; i < n; i++) samples[slot * n + i] = initial_output(v, (int)i);
        v->step_size = h;
        v->delay_steps = d;
    } else if (fabs(h - v->step_size) > GRID_RTOL * v->step_size) {
        log_error(inst, "DelayLine: fmi2DoStep with step size %.15g s, but the first step was %.15g s (the delay "
                  "line's grid)", h, v->step_size);
        return fmi2Error;
    }
    const uint64_t d = v->delay_steps;
    const size_t write_slot = (size_t)(v->steps_done % d);
    const size_t read_slot = (size_t)((v->steps_done + 1) % d); /* holds u_{k+1-d}, or the initial value */
    for (size_t i = 0; i < n; i++) inst->samples[write_slot * n + i] = v->u[i];
    for (size_t i = 0; i < n; i++) v->y[i] = inst->samples[read_slot * n + i];
    v->steps_done++;
    v->time = currentCommunicationPoint + h;
    return fmi2OK;
}

QCS_FMI2_NO_DERIVATIVES()

QCS_FMI2_STATUS_FUNCTIONS(QCS_NEVER) /* a delay line never asks to stop */

/* ------------------------------------------------------------------------------------------- FMU state */
/* Copy the instance into a state (reusing its sample buffer when it has the right size). */
static fmi2Status store_state(Instance *inst, State *state) {
    if (state->n_samples != inst->n_samples) {
        if (state->samples) inst->callbacks.freeMemory(state->samples);
        state->samples = NULL;
        state->n_samples = 0;
        if (inst->n_samples) {
            state->samples = inst->callbacks.allocateMemory(inst->n_samples, sizeof(fmi2Real));
            if (!state->samples) {
                log_error(inst, "DelayLine: cannot allocate an FMU state of %zu samples", inst->n_samples);
                return fmi2Error;
            }
        }
        state->n_samples = inst->n_samples;
    }
    state->v = inst->v;
    if (inst->n_samples) memcpy(state->samples, inst->samples, inst->n_samples * sizeof(fmi2Real));
    return fmi2OK;
}

static fmi2Status restore_state(Instance *inst, const Values *v, const fmi2Real *samples, size_t n_samples) {
    if (n_samples != inst->n_samples) {
        fmi2Real *buffer = NULL;
        if (n_samples) {
            buffer = inst->callbacks.allocateMemory(n_samples, sizeof(fmi2Real));
            if (!buffer) {
                log_error(inst, "DelayLine: cannot allocate %zu samples to restore an FMU state", n_samples);
                return fmi2Error;
            }
        }
        free_samples(inst);
        inst->samples = buffer;
        inst->n_samples = n_samples;
    }
    inst->v = *v;
    if (n_samples) memcpy(inst->samples, samples, n_samples * sizeof(fmi2Real));
    return fmi2OK;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    Instance *inst = c;
    if (!inst || !FMUstate) return fmi2Error;
    State *state = *FMUstate;
    if (!state) {
        state = inst->callbacks.allocateMemory(1, sizeof(State));
        if (!state) {
            log_error(inst, "DelayLine: cannot allocate an FMU state");
            return fmi2Error;
        }
    }
    if (store_state(inst, state) != fmi2OK) {
        if (!*FMUstate) {
            if (state->samples) inst->callbacks.freeMemory(state->samples);
            inst->callbacks.freeMemory(state);
        }
        return fmi2Error;
    }
    *FMUstate = state;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    const State *state = FMUstate;
    if (!state) {
        log_error(inst, "DelayLine: fmi2SetFMUstate with a null state");
        return fmi2Error;
    }
    return restore_state(inst, &state->v, state->samples, state->n_samples);
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    Instance *inst = c;
    if (!inst || !FMUstate) return fmi2Error;
    State *state = *FMUstate;
    if (state) {
        if (state->samples) inst->callbacks.freeMemory(state->samples);
        inst->callbacks.freeMemory(state);
    }
    *FMUstate = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    const State *state = FMUstate;
    if (!c || !state || !size) return fmi2Error;
    *size = sizeof(StateHeader) + sizeof(Values) + state->n_samples * sizeof(fmi2Real);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size) {
    Instance *inst = c;
    const State *state = FMUstate;
    if (!inst || !state) return fmi2Error;
    const size_t needed = sizeof(StateHeader) + sizeof(Values) + state->n_samples * sizeof(fmi2Real);
    if (size < needed) {
        log_error(inst, "DelayLine: fmi2SerializeFMUstate: %zu bytes given, the state needs %zu", size, needed);
        return fmi2Error;
    }
    const StateHeader header = {STATE_MAGIC, (uint32_t)sizeof(Values), (uint64_t)state->n_samples};
    memcpy(serializedState, &header, sizeof header);
    memcpy(serializedState + sizeof header, &state->v, sizeof(Values));
    if (state->n_samples)
        memcpy(serializedState + sizeof header + sizeof(Values), state->samples,
               state->n_samples * sizeof(fmi2Real));
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate) {
    Instance *inst = c;
    if (!inst || !FMUstate) return fmi2Error;
    StateHeader header;
    if (size < sizeof header) {
        log_error(inst, "DelayLine: fmi2DeSerializeFMUstate: %zu bytes are not a DelayLine state", size);
        return fmi2Error;
    }
    memcpy(&header, serializedState, sizeof header);
    if (header.magic != STATE_MAGIC || header.values_size != sizeof(Values) || header.n_samples > MAX_SAMPLES ||
        size != sizeof header + sizeof(Values) + header.n_samples * sizeof(fmi2Real)) {
        log_error(inst, "DelayLine: fmi2DeSerializeFMUstate: %zu bytes are not a state of this DelayLine binary",
                  size);
        return fmi2Error;
    }
    Values v;
    memcpy(&v, serializedState + sizeof header, sizeof v);
    if (v.n < 1 || v.n > MAX_WIDTH || (unsigned)v.phase > TERMINATED ||
        (v.steps_done > 0 && header.n_samples != v.delay_steps * (uint64_t)v.n)) {
        log_error(inst, "DelayLine: fmi2DeSerializeFMUstate: the state is inconsistent");
        return fmi2Error;
    }
    /* Deserialize into a fresh state, then put it where the host asked. */
    State *state = inst->callbacks.allocateMemory(1, sizeof(State));
    if (!state) return fmi2Error;
    state->v = v;
    state->n_samples = (size_t)header.n_samples;
    if (state->n_samples) {
        state->samples = inst->callbacks.allocateMemory(state->n_samples, sizeof(fmi2Real));
        if (!state->samples) {
            inst->callbacks.freeMemory(state);
            log_error(inst, "DelayLine: cannot allocate %zu samples to deserialize an FMU state", state->n_samples);
            return fmi2Error;
        }
        memcpy(state->samples, serializedState + sizeof header + sizeof(Values),
               state->n_samples * sizeof(fmi2Real));
    }
    if (*FMUstate) fmi2FreeFMUstate(c, FMUstate);
    *FMUstate = state;
    return fmi2OK;
}
