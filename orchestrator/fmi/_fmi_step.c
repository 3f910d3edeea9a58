/* One co-simulation step of one FMU, in C: gather the inputs from the master's history, set those whose bits
 * changed, fmi2DoStep, get the outputs and write them to the history.
 *
 * This is the master's inner loop body without the Python interpreter in between: for a pythonfmu FMU the
 * three FMI calls cost about 10 us, and doing the gathering, the changed-input detection, the status checks
 * and the calls from Python added 1.5 to 5 us more. orchestrator/fmu.py holds the reference implementation
 * in Python (_python_step), which the tests compare bit for bit with this one; the state layout below is the
 * ctypes structure _StepState defined there.
 *
 * The history is a ring of rows (ring_mask + 1 rows of ring_cols values): input i at macro step k is
 * ring[(k + in_offsets[i]) & ring_mask][in_cols[i]], and output j goes to ring[(k + 1) & ring_mask][out_cols[j]],
 * or stays in out_values when out_cols is NULL (the master publishes it later).
 *
 * step(state_address, k, t) -> code
 *   code is 0 when every call returned ok or warning, else (call << 4) | status with call 1 = fmi2SetReal,
 *   2 = fmi2DoStep, 3 = fmi2GetReal (fmi3SetFloat64, fmi3DoStep, fmi3GetFloat64 with fmi_version 3). A Python exception raised during a call is passed on. After a failed
 *   call the next history row and the port buffers hold unspecified values; the inputs count as given only
 *   once fmi2SetReal succeeded. With progress set, (k, id) are written there before any FMI call.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <stdbool.h>
#include <stddef.h>
#include <string.h>

typedef int (*set_real_t)(void *, const unsigned int *, size_t, const double *);
typedef int (*get_real_t)(void *, const unsigned int *, size_t, double *);
typedef int (*do_step_t)(void *, double, double, int);
/* FMI 3.0's: fmi3SetFloat64/fmi3GetFloat64 take the number of values beside the number of value references (an
 * array variable holds several), fmi3DoStep reports events, termination and early return through pointers */
typedef int (*set_float64_t)(void *, const unsigned int *, size_t, const double *, size_t);
typedef int (*get_float64_t)(void *, const unsigned int *, size_t, double *, size_t);
typedef int (*do_step3_t)(void *, double, double, bool, bool *, bool *, bool *, double *);

typedef struct {
    set_real_t set_real;
    get_real_t get_real;
    do_step_t do_step;
    void *component;
    double h;
    double *ring;
    size_t ring_cols;
    long long ring_mask;
    size_t n_in;
    const unsigned int *in_vrs;
    const long long *in_offsets;
    const long long *in_cols;
    double *in_values;       /* the gathered inputs */
    double *last;            /* the bits last given to the FMU (or the never-set marker) */
    unsigned int *changed_vrs;
    double *changed_values;
    size_t n_out;
    const unsigned int *out_vrs;
    const long long *out_cols; /* NULL: leave the outputs in out_values */
    double *out_values;
    /* NULL, or where the step about to call into the FMU writes (k, id) first: a shared page that outlives this
     * process, so the process that watches a run can say which component at which step took it down */
    volatile long long *progress;
    long long id;
    /* 3: the functions above are fmi3SetFloat64, fmi3GetFloat64 and fmi3DoStep; without in_map/out_map the ports
     * hold whole Float64 variables, in_vrs/out_vrs the first n_in_vrs/n_out_vrs entries being their value
     * references; either way every input is set whenever one changed (an FMI 3 array is set whole) */
    long long fmi_version;
    size_t n_in_vrs;
    size_t n_out_vrs;
    long long terminated; /* set when fmi3DoStep returned terminateSimulation (the step's code is then 0x22) */
    /* FMI 3 ports that hold part of an array, or Float32 variables (in_map/out_map not NULL): the calls take the
     * whole variables touched, the Float64 ones in in_whole/out_whole (value references in_vrs/out_vrs) and the
     * Float32 ones in in_whole32/out_whole32 (value references in_vrs32/out_vrs32, set and got with
     * set_float32/get_float32); element i of a port is in_whole[map[i]] for map[i] >= 0, else
     * in_whole32[-1 - map[i]] (rounded to the nearest float when set). The elements of those variables outside
     * the port keep the values last given, which Python writes into the whole buffers when it sets them. */
    const void *set_float32;
    const void *get_float32;
    const long long *in_map;
    double *in_whole;
    size_t n_in_whole;
    const unsigned int *in_vrs32;
    size_t n_in_vrs32;
    float *in_whole32;
    size_t n_in_whole32;
    const long long *out_map;
    double *out_whole;
    size_t n_out_whole;
    const unsigned int *out_vrs32;
    size_t n_out_vrs32;
    float *out_whole32;
    size_t n_out_whole32;
} StepState;

typedef int (*set_float32_t)(void *, const unsigned int *, size_t, const float *, size_t);
typedef int (*get_float32_t)(void *, const unsigned int *, size_t, float *, size_t);

/* fmi3SetFloat64/fmi3SetFloat32 of the whole variables behind a mapped input port */
static int set_mapped(StepState *s, const double *in) {
    int status = 0, worst = 0;
    for (size_t i = 0; i < s->n_in; i++) {
        long long m = s->in_map[i];
        if (m >= 0)
            s->in_whole[m] = in[i];
        else
            s->in_whole32[-1 - m] = (float)in[i];
    }
    if (s->n_in_vrs) {
        status = ((set_float64_t)(void *)s->set_real)(s->component, s->in_vrs, s->n_in_vrs, s->in_whole,
                                                       s->n_in_whole);
        if (status > 1 || PyErr_Occurred())
            return status;
        worst = status;
    }
    if (s->n_in_vrs32) {
        status = ((set_float32_t)s->set_float32)(s->component, s->in_vrs32, s->n_in_vrs32, s->in_whole32,
                                                  s->n_in_whole32);
        if (status > worst)
            worst = status;
    }
    return worst;
}

/* fmi3GetFloat64/fmi3GetFloat32 of the whole variables behind a mapped output port, its elements picked */
static int get_mapped(StepState *s) {
    int status = 0, worst = 0;
    if (s->n_out_vrs) {
        status = ((get_float64_t)(void *)s->get_real)(s->component, s->out_vrs, s->n_out_vrs, s->out_whole,
                                                       s->n_out_whole);
        if (status > 1 || PyErr_Occurred())
            return status;
        worst = status;
    }
    if (s->n_out_vrs32) {
        status = ((get_float32_t)s->get_float32)(s->component, s->out_vrs32, s->n_out_vrs32, s->out_whole32,
                                                  s->n_out_whole32);
        if (status > 1 || PyErr_Occurred())
            return status;
        if (status > worst)
            worst = status;
    }
    for (size_t j = 0; j < s->n_out; j++) {
        long long m = s->out_map[j];
        s->out_values[j] = m >= 0 ? s->out_whole[m] : (double)s->out_whole32[-1 - m];
    }
    return worst;
}

/* One step of one FMU: 0, a nonzero code, or -1 with a Python exception set. */
static long step_once(StepState *s, long long k, double t) {
    int status;
    if (s->progress) {
        s->progress[0] = k;
        s->progress[1] = s->id;
    }
    if (s->n_in) {
        double *in = s->in_values;
        size_t n = 0;
        for (size_t i = 0; i < s->n_in; i++) {
            in[i] = s->ring[((k + s->in_offsets[i]) & s->ring_mask) * (long long)s->ring_cols + s->in_cols[i]];
            if (memcmp(&in[i], &s->last[i], sizeof(double)) != 0) {
                s->changed_vrs[n] = s->in_vrs[i];
                s->changed_values[n] = in[i];
                n++;
            }
        }
        if (n) {
            if (s->fmi_version == 3 && s->in_map)
                status = set_mapped(s, in);
            else if (s->fmi_version == 3)
                status = ((set_float64_t)(void *)s->set_real)(s->component, s->in_vrs, s->n_in_vrs, in, s->n_in);
            else
                status = n == s->n_in ? s->set_real(s->component, s->in_vrs, n, in)
                                      : s->set_real(s->component, s->changed_vrs, n, s->changed_values);
            if (PyErr_Occurred())
                return -1;
            if (status > 1)
                return (1 << 4) | status;
            memcpy(s->last, in, s->n_in * sizeof(double)); /* given now; the others were equal bits already */
        }
    }
    if (s->fmi_version == 3) {
        bool event = false, terminate = false, early = false;
        double reached = t;
        status = ((do_step3_t)(void *)s->do_step)(s->component, t, s->h, true, &event, &terminate, &early,
                                                   &reached);
        if (PyErr_Occurred())
            return -1;
        if (status <= 1 && terminate) {
            s->terminated = 1;
            status = 2; /* ends the run as fmi2Discard with fmi2Terminated does */
        } else if (status <= 1 && early) {
            status = 3; /* early return was not allowed at instantiation */
        }
    } else {
        status = s->do_step(s->component, t, s->h, 1);
    }
    if (PyErr_Occurred())
        return -1;
    if (status > 1)
        return (2 << 4) | status;
    if (s->n_out) {
        status = s->fmi_version == 3 && s->out_map ? get_mapped(s)
                 : s->fmi_version == 3
                     ? ((get_float64_t)(void *)s->get_real)(s->component, s->out_vrs, s->n_out_vrs, s->out_values,
                                                              s->n_out)
                     : s->get_real(s->component, s->out_vrs, s->n_out, s->out_values);
        if (PyErr_Occurred())
            return -1;
        if (status > 1)
            return (3 << 4) | status;
        if (s->out_cols) {
            double *row = s->ring + ((k + 1) & s->ring_mask) * (long long)s->ring_cols;
            for (size_t j = 0; j < s->n_out; j++)
                row[s->out_cols[j]] = s->out_values[j];
        }
    }
    return 0;
}

/* 0 with a TypeError set unless the call has three arguments */
static int three_arguments(Py_ssize_t nargs, const char *usage) {
    if (nargs == 3)
        return 1;
    PyErr_Format(PyExc_TypeError, "%s takes 3 arguments", usage);
    return 0;
}

static PyObject *step(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    (void)self;
    if (!three_arguments(nargs, "step(state_address, k, t)"))
        return NULL;
    StepState *s = (StepState *)PyLong_AsVoidPtr(args[0]);
    long long k = PyLong_AsLongLong(args[1]);
    double t = PyFloat_AsDouble(args[2]);
    if (PyErr_Occurred())
        return NULL;
    long code = step_once(s, k, t);
    return code < 0 ? NULL : PyLong_FromLong(code);
}

/* ------------------------------------------------------------------------------------------ the block stepper
 * advance(plan_address, k0, k1) -> code runs macro steps k0 .. k1-1 of the master's plan exactly as
 * Master._advance_per_step does (orchestrator/engine/master.py), without returning to Python between them:
 *
 *   per macro step k: copy row k to row k + 1 when carry is set (components slower than the base step hold
 *   their outputs); write the outputs of slow components without feedthrough that are due at row k + 1 (each
 *   unit's own copy, taken when it stepped) and, when the master's dict of Python-side pending writes is not
 *   empty, let apply_pending(k) write its entries for row k + 1; then every unit whose ratio divides k: a
 *   StepState unit is stepped here, any other (input tables, channel-model links, output manipulators,
 *   Integer/Boolean steps, Python kernels of remote FMUs) is called back as runner.call(runner.state, k, t),
 *   read from the runner at that moment as the Python loop does; then, at a recording row (k + 1 a multiple of
 *   rec_every), row rec_row of rec_data gets its time, the recorded history columns of row k + 1 and the
 *   recorded-only variables, got with fmi2GetReal (or by python_read(rec_row)). Master._record_rows adds
 *   the recorded inputs of those rows (which a link may still change) when the block has ended.
 *
 * code 0: all done, plan->k = k1. A nonzero code is a StepState code of unit plan->failed (or, when failed is
 * -1 - i, the fmi2GetReal of read i) in macro step plan->k, which has not completed. A Python exception
 * (from a callback, an FMU, or a signal handler: Ctrl-C is checked every macro step) is passed on with
 * plan->k the macro step it interrupted. rec_row and rec_total are advanced past the rows written. */
typedef struct {
    StepState *kernel;        /* NULL: call the runner back */
    PyObject *runner;
    long long ratio;
    size_t n_pub;             /* > 0: a slow component without feedthrough, its outputs published when due */
    const double *pub_from;   /* its output port's values after the step */
    const long long *pub_cols;
    double *pub_values;       /* their copy, until row pub_due */
    long long pub_due;        /* -1: nothing due */
} BlockUnit;

typedef struct {
    get_real_t get_real;
    void *component;
    const unsigned int *vrs;
    size_t n;
    double *values;
    const long long *positions; /* columns of the recording row */
    PyObject *python_read;      /* NULL: read in C, else called with the recording row */
} BlockRead;

typedef struct {
    double *ring;
    size_t ring_cols;
    long long ring_mask;
    double t0;
    double h;
    long long carry;
    size_t n_units;
    BlockUnit *units;
    PyObject *pending;          /* the master's dict {row: [(columns, values)]} written by Python-side units */
    PyObject *apply_pending;
    double *rec_data;           /* NULL: nothing recorded */
    size_t rec_cols;
    long long rec_every;
    long long rec_row;          /* the row of rec_data the next recording row goes to */
    long long rec_total;        /* its index in the whole recording (its time is t0 + rec_total rec_every h) */
    size_t n_rec_channels;      /* history columns copied into the recording row */
    const long long *rec_channels;
    const long long *rec_positions;
    size_t n_reads;
    BlockRead *reads;
    long long k;
    long long failed;
} BlockPlan;

static PyObject *str_call, *str_state;

static long call_back(PyObject *runner, long long k, double t) {
    PyObject *call = PyObject_GetAttr(runner, str_call);
    if (!call)
        return -1;
    PyObject *args[3] = {PyObject_GetAttr(runner, str_state), PyLong_FromLongLong(k), PyFloat_FromDouble(t)};
    PyObject *result = NULL;
    if (args[0] && args[1] && args[2])
        result = PyObject_Vectorcall(call, args, 3, NULL);
    Py_DECREF(call);
    for (int i = 0; i < 3; i++)
        Py_XDECREF(args[i]);
    if (!result)
        return -1;
    long code = PyObject_IsTrue(result) ? PyLong_AsLong(result) : 0;
    Py_DECREF(result);
    if (code == -1 && PyErr_Occurred())
        return -1;
    return code < 0 ? 0 : code; /* codes are (call << 4) | status, never negative */
}

static PyObject *call_with(PyObject *fn, long long value) {
    PyObject *arg = PyLong_FromLongLong(value);
    if (!arg)
        return NULL;
    PyObject *result = PyObject_CallOneArg(fn, arg);
    Py_DECREF(arg);
    return result;
}

static PyObject *advance(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    (void)self;
    if (!three_arguments(nargs, "advance(plan_address, k0, k1)"))
        return NULL;
    BlockPlan *p = (BlockPlan *)PyLong_AsVoidPtr(args[0]);
    long long k0 = PyLong_AsLongLong(args[1]), k1 = PyLong_AsLongLong(args[2]);
    if (PyErr_Occurred())
        return NULL;
    const size_t cols = p->ring_cols;
    long long rec_next = p->rec_data ? (k0 / p->rec_every + 1) * p->rec_every : -1;
    for (long long k = k0; k < k1; k++) {
        p->k = k;
        if (PyErr_CheckSignals())
            return NULL;
        double *row_next = p->ring + ((k + 1) & p->ring_mask) * (long long)cols;
        if (p->carry)
            memcpy(row_next, p->ring + (k & p->ring_mask) * (long long)cols, cols * sizeof(double));
        for (size_t u = 0; u < p->n_units; u++) {
            BlockUnit *b = &p->units[u];
            if (b->pub_due == k + 1) {
                for (size_t j = 0; j < b->n_pub; j++)
                    row_next[b->pub_cols[j]] = b->pub_values[j];
                b->pub_due = -1;
            }
        }
        if (PyDict_GET_SIZE(p->pending)) {
            PyObject *r = call_with(p->apply_pending, k);
            if (!r)
                return NULL;
            Py_DECREF(r);
        }
        const double t = p->t0 + (double)k * p->h;
        for (size_t u = 0; u < p->n_units; u++) {
            BlockUnit *b = &p->units[u];
            if (b->ratio != 1 && k % b->ratio)
                continue;
            long code = b->kernel ? step_once(b->kernel, k, t) : call_back(b->runner, k, t);
            if (code < 0)
                return NULL;
            if (code) {
                p->failed = (long long)u;
                return PyLong_FromLong(code);
            }
            if (b->n_pub) {
                memcpy(b->pub_values, b->pub_from, b->n_pub * sizeof(double));
                b->pub_due = k + b->ratio;
            }
        }
        if (k + 1 == rec_next) {
            double *rec = p->rec_data + p->rec_row * (long long)p->rec_cols;
            rec[0] = p->t0 + (double)(p->rec_total * p->rec_every) * p->h; /* as numpy: int64 product, then float */
            for (size_t j = 0; j < p->n_rec_channels; j++)
                rec[p->rec_positions[j]] = row_next[p->rec_channels[j]];
            for (size_t i = 0; i < p->n_reads; i++) {
                BlockRead *r = &p->reads[i];
                if (r->python_read) {
                    PyObject *done = call_with(r->python_read, p->rec_row);
                    if (!done)
                        return NULL;
                    Py_DECREF(done);
                    continue;
                }
                int status = r->get_real(r->component, r->vrs, r->n, r->values);
                if (PyErr_Occurred())
                    return NULL;
                if (status > 1) {
                    p->failed = -1 - (long long)i;
                    return PyLong_FromLong((3 << 4) | status);
                }
                for (size_t j = 0; j < r->n; j++)
                    rec[r->positions[j]] = r->values[j];
            }
            p->rec_row++;
            p->rec_total++;
            rec_next += p->rec_every;
        }
    }
    p->k = k1;
    return PyLong_FromLong(0);
}

/* sizeof(StepState) and the offset of every field, in order: StepKernel compares them with its ctypes layout,
 * so a binary built from another version of this file is refused instead of misread. */
static PyObject *state_layout(PyObject *self, PyObject *unused) {
    (void)self;
    (void)unused;
    return Py_BuildValue("(nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnn)", (Py_ssize_t)sizeof(StepState),
#define OFF(f) (Py_ssize_t)offsetof(StepState, f)
                         OFF(set_real), OFF(get_real), OFF(do_step), OFF(component), OFF(h), OFF(ring),
                         OFF(ring_cols), OFF(ring_mask), OFF(n_in), OFF(in_vrs), OFF(in_offsets), OFF(in_cols),
                         OFF(in_values), OFF(last), OFF(changed_vrs), OFF(changed_values), OFF(n_out), OFF(out_vrs),
                         OFF(out_cols), OFF(out_values), OFF(progress), OFF(id), OFF(fmi_version), OFF(n_in_vrs),
                         OFF(n_out_vrs), OFF(terminated), OFF(set_float32), OFF(get_float32), OFF(in_map),
                         OFF(in_whole), OFF(n_in_whole), OFF(in_vrs32), OFF(n_in_vrs32), OFF(in_whole32),
                         OFF(n_in_whole32), OFF(out_map), OFF(out_whole), OFF(n_out_whole), OFF(out_vrs32),
                         OFF(n_out_vrs32), OFF(out_whole32), OFF(n_out_whole32));
#undef OFF
}

/* The same for the block stepper's three structures. */
static PyObject *block_layout(PyObject *self, PyObject *unused) {
    (void)self;
    (void)unused;
#define OFF(t, f) (Py_ssize_t)offsetof(t, f)
    return Py_BuildValue(
        "((nnnnnnnnn)(nnnnnnnn)(nnnnnnnnnnnnnnnnnnnnnnn))",
        (Py_ssize_t)sizeof(BlockUnit), OFF(BlockUnit, kernel), OFF(BlockUnit, runner), OFF(BlockUnit, ratio),
        OFF(BlockUnit, n_pub), OFF(BlockUnit, pub_from), OFF(BlockUnit, pub_cols), OFF(BlockUnit, pub_values),
        OFF(BlockUnit, pub_due),
        (Py_ssize_t)sizeof(BlockRead), OFF(BlockRead, get_real), OFF(BlockRead, component), OFF(BlockRead, vrs),
        OFF(BlockRead, n), OFF(BlockRead, values), OFF(BlockRead, positions), OFF(BlockRead, python_read),
        (Py_ssize_t)sizeof(BlockPlan), OFF(BlockPlan, ring), OFF(BlockPlan, ring_cols), OFF(BlockPlan, ring_mask),
        OFF(BlockPlan, t0), OFF(BlockPlan, h), OFF(BlockPlan, carry), OFF(BlockPlan, n_units), OFF(BlockPlan, units),
        OFF(BlockPlan, pending), OFF(BlockPlan, apply_pending), OFF(BlockPlan, rec_data), OFF(BlockPlan, rec_cols),
        OFF(BlockPlan, rec_every), OFF(BlockPlan, rec_row), OFF(BlockPlan, rec_total), OFF(BlockPlan, n_rec_channels),
        OFF(BlockPlan, rec_channels), OFF(BlockPlan, rec_positions), OFF(BlockPlan, n_reads), OFF(BlockPlan, reads),
        OFF(BlockPlan, k), OFF(BlockPlan, failed));
#undef OFF
}

static PyMethodDef methods[] = {
    {"step", (PyCFunction)(void (*)(void))step, METH_FASTCALL, "One FMU step: set changed inputs, doStep, get."},
    {"state_layout", state_layout, METH_NOARGS, "sizeof(StepState) and its field offsets."},
    {"advance", (PyCFunction)(void (*)(void))advance, METH_FASTCALL, "Macro steps k0 .. k1-1 of a block plan."},
    {"block_layout", block_layout, METH_NOARGS, "The sizes and field offsets of BlockUnit, BlockRead, BlockPlan."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_fmi_step", NULL, -1, methods, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__fmi_step(void) {
    str_call = PyUnicode_InternFromString("call");
    str_state = PyUnicode_InternFromString("state");
    if (!str_call || !str_state)
        return NULL;
    return PyModule_Create(&module);
}
