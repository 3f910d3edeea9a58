/* DelayLine's model (see delay_line_model.h): the delay line on its step grid and its FMU state, without FMI. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "delay_line_model.h"

/* Relative tolerance of "delay is a multiple of h" and "h is the first step size": a decimal delay and step
 * (0.2 and 0.001) are rarely exact multiples in binary. */
#define GRID_RTOL 1e-9

void delay_line_defaults(DelayLineValues *v) {
    memset(v, 0, sizeof *v);
    v->n = 1;
    v->hold_first_sample = 1;
    v->delay = 0.1;
}

/* The output until the first delayed sample arrives. */
static double initial_output(const DelayLineValues *v, int i) {
    if (i >= v->n) return 0.0;
    return v->hold_first_sample ? v->u[i] : v->initial[i];
}

double delay_line_output(const DelayLineValues *v, int i) {
    if (i >= v->n) return 0.0;
    return v->steps_done > 0 ? v->y[i] : initial_output(v, i);
}

int delay_line_check_width(int32_t n, char *error, size_t size) {
    if (n >= 1 && n <= DELAY_LINE_MAX_WIDTH) return 1;
    snprintf(error, size, "parameter n = %d: must be in 1..%d", (int)n, DELAY_LINE_MAX_WIDTH);
    return 0;
}

int delay_line_check_delay(double delay, char *error, size_t size) {
    if (delay >= 0.0 && isfinite(delay)) return 1;
    snprintf(error, size, "parameter delay = %g s: must be >= 0 and finite", delay);
    return 0;
}

void delay_line_free_samples(DelayLineSamples *s, const DelayLineMemory *memory) {
    if (s->samples) memory->release(s->samples);
    s->samples = NULL;
    s->n_samples = 0;
}

/* d for the first step size h, or 0 (the reason in error) when delay is not a positive multiple of h. */
static uint64_t delay_steps(const DelayLineValues *v, double h, const char *do_step, char *error, size_t size) {
    const double ratio = v->delay / h;
    const double d = nearbyint(ratio);
    if (!(d >= 1.0) || fabs(ratio - d) > GRID_RTOL * ratio) {
        snprintf(error, size, "delay = %.15g s is not a positive multiple of the step size %.15g s (the first %s "
                 "sets the grid; delay / step = %.15g)", v->delay, h, do_step, ratio);
        return 0;
    }
    if (d * v->n > (double)DELAY_LINE_MAX_SAMPLES) {
        snprintf(error, size, "delay = %.15g s at step size %.15g s is %.15g steps of %d signals: more than the %zu "
                 "samples a DelayLine holds", v->delay, h, d, (int)v->n, DELAY_LINE_MAX_SAMPLES);
        return 0;
    }
    return (uint64_t)d;
}

int delay_line_step(DelayLineValues *v, DelayLineSamples *s, const DelayLineMemory *memory, double t, double h,
                    const char *do_step, char *error, size_t size) {
    const size_t n = (size_t)v->n;
    if (!(h > 0.0)) {
        snprintf(error, size, "%s with step size %.15g s: must be > 0", do_step, h);
        return 0;
    }
    if (v->steps_done == 0) {
        const uint64_t d = delay_steps(v, h, do_step, error, size);
        if (d == 0) return 0;
        double *samples = memory->allocate((size_t)d * n, sizeof(double));
        if (!samples) {
            snprintf(error, size, "cannot allocate %zu samples for delay = %.15g s at step size %.15g s",
                     (size_t)d * n, v->delay, h);
            return 0;
        }
        delay_line_free_samples(s, memory);
        s->samples = samples;
        s->n_samples = (size_t)d * n;
        for (size_t slot = 0; slot < d; slot++)
            for (size_t i = 0; i < n; i++) samples[slot * n + i] = initial_output(v, (int)i);
        v->step_size = h;
        v->delay_steps = d;
    } else if (fabs(h - v->step_size) > GRID_RTOL * v->step_size) {
        snprintf(error, size, "%s with step size %.15g s, but the first step was %.15g s (the delay line's grid)",
                 do_step, h, v->step_size);
        return 0;
    }
    const uint64_t d = v->delay_steps;
    const size_t write_slot = (size_t)(v->steps_done % d);
    const size_t read_slot = (size_t)((v->steps_done + 1) % d); /* holds u_{k+1-d}, or the initial value */
    for (size_t i = 0; i < n; i++) s->samples[write_slot * n + i] = v->u[i];
    for (size_t i = 0; i < n; i++) v->y[i] = s->samples[read_slot * n + i];
    v->steps_done++;
    v->time = t + h;
    return 1;
}

int delay_line_copy(DelayLineValues *to_v, DelayLineSamples *to_s, const DelayLineValues *from_v,
                    const DelayLineSamples *from_s, const DelayLineMemory *memory, char *error, size_t size) {
    if (to_s->n_samples != from_s->n_samples) {
        double *buffer = NULL;
        if (from_s->n_samples) {
            buffer = memory->allocate(from_s->n_samples, sizeof(double));
            if (!buffer) {
                snprintf(error, size, "cannot allocate an FMU state of %zu samples", from_s->n_samples);
                return 0;
            }
        }
        delay_line_free_samples(to_s, memory);
        to_s->samples = buffer;
        to_s->n_samples = from_s->n_samples;
    }
    *to_v = *from_v;
    if (from_s->n_samples) memcpy(to_s->samples, from_s->samples, from_s->n_samples * sizeof(double));
    return 1;
}

#define STATE_MAGIC 0x314c4451u /* "QDL1" */
typedef struct {
    uint32_t magic;
    uint32_t values_size;
    uint64_t n_samples;
} StateHeader;

size_t delay_line_serialized_size(const DelayLineState *state) {
    return sizeof(StateHeader) + sizeof(DelayLineValues) + state->s.n_samples * sizeof(double);
}

int delay_line_serialize(const DelayLineState *state, uint8_t *bytes, size_t size, const char *function,
                         char *error, size_t error_size) {
    const size_t needed = delay_line_serialized_size(state);
    if (size < needed) {
        snprintf(error, error_size, "%s: %zu bytes given, the state needs %zu", function, size, needed);
        return 0;
    }
    const StateHeader header = {STATE_MAGIC, (uint32_t)sizeof(DelayLineValues), (uint64_t)state->s.n_samples};
    memcpy(bytes, &header, sizeof header);
    memcpy(bytes + sizeof header, &state->v, sizeof(DelayLineValues));
    if (state->s.n_samples)
        memcpy(bytes + sizeof header + sizeof(DelayLineValues), state->s.samples, state->s.n_samples * sizeof(double));
    return 1;
}

DelayLineState *delay_line_deserialize(const uint8_t *bytes, size_t size, int max_phase,
                                       const DelayLineMemory *memory, const char *function, char *error,
                                       size_t error_size) {
    StateHeader header;
    if (size < sizeof header) {
        snprintf(error, error_size, "%s: %zu bytes are not a DelayLine state", function, size);
        return NULL;
    }
    memcpy(&header, bytes, sizeof header);
    if (header.magic != STATE_MAGIC || header.values_size != sizeof(DelayLineValues) ||
        header.n_samples > DELAY_LINE_MAX_SAMPLES ||
        size != sizeof header + sizeof(DelayLineValues) + header.n_samples * sizeof(double)) {
        snprintf(error, error_size, "%s: %zu bytes are not a state of this DelayLine binary", function, size);
        return NULL;
    }
    DelayLineValues v;
    memcpy(&v, bytes + sizeof header, sizeof v);
    if (v.n < 1 || v.n > DELAY_LINE_MAX_WIDTH || v.phase < 0 || v.phase > max_phase ||
        (v.steps_done > 0 && header.n_samples != v.delay_steps * (uint64_t)v.n)) {
        snprintf(error, error_size, "%s: the state is inconsistent", function);
        return NULL;
    }
    DelayLineState *state = memory->allocate(1, sizeof(DelayLineState));
    if (!state) {
        snprintf(error, error_size, "%s: cannot allocate an FMU state", function);
        return NULL;
    }
    state->v = v;
    state->s.n_samples = (size_t)header.n_samples;
    if (state->s.n_samples) {
        state->s.samples = memory->allocate(state->s.n_samples, sizeof(double));
        if (!state->s.samples) {
            memory->release(state);
            snprintf(error, error_size, "cannot allocate %zu samples to deserialize an FMU state",
                     (size_t)header.n_samples);
            return NULL;
        }
        memcpy(state->s.samples, bytes + sizeof header + sizeof(DelayLineValues), state->s.n_samples * sizeof(double));
    }
    return state;
}

void delay_line_free_state(DelayLineState *state, const DelayLineMemory *memory) {
    if (!state) return;
    delay_line_free_samples(&state->s, memory);
    memory->release(state);
}
