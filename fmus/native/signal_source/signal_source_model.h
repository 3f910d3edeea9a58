/* SignalSource's equations (fmus/models/signal_source.py), without FMI: the model source that
 * fmi2_signal_source.c (and any later FMI 3 wrapper) wraps; with the CPython arithmetic and repr of
 * qcs_python_text.h it gives the Python model's values and messages. */
#ifndef SIGNAL_SOURCE_MODEL_H
#define SIGNAL_SOURCE_MODEL_H

#include <stddef.h>

typedef enum { SHAPE_CONSTANT, SHAPE_STEP, SHAPE_RAMP, SHAPE_SINE, SHAPE_SQUARE, N_SHAPES } Shape;
/* fmus.models.signal_source.SHAPES, in its order (the refusal lists them so) */
extern const char *const SHAPE_NAMES[N_SHAPES];

typedef struct {
    Shape shape;
    double amplitude, offset, start_time, frequency, phase;
} SignalSourceModel;

/* SignalSource.__init__: 1 and the model, or 0 and why in `why` (the Python model's message). The shape is one of
 * SHAPE_NAMES (checked before). */
int signal_source_init(SignalSourceModel *m, Shape shape, double amplitude, double offset, double start_time,
                       double frequency, double phase, char *why, size_t size);

/* SignalSource.value: y(t) = offset + amplitude f(t - start_time) */
double signal_source_value(const SignalSourceModel *m, double t);

#endif
