/* What DelayLine's FMI 2 and FMI 3 wrappers (fmi2_delay_line.c, fmi3_delay_line.c) share, included by each after
 * its Instance (`Values v`, `DelayLineSamples line` and qcs_log's FMI 2 callbacks): a fresh instance, and the FMU
 * state (the values and a copy of the samples) with its refusals, as 1 or 0 (the refusal logged) for the
 * wrapper's status. */
#ifndef DELAY_LINE_FMU_H
#define DELAY_LINE_FMU_H

#include "delay_line_model.h"

#define MEMORY(inst) (&(const DelayLineMemory){(inst)->callbacks.allocateMemory, (inst)->callbacks.freeMemory})

/* A refusal of the model, logged after the model's name: 0. */
static int refused(Instance *inst, const char *error) {
    log_error(inst, MODEL ": %s", error);
    return 0;
}

static void init_instance(Instance *inst) {
    inst->line.samples = NULL;
    inst->line.n_samples = 0;
    delay_line_defaults(&inst->v);
    inst->v.phase = INSTANTIATED;
}

static void free_samples(Instance *inst) { delay_line_free_samples(&inst->line, MEMORY(inst)); }

static void reset_instance(Instance *inst) {
    free_samples(inst);
    init_instance(inst);
}

/* The instance into *state (allocated when NULL). */
static int get_state(Instance *inst, void **state) {
    DelayLineState *into = *state ? *state : inst->callbacks.allocateMemory(1, sizeof(DelayLineState));
    char error[256];
    if (!into) return refused(inst, "cannot allocate an FMU state");
    if (!delay_line_copy(&into->v, &into->s, &inst->v, &inst->line, MEMORY(inst), error, sizeof error)) {
        if (!*state) delay_line_free_state(into, MEMORY(inst));
        return refused(inst, error);
    }
    *state = into;
    return 1;
}

static int set_state(Instance *inst, const DelayLineState *state, const char *function) {
    char error[256];
    if (!state) {
        snprintf(error, sizeof error, "%s with a null state", function);
        return refused(inst, error);
    }
    if (!delay_line_copy(&inst->v, &inst->line, &state->v, &state->s, MEMORY(inst), error, sizeof error))
        return refused(inst, error);
    return 1;
}

static void free_state(Instance *inst, void **state) {
    delay_line_free_state(*state, MEMORY(inst));
    *state = NULL;
}

static int serialize_state(Instance *inst, const DelayLineState *state, uint8_t *bytes, size_t size,
                           const char *function) {
    char error[256];
    return delay_line_serialize(state, bytes, size, function, error, sizeof error) || refused(inst, error);
}

/* The state the bytes hold into *state (the one there freed). */
static int deserialize_state(Instance *inst, const uint8_t *bytes, size_t size, void **state, const char *function) {
    char error[256];
    DelayLineState *read = delay_line_deserialize(bytes, size, TERMINATED, MEMORY(inst), function, error, sizeof error);
    if (!read) return refused(inst, error);
    free_state(inst, state);
    *state = read;
    return 1;
}

#endif
