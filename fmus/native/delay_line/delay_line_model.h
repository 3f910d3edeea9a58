/* DelayLine's model, without FMI: up to 16 signals delayed by `delay` seconds, exactly on the step grid; the
 * FMI 2.0 (fmi2_delay_line.c) and FMI 3.0 (fmi3_delay_line.c) wrappers call it.
 *
 * The step h is fixed by the first step and `delay` must be d * h for an integer d >= 1. The input held at a
 * step from t_k is the sample u_k; after that step the output is y(t_{k+1}) = u_{k+1-d}, or the initial value
 * while k+1-d < 0. So a host that sets inputs at t_k and then steps (Jacobi) sees at y exactly the input of
 * `delay` seconds earlier. The output has no direct feedthrough; only before the first step is y computed from
 * the current u, when hold_first_sample makes u_0 the initial value.
 *
 * A function that can refuse returns 1, or 0 with the one-line reason in error (the wrapper logs it after the
 * model's name). Memory comes from the wrapper's allocator (FMI 2's callbacks, calloc for FMI 3).
 */
#ifndef DELAY_LINE_MODEL_H
#define DELAY_LINE_MODEL_H

#include <stddef.h>
#include <stdint.h>

#define DELAY_LINE_MAX_WIDTH 16
/* The samples of the longest delay line we agree to hold: 2^27 doubles, 1 GiB. */
#define DELAY_LINE_MAX_SAMPLES ((size_t)1 << 27)

/* Everything that an FMU state holds besides the samples; plain values, so a state is a memcpy. */
typedef struct {
    int32_t n;
    int32_t hold_first_sample;
    double delay;
    double initial[DELAY_LINE_MAX_WIDTH];
    double u[DELAY_LINE_MAX_WIDTH];
    double y[DELAY_LINE_MAX_WIDTH]; /* valid once steps_done > 0 */
    int phase;                      /* the wrapper's FMI phase, kept here so that an FMU state restores it */
    double time;                    /* the communication point after the last step */
    double step_size;               /* h of the first step; 0 before it */
    uint64_t delay_steps;           /* d */
    uint64_t steps_done;            /* k of the next step */
} DelayLineValues;

/* The last d inputs, slot k % d holding u_k: samples[slot * n + i]. */
typedef struct {
    double *samples;
    size_t n_samples; /* d * n once stepping, else 0 */
} DelayLineSamples;

/* An FMU state: the values and a copy of the samples. */
typedef struct {
    DelayLineValues v;
    DelayLineSamples s;
} DelayLineState;

typedef struct {
    void *(*allocate)(size_t count, size_t size); /* zeroed, as calloc */
    void (*release)(void *memory);
} DelayLineMemory;

/* The start values of the model description (phase 0). */
void delay_line_defaults(DelayLineValues *v);

/* y[i] (0-based) as the host reads it: 0 beyond n, the initial output until the first step. */
double delay_line_output(const DelayLineValues *v, int i);

/* The parameter checks of a set (before initialization): n in 1..16, delay >= 0 and finite. */
int delay_line_check_width(int32_t n, char *error, size_t size);
int delay_line_check_delay(double delay, char *error, size_t size);

/* One step from t with step size h (`do_step` names the FMI function in the refusals): the first fixes the
 * grid and allocates the line. */
int delay_line_step(DelayLineValues *v, DelayLineSamples *s, const DelayLineMemory *memory, double t, double h,
                    const char *do_step, char *error, size_t size);

void delay_line_free_samples(DelayLineSamples *s, const DelayLineMemory *memory);

/* `to` becomes a copy of `from` (its buffer reused when it has the right size): storing and restoring a state. */
int delay_line_copy(DelayLineValues *to_v, DelayLineSamples *to_s, const DelayLineValues *from_v,
                    const DelayLineSamples *from_s, const DelayLineMemory *memory, char *error, size_t size);

/* The serialized form: a header, the values, then the samples; read back only by this same binary. */
size_t delay_line_serialized_size(const DelayLineState *state);
int delay_line_serialize(const DelayLineState *state, uint8_t *bytes, size_t size, const char *function,
                         char *error, size_t error_size);
/* A fresh state (allocated) from `size` bytes, or NULL with the reason in error. */
DelayLineState *delay_line_deserialize(const uint8_t *bytes, size_t size, int max_phase,
                                       const DelayLineMemory *memory, const char *function, char *error,
                                       size_t error_size);
void delay_line_free_state(DelayLineState *state, const DelayLineMemory *memory);

#endif
