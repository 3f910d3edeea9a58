/* What the hand-written FMI 3.0 test FMUs (oscillator.c, ../fmi3_test_fmu_clocked/sampler.c) share, defined once
 * in fmi3_test_fmu.c: the instance's first member (logger, mode, times), instantiation against the FMU's token,
 * logging, fmi3GetVersion, fmi3SetDebugLogging, fmi3EnterInitializationMode, fmi3Terminate, fmi3FreeInstance,
 * and every FMI 3.0 function an FMU leaves out answering fmi3Error. An FMU defines its TestModel `test_model`
 * and the functions it supports. */
#ifndef FMI3_TEST_FMU_H
#define FMI3_TEST_FMU_H

#include <stddef.h>

#include "fmi3Functions.h"

enum { INSTANTIATED, INITIALIZATION, EVENT, STEP, TERMINATED };

/* The first member of every test FMU's instance struct. */
typedef struct {
    fmi3LogMessageCallback log;
    fmi3InstanceEnvironment env;
    fmi3Boolean logging;
    int mode;
    double start, time; /* the start time (fmi3EnterInitializationMode) and the current time */
} TestInstance;

typedef struct {
    const char *name;          /* prefixes its messages: "Oscillator3" */
    const char *token;         /* its instantiationToken: any other is refused (NULL) */
    size_t size;               /* of its instance struct, a TestInstance first */
    fmi3Boolean event_mode;    /* the eventModeUsed it is instantiated with: any other is refused */
    void (*start)(void *fmu);  /* its start values, on a zeroed instance */
} TestModel;

extern const TestModel test_model;

/* status fmi3OK only when logging is on */
void test_log(void *fmu, fmi3Status status, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* "<name>: <what>", fmi3Error */
fmi3Status test_refuse(void *fmu, const char *what);
/* "<name>: <function> is not supported by this FMU", fmi3Error */
fmi3Status test_unsupported(fmi3Instance fmu, const char *function);

#endif
