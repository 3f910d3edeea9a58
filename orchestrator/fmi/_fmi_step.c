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
 *   2 = fmi2DoStep, 3 = fmi2GetReal. A Python exception raised during a call is passed on. After a failed
 *   call the next history row and the port buffers hold unspecified values; the inputs count as given only
 *   once fmi2SetReal succeeded. With progress set, (k, id) are written there before any FMI call.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <stddef.h>
#include <string.h>

typedef int (*set_real_t)(void *, const unsigned int *, size_t, const double *);
typedef int (*get_real_t)(void *, const unsigned int *, size_t, double *);
typedef int (*do_step_t)(void *, double, double, int);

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
} StepState;

static PyObject *step(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    (void)self;
    if (nargs != 3) {
        PyErr_SetString(PyExc_TypeError, "step(state_address, k, t) takes 3 arguments");
        return NULL;
    }
    StepState *s = (StepState *)PyLong_AsVoidPtr(args[0]);
    long long k = PyLong_AsLongLong(args[1]);
    double t = PyFloat_AsDouble(args[2]);
    if (PyErr_Occurred())
        return NULL;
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
            status = n == s->n_in ? s->set_real(s->component, s->in_vrs, n, in)
                                  : s->set_real(s->component, s->changed_vrs, n, s->changed_values);
            if (PyErr_Occurred())
                return NULL;
            if (status > 1)
                return PyLong_FromLong((1 << 4) | status);
            memcpy(s->last, in, s->n_in * sizeof(double)); /* given now; the others were equal bits already */
        }
    }
    status = s->do_step(s->component, t, s->h, 1);
    if (PyErr_Occurred())
        return NULL;
    if (status > 1)
        return PyLong_FromLong((2 << 4) | status);
    if (s->n_out) {
        status = s->get_real(s->component, s->out_vrs, s->n_out, s->out_values);
        if (PyErr_Occurred())
            return NULL;
        if (status > 1)
            return PyLong_FromLong((3 << 4) | status);
        if (s->out_cols) {
            double *row = s->ring + ((k + 1) & s->ring_mask) * (long long)s->ring_cols;
            for (size_t j = 0; j < s->n_out; j++)
                row[s->out_cols[j]] = s->out_values[j];
        }
    }
    return PyLong_FromLong(0);
}

/* sizeof(StepState) and the offset of every field, in order: StepKernel compares them with its ctypes layout,
 * so a binary built from another version of this file is refused instead of misread. */
static PyObject *state_layout(PyObject *self, PyObject *unused) {
    (void)self;
    (void)unused;
    return Py_BuildValue("(nnnnnnnnnnnnnnnnnnnnnnn)", (Py_ssize_t)sizeof(StepState),
#define OFF(f) (Py_ssize_t)offsetof(StepState, f)
                         OFF(set_real), OFF(get_real), OFF(do_step), OFF(component), OFF(h), OFF(ring),
                         OFF(ring_cols), OFF(ring_mask), OFF(n_in), OFF(in_vrs), OFF(in_offsets), OFF(in_cols),
                         OFF(in_values), OFF(last), OFF(changed_vrs), OFF(changed_values), OFF(n_out), OFF(out_vrs),
                         OFF(out_cols), OFF(out_values), OFF(progress), OFF(id));
#undef OFF
}

static PyMethodDef methods[] = {
    {"step", (PyCFunction)(void (*)(void))step, METH_FASTCALL, "One FMU step: set changed inputs, doStep, get."},
    {"state_layout", state_layout, METH_NOARGS, "sizeof(StepState) and its field offsets."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_fmi_step", NULL, -1, methods, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__fmi_step(void) { return PyModule_Create(&module); }
