/* The Python embedding shared by this project's FMI 2.0 and FMI 3.0 binaries of its pythonfmu FMUs
 * (qcs_fmi2_python.c, qcs_fmi3_python.c): finding and starting the interpreter, the C-API resolved at run time,
 * the Python helper, exception texts, the slave's log queue, and the calls into the one pythonfmu Fmi2Slave object
 * that serves both FMI versions (so their values cannot differ).  Included once by each binary, after it defines
 * QCS_HOST_FIELDS (its host's callbacks, kept in the Slave) and before it defines host_emit.  The statuses are
 * FMI 2's and FMI 3's numbers, which are the same (OK 0, Warning 1, Discard 2, Error 3, Fatal 4).
 */
#ifndef QCS_PYTHON_EMBED_H
#define QCS_PYTHON_EMBED_H

#ifndef _GNU_SOURCE
#error "define _GNU_SOURCE before the first #include (dladdr, Dl_info)"
#endif
#include <dlfcn.h>
#include <limits.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <wchar.h>

enum { QCS_OK = 0, QCS_WARNING = 1, QCS_DISCARD = 2, QCS_ERROR = 3, QCS_FATAL = 4 };
typedef unsigned int QcsVr; /* QcsVr and fmi3ValueReference (uint32_t) alike */
typedef struct _object PyObject;
typedef ssize_t Py_ssize_t;
enum { PY_FILE_INPUT = 257 }; /* Py_file_input */

/* The C-API functions used, as (return type, name, parameters). */
#define PY_API(X)                                                                          \
    X(int, Py_IsInitialized, (void))                                                       \
    X(void, Py_InitializeEx, (int))                                                        \
    X(const char *, Py_GetVersion, (void))                                                 \
    X(wchar_t *, Py_DecodeLocale, (const char *, size_t *))                                \
    X(void *, PyEval_SaveThread, (void))                                                   \
    X(int, PyGILState_Ensure, (void))                                                      \
    X(void, PyGILState_Release, (int))                                                     \
    X(void, Py_IncRef, (PyObject *))                                                       \
    X(void, Py_DecRef, (PyObject *))                                                       \
    X(PyObject *, PyImport_ImportModule, (const char *))                                   \
    X(PyObject *, Py_CompileString, (const char *, const char *, int))                     \
    X(PyObject *, PyEval_EvalCode, (PyObject *, PyObject *, PyObject *))                   \
    X(PyObject *, PyDict_New, (void))                                                      \
    X(int, PyDict_SetItemString, (PyObject *, const char *, PyObject *))                   \
    X(PyObject *, PyDict_GetItemString, (PyObject *, const char *))                        \
    X(PyObject *, PyObject_GetAttrString, (PyObject *, const char *))                      \
    X(PyObject *, PyObject_GetAttr, (PyObject *, PyObject *))                              \
    X(PyObject *, PyObject_Call, (PyObject *, PyObject *, PyObject *))                     \
    X(PyObject *, PyObject_CallMethodObjArgs, (PyObject *, PyObject *, ...))               \
    X(PyObject *, PyObject_CallFunctionObjArgs, (PyObject *, ...))                         \
    X(int, PyObject_IsTrue, (PyObject *))                                                  \
    X(PyObject *, PyTuple_New, (Py_ssize_t))                                               \
    X(PyObject *, PyList_New, (Py_ssize_t))                                                \
    X(int, PyList_SetItem, (PyObject *, Py_ssize_t, PyObject *))                           \
    X(PyObject *, PyList_GetItem, (PyObject *, Py_ssize_t))                                \
    X(Py_ssize_t, PyList_Size, (PyObject *))                                               \
    X(int, PyList_SetSlice, (PyObject *, Py_ssize_t, Py_ssize_t, PyObject *))              \
    X(PyObject *, PyLong_FromLong, (long))                                                 \
    X(PyObject *, PyLong_FromUnsignedLong, (unsigned long))                                \
    X(long, PyLong_AsLong, (PyObject *))                                                   \
    X(PyObject *, PyFloat_FromDouble, (double))                                            \
    X(double, PyFloat_AsDouble, (PyObject *))                                              \
    X(PyObject *, PyBool_FromLong, (long))                                                 \
    X(PyObject *, PyUnicode_FromString, (const char *))                                    \
    X(PyObject *, PyUnicode_InternFromString, (const char *))                              \
    X(PyObject *, PyUnicode_DecodeFSDefault, (const char *))                               \
    X(PyObject *, PyUnicode_AsEncodedString, (PyObject *, const char *, const char *))     \
    X(PyObject *, PyBytes_FromStringAndSize, (const char *, Py_ssize_t))                   \
    X(char *, PyBytes_AsString, (PyObject *))                                              \
    X(Py_ssize_t, PyBytes_Size, (PyObject *))                                              \
    X(PyObject *, PyErr_Occurred, (void))                                                  \
    X(void, PyErr_Fetch, (PyObject **, PyObject **, PyObject **))                          \
    X(void, PyErr_NormalizeException, (PyObject **, PyObject **, PyObject **))             \
    X(void, PyErr_Clear, (void))                                                           \
    X(void, PyErr_SetString, (PyObject *, const char *))

#define PY_DECLARE(ret, name, args) static ret(*p_##name) args;
PY_API(PY_DECLARE)
/* Deprecated since 3.11 and optional: without them Python searches for its home itself. */
static void (*p_Py_SetPythonHome)(const wchar_t *);
static void (*p_Py_SetProgramName)(const wchar_t *);

/* Python half of the glue: what pythonfmu's C++ does with a page of API calls is clearer as Python,
 * and none of it is on the per-step path. */
static const char HELPER_SOURCE[] =
    "import importlib, os, sys, traceback\n"
    "\n"
    "def load_slave_class(resources):\n"
    "    # resources/slavemodule.txt names the script module; the slave class is the one in it whose\n"
    "    # MRO holds pythonfmu's Fmi2Slave deepest (pythonfmu's rule: a subclass beats the base it imports)\n"
    "    with open(os.path.join(resources, 'slavemodule.txt'), encoding='utf-8') as f:\n"
    "        module_name = f.readline().rstrip('\\n')\n"
    "    if resources not in sys.path:\n"
    "        sys.path.insert(0, resources)\n"
    "    module = importlib.import_module(module_name)\n"
    "    chosen, depth = None, 0\n"
    "    for value in list(vars(module).values()):\n"
    "        if isinstance(value, type):\n"
    "            for i, base in enumerate(value.__mro__):\n"
    "                if i > depth and base.__name__ == 'Fmi2Slave':\n"
    "                    chosen, depth = value, i\n"
    "    if chosen is None:\n"
    "        raise ImportError(f'{module_name} in {resources} defines no subclass of pythonfmu.Fmi2Slave')\n"
    "    return chosen\n"
    "\n"
    "def describe(exc_type, exc, tb):\n"
    "    return ''.join(traceback.format_exception(exc_type, exc, tb)).rstrip()\n"
    "\n"
    "def add_site_dirs(text):\n"
    "    import site\n"
    "    for line in text.splitlines():\n"
    "        if line.startswith('site=') and os.path.isdir(line[5:]):\n"
    "            site.addsitedir(line[5:])\n"
    "\n"
    "def fmi3_layout(resources):\n"
    "    # the FMI 3.0 binary's table of the FMU's variables, resources/qcs_fmi3_variables.txt (written by the\n"
    "    # build from the FMI 3 model description, which a host need not extract): per line a value\n"
    "    # reference, its number of elements and its type (0-3: Float64, Int32, Boolean, String; -1 the\n"
    "    # independent variable; -2 another type); returned flat\n"
    "    with open(os.path.join(resources, 'qcs_fmi3_variables.txt'), encoding='ascii') as f:\n"
    "        return [int(word) for line in f if not line.startswith('#') for word in line.split()]\n"
    "\n"
    "def flush_std_streams():\n"
    "    for stream in (sys.stdout, sys.stderr):\n"
    "        try:\n"
    "            stream.flush()\n"
    "        except Exception:\n"
    "            pass\n";

static pthread_mutex_t g_start_lock = PTHREAD_MUTEX_INITIALIZER;
static int g_started;        /* the C-API is resolved and the helper compiled */
static int g_own_interpreter; /* this library started the interpreter (a non-Python host) */
static PyObject *g_none, *g_value_error, *g_load_slave_class, *g_describe, *g_flush_std_streams, *g_fmi3_layout;
static PyObject *n_set_real, *n_get_real, *n_set_integer, *n_get_integer, *n_set_boolean, *n_get_boolean,
    *n_set_string, *n_get_string, *n_setup_experiment, *n_enter_init, *n_exit_init, *n_do_step, *n_terminate,
    *n_get_state, *n_set_state, *n_state_to_bytes, *n_state_from_bytes, *n_get_log_queue, *n_access_function;

/* Our shell FMUs (fmus/shell.py) offer _qcs_access_function(slot, vrs): a Python function that gets (slot
 * 0-3: Real, Integer, Boolean, String) or sets (slot 4-7) exactly those value references, with the access plan
 * compiled once.  A host passes the same few lists of references at every step (a port's inputs, its changed
 * subset, its outputs), so the binary keeps the functions of the last PLAN_WAYS lists per slot, found by the
 * bits of the references; a slave class without that method gets pythonfmu's get_real(vrs)/set_real(...),
 * and so does a call for which the shell has no function (None: a list met for the first time). */
enum { PLAN_SLOTS = 8, PLAN_WAYS = 4, SLOT_SET = 4 };
typedef struct {
    size_t nvr;
    QcsVr *vrs;
    PyObject *fn;
} Plan;

typedef struct {
    QCS_HOST_FIELDS
    const char *instantiate; /* the name of the FMI function that instantiates, for the messages */
    char *name;
    char *resources;
    int visible;
    int logging_on;
    int instantiating; /* in its instantiate: a failure is reported whatever loggingOn says */
    size_t n_categories;
    char **categories;
    PyObject *cls, *inst, *log_queue, *strings;
    PyObject *access_function; /* the shell's _qcs_access_function, or NULL */
    Plan plans[PLAN_SLOTS][PLAN_WAYS];
    unsigned next_way[PLAN_SLOTS];
    int dead; /* a Python exception made a call return Fatal: only freeing the instance is valid now */
    double last_successful_time;
    int wants_to_terminate;
} Slave;

/* ------------------------------------------------------------------------------------------- logging */

/* The binary's: give a message to the host's logger (category NULL: none); 0 when the host gave no logger. */
static int host_emit(const Slave *s, int status, const char *category, const char *text);

/* A failure to instantiate: the FMI standard lets an FMU log errors whatever loggingOn says, and a host that
 * turned logging off (fmpy's default) or passed no logger would otherwise get NULL without a word. */
static void report_start_failure(const Slave *s, int status, const char *text)
{
    if (!host_emit(s, status, NULL, text)) fprintf(stderr, "%s: %s failed: %s\n", s->name, s->instantiate, text);
}

/* pythonfmu's filter: only with logging on, and only the listed categories when a list was given. */
static void slave_log(const Slave *s, int status, const char *category, const char *text)
{
    if (s->instantiating) {
        report_start_failure(s, status, text);
        return;
    }
    if (!s->logging_on) return;
    if (s->n_categories) {
        size_t i = 0;
        while (i < s->n_categories && strcmp(s->categories[i], category ? category : "") != 0) i++;
        if (i == s->n_categories) return;
    }
    host_emit(s, status, (category && *category) ? category : NULL, text);
}

static void slave_logf(const Slave *s, int status, const char *fmt, ...)
{
    char text[512];
    va_list args;
    va_start(args, fmt);
    vsnprintf(text, sizeof text, fmt, args);
    va_end(args);
    slave_log(s, status, "", text);
}

/* ---------------------------------------------------------------------------------- Python helpers */

static void decref(PyObject *o)
{
    if (o) p_Py_DecRef(o);
}

static PyObject *utf8_of(PyObject *str) /* new bytes object or NULL */
{
    return str ? p_PyUnicode_AsEncodedString(str, "utf-8", "replace") : NULL;
}

/* Forward the messages the slave queued with Fmi2Slave.log (status, category, msg). */
static void drain_log_queue(Slave *s)
{
    if (!s->log_queue) return;
    Py_ssize_t n = p_PyList_Size(s->log_queue);
    if (n <= 0) {
        if (n < 0) p_PyErr_Clear();
        return;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *msg = p_PyList_GetItem(s->log_queue, i);
        PyObject *text = p_PyObject_GetAttrString(msg, "msg");
        PyObject *category = p_PyObject_GetAttrString(msg, "category");
        PyObject *status = p_PyObject_GetAttrString(msg, "status");
        PyObject *text_b = utf8_of(text);
        PyObject *cat_b = (category && category != g_none) ? utf8_of(category) : NULL;
        long st = status ? p_PyLong_AsLong(status) : QCS_ERROR;
        if (p_PyErr_Occurred()) p_PyErr_Clear();
        slave_log(s, (int)st, cat_b ? p_PyBytes_AsString(cat_b) : "",
                  text_b ? p_PyBytes_AsString(text_b) : "(log message not readable)");
        decref(text_b), decref(cat_b), decref(text), decref(category), decref(status);
    }
    p_PyList_SetSlice(s->log_queue, 0, n, NULL);
}

/* An exception as a traceback text (malloc'd). */
static char *exception_text(PyObject *type, PyObject *value, PyObject *tb)
{
    char *result = NULL;
    PyObject *text = g_describe ? p_PyObject_CallFunctionObjArgs(g_describe, type ? type : g_none,
                                                                 value ? value : g_none, tb ? tb : g_none, NULL)
                                : NULL;
    PyObject *bytes = utf8_of(text);
    if (bytes) result = strdup(p_PyBytes_AsString(bytes));
    if (p_PyErr_Occurred()) p_PyErr_Clear();
    decref(bytes), decref(text);
    return result ? result : strdup("Python exception (its description failed too)");
}

/* The pending Python exception as a traceback text (malloc'd), cleared. */
static char *take_exception_text(void)
{
    PyObject *type = NULL, *value = NULL, *tb = NULL;
    p_PyErr_Fetch(&type, &value, &tb);
    p_PyErr_NormalizeException(&type, &value, &tb);
    char *text = exception_text(type, value, tb);
    decref(type), decref(value), decref(tb);
    return text;
}

/* An attribute of an exception, as a long (fallback when absent or not an int). */
static long exception_attribute(PyObject *exc, const char *name, long fallback)
{
    PyObject *attr = exc ? p_PyObject_GetAttrString(exc, name) : NULL;
    long value = attr ? (attr == g_none ? fallback : p_PyLong_AsLong(attr)) : fallback;
    decref(attr);
    if (p_PyErr_Occurred()) {
        p_PyErr_Clear();
        value = fallback;
    }
    return value;
}

/* After a failed Python call: queued messages first (as pythonfmu), then the exception.  pythonfmu makes
 * every exception Fatal and the instance dead; an exception that carries fmi2_status = Error or Discard
 * (fmus/shell.py sets it on a refused parameter or state) is reported with that status and the
 * instance stays usable, and with logged = True its message is already in the log. */
static int python_failed(Slave *s, const char *function)
{
    PyObject *type = NULL, *value = NULL, *tb = NULL;
    p_PyErr_Fetch(&type, &value, &tb);
    p_PyErr_NormalizeException(&type, &value, &tb);
    long status = exception_attribute(value, "fmi2_status", QCS_FATAL);
    if ((status != QCS_ERROR && status != QCS_DISCARD) || !s->inst || !s->log_queue) status = QCS_FATAL;
    int logged = status != QCS_FATAL && exception_attribute(value, "logged", 0) > 0;
    char *what = logged ? NULL : exception_text(type, value, tb);
    decref(type), decref(value), decref(tb);
    drain_log_queue(s);
    if (what) {
        size_t n = strlen(what) + strlen(function) + 64;
        char *text = malloc(n);
        if (text) {
            snprintf(text, n, status == QCS_FATAL ? "Fatal py exception encountered: [%s]\n%s"
                                                  : "Python exception in %s:\n%s", function, what);
            slave_log(s, (int)status, "", text);
            free(text);
        }
        free(what);
    }
    if (status == QCS_FATAL) s->dead = 1;
    return (int)status;
}

/* ------------------------------------------------------------------------- finding the interpreter */

static int resolve_api(void *lib, char *err, size_t errlen)
{
#define PY_RESOLVE(ret, name, args)                                                        \
    if (!(p_##name = (ret(*) args)dlsym(lib, #name))) {                                    \
        snprintf(err, errlen, "libpython lacks %s", #name);                                \
        return 0;                                                                          \
    }
    PY_API(PY_RESOLVE)
#undef PY_RESOLVE
    p_Py_SetPythonHome = (void (*)(const wchar_t *))dlsym(lib, "Py_SetPythonHome");
    p_Py_SetProgramName = (void (*)(const wchar_t *))dlsym(lib, "Py_SetProgramName");
    PyObject **value_error = dlsym(lib, "PyExc_ValueError");
    g_none = dlsym(lib, "_Py_NoneStruct");
    if (!value_error || !g_none) {
        snprintf(err, errlen, "libpython lacks %s", g_none ? "PyExc_ValueError" : "_Py_NoneStruct");
        return 0;
    }
    g_value_error = *value_error;
    return 1;
}

static char *read_text_file(const char *dir, const char *name)
{
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0;
    char *text = malloc(cap);
    size_t got;
    while (text && (got = fread(text + n, 1, cap - n - 1, f)) > 0) {
        n += got;
        if (n + 1 == cap) text = realloc(text, cap *= 2);
    }
    fclose(f);
    if (text) text[n] = '\0';
    return text;
}

/* The value of "key=..." in a key=value text (first occurrence), copied into out. */
static int config_value(const char *text, const char *key, char *out, size_t outlen)
{
    size_t k = strlen(key);
    for (const char *line = text; line && *line; line = strchr(line, '\n') ? strchr(line, '\n') + 1 : NULL) {
        if (strncmp(line, key, k) == 0 && line[k] == '=') {
            const char *v = line + k + 1;
            size_t n = strcspn(v, "\r\n");
            if (n >= outlen) return 0;
            memcpy(out, v, n);
            out[n] = '\0';
            return 1;
        }
    }
    return 0;
}

static int is_file(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* Where the interpreter finds its standard library and packages, chosen before Py_InitializeEx; a user's
 * PYTHONHOME wins.  When the libpython loaded is the one that built the FMU, the interpreter takes the
 * build's executable as its program name, and so starts exactly as that Python (a venv's pyvenv.cfg, its
 * site-packages and .pth files included).  Otherwise its home is the installation prefix of the loaded
 * libpython: the nearest ancestor of its directory holding lib/pythonX.Y/os.py (pyenv:
 * <prefix>/lib/libpython3.11.so; Debian: /usr/lib/x86_64-linux-gnu/libpython3.11.so.1.0 -> /usr). */
static void choose_python_paths(const char *config)
{
    static wchar_t *program, *home; /* Py_SetProgramName and Py_SetPythonHome keep the pointer */
    Dl_info info;
    char lib[PATH_MAX], recorded[PATH_MAX], recorded_real[PATH_MAX], executable[PATH_MAX];
    char landmark[PATH_MAX + 64];
    int major = 0, minor = 0;
    if (getenv("PYTHONHOME")) return;
    if (!dladdr((void *)p_Py_InitializeEx, &info) || !info.dli_fname || !realpath(info.dli_fname, lib)) return;
    if (p_Py_SetProgramName && config && config_value(config, "libpython", recorded, sizeof recorded)
        && realpath(recorded, recorded_real) && strcmp(recorded_real, lib) == 0
        && config_value(config, "executable", executable, sizeof executable) && is_file(executable)
        && (program = p_Py_DecodeLocale(executable, NULL))) {
        p_Py_SetProgramName(program);
        return;
    }
    if (!p_Py_SetPythonHome || sscanf(p_Py_GetVersion(), "%d.%d", &major, &minor) != 2) return;
    for (int up = 0; up < 4; up++) {
        char *slash = strrchr(lib, '/');
        if (!slash || slash == lib) return;
        *slash = '\0';
        snprintf(landmark, sizeof landmark, "%s/lib/python%d.%d/os.py", lib, major, minor);
        if (is_file(landmark)) {
            if ((home = p_Py_DecodeLocale(lib, NULL))) p_Py_SetPythonHome(home);
            return;
        }
    }
}

/* What a failed start tells the user: the Python this library runs on (or could not find) and the one the FMU
 * was built with (resources/qcs_python.txt). */
static void describe_needs(const char *resources, char *out, size_t outlen)
{
    char *config = read_text_file(resources, "qcs_python.txt");
    char version[32] = "3.x", executable[PATH_MAX] = "an unrecorded Python", running[PATH_MAX + 64] = "";
    if (config) {
        config_value(config, "version", version, sizeof version);
        config_value(config, "executable", executable, sizeof executable);
    }
    free(config);
    Dl_info info;
    if (p_Py_GetVersion && p_Py_InitializeEx) {
        const char *lib = dladdr((void *)p_Py_InitializeEx, &info) && info.dli_fname ? info.dli_fname : "?";
        char py[16] = "";
        if (p_Py_GetVersion) sscanf(p_Py_GetVersion(), "%15s", py);
        snprintf(running, sizeof running, "The embedded Python is %s from %s. ", py, lib);
    }
    snprintf(out, outlen,
             "%sThis FMU needs Python %s with numpy (it was built with %s): in a C/C++ host, put the directory of "
             "that Python's libpython%s.so.1.0 on LD_LIBRARY_PATH and a site-packages holding numpy on PYTHONPATH "
             "(README.md, 'Using the FMUs in another tool')",
             running, version, executable, version);
}

/* Resolve the C-API from the process (a Python host, or libpython preloaded) or load libpython. */
static int find_python(const char *config, char *err, size_t errlen)
{
    if (dlsym(RTLD_DEFAULT, "Py_IsInitialized")) return resolve_api(RTLD_DEFAULT, err, errlen);

    char candidates[3][PATH_MAX];
    int n = 0;
    char version[32];
    if (config && config_value(config, "libpython", candidates[n], PATH_MAX) && is_file(candidates[n])) n++;
    if (config && config_value(config, "version", version, sizeof version)) {
        snprintf(candidates[n++], PATH_MAX, "libpython%s.so.1.0", version);
        snprintf(candidates[n++], PATH_MAX, "libpython%s.so", version);
    }
    char tried[3 * PATH_MAX + 64] = "";
    for (int i = 0; i < n; i++) {
        void *lib = dlopen(candidates[i], RTLD_NOW | RTLD_GLOBAL);
        if (lib) return resolve_api(lib, err, errlen);
        strncat(tried, i ? ", " : "", sizeof tried - strlen(tried) - 1);
        strncat(tried, candidates[i], sizeof tried - strlen(tried) - 1);
    }
    snprintf(err, errlen,
             "this FMU runs Python, and the process has no libpython loaded; tried %s. Preload the libpython of "
             "a Python that has numpy (LD_PRELOAD=.../libpython3.X.so) or put its directory on LD_LIBRARY_PATH",
             n ? tried : "nothing (resources/qcs_python.txt missing)");
    return 0;
}

static PyObject *helper(PyObject *globals, const char *name)
{
    PyObject *f = p_PyDict_GetItemString(globals, name);
    if (f) p_Py_IncRef(f);
    return f;
}

/* Compile the helper and intern the method names; the caller holds the GIL. */
static int load_helpers(const char *config, char *err, size_t errlen)
{
    PyObject *builtins = p_PyImport_ImportModule("builtins");
    PyObject *globals = p_PyDict_New();
    PyObject *code = p_Py_CompileString(HELPER_SOURCE, "<" QCS_BINARY_NAME ">", PY_FILE_INPUT);
    PyObject *done = NULL;
    if (builtins && globals && code && p_PyDict_SetItemString(globals, "__builtins__", builtins) == 0)
        done = p_PyEval_EvalCode(code, globals, globals);
    if (done) {
        g_load_slave_class = helper(globals, "load_slave_class");
        g_describe = helper(globals, "describe");
        g_flush_std_streams = helper(globals, "flush_std_streams");
        g_fmi3_layout = helper(globals, "fmi3_layout");
        if (g_own_interpreter && config) {
            PyObject *add = helper(globals, "add_site_dirs");
            PyObject *text = p_PyUnicode_FromString(config);
            decref(p_PyObject_CallFunctionObjArgs(add, text, NULL));
            decref(text), decref(add);
        }
    }
    int ok = done && g_load_slave_class && g_describe && g_flush_std_streams && g_fmi3_layout
             && !p_PyErr_Occurred();
    if (!ok) {
        char *what = p_PyErr_Occurred() ? take_exception_text() : strdup("no details");
        snprintf(err, errlen, "the embedded Python failed to start: %s", what ? what : "");
        free(what);
    }
    decref(done), decref(code), decref(globals), decref(builtins);
    if (!ok) return 0;
#define INTERN(var, text) var = p_PyUnicode_InternFromString(text);
    INTERN(n_set_real, "set_real") INTERN(n_get_real, "get_real") INTERN(n_set_integer, "set_integer")
    INTERN(n_get_integer, "get_integer") INTERN(n_set_boolean, "set_boolean") INTERN(n_get_boolean, "get_boolean")
    INTERN(n_set_string, "set_string") INTERN(n_get_string, "get_string")
    INTERN(n_setup_experiment, "setup_experiment") INTERN(n_enter_init, "enter_initialization_mode")
    INTERN(n_exit_init, "exit_initialization_mode") INTERN(n_do_step, "do_step") INTERN(n_terminate, "terminate")
    INTERN(n_get_state, "_get_fmu_state") INTERN(n_set_state, "_set_fmu_state")
    INTERN(n_state_to_bytes, "_fmu_state_to_bytes") INTERN(n_state_from_bytes, "_fmu_state_from_bytes")
    INTERN(n_get_log_queue, "_get_log_queue") INTERN(n_access_function, "_qcs_access_function")
#undef INTERN
    return 1;
}

/* Once per process (per load of this library): the C-API, the interpreter, the helper. */
static int start_python(const char *resources, char *err, size_t errlen)
{
    pthread_mutex_lock(&g_start_lock);
    int ok = g_started;
    if (!ok) {
        char *config = read_text_file(resources, "qcs_python.txt");
        ok = find_python(config, err, errlen);
        if (ok && !p_Py_IsInitialized()) {
            g_own_interpreter = 1;
            choose_python_paths(config);
            p_Py_InitializeEx(0); /* 0: the host keeps its own signal handlers (SIGINT) */
            ok = p_Py_IsInitialized() && load_helpers(config, err, errlen);
            p_PyEval_SaveThread(); /* release the GIL; every call takes it with PyGILState_Ensure */
        } else if (ok) {
            int gil = p_PyGILState_Ensure();
            ok = load_helpers(config, err, errlen);
            p_PyGILState_Release(gil);
        }
        free(config);
        g_started = ok;
    }
    pthread_mutex_unlock(&g_start_lock);
    return ok;
}

/* ---------------------------------------------------------------------------------- the slave object */

/* Forget the access functions (they belong to the slave object); GIL held. */
static void clear_plans(Slave *s)
{
    for (int slot = 0; slot < PLAN_SLOTS; slot++)
        for (int way = 0; way < PLAN_WAYS; way++) {
            Plan *p = &s->plans[slot][way];
            decref(p->fn), free(p->vrs);
            p->fn = NULL, p->vrs = NULL, p->nvr = 0;
        }
    decref(s->access_function);
    s->access_function = NULL;
}

/* A new slave object (pythonfmu's keyword arguments), replacing any previous one; GIL held. */
static int create_python_slave(Slave *s)
{
    clear_plans(s);
    decref(s->inst), decref(s->log_queue);
    s->inst = s->log_queue = NULL;
    PyObject *args = p_PyTuple_New(0), *kwargs = p_PyDict_New();
    PyObject *name = p_PyUnicode_FromString(s->name), *res = p_PyUnicode_DecodeFSDefault(s->resources);
    PyObject *logger = p_PyLong_FromUnsignedLong((unsigned long)(size_t)s);
    PyObject *visible = p_PyLong_FromLong(s->visible);
    if (args && kwargs && name && res && logger && visible
        && p_PyDict_SetItemString(kwargs, "instance_name", name) == 0
        && p_PyDict_SetItemString(kwargs, "resources", res) == 0
        && p_PyDict_SetItemString(kwargs, "logger", logger) == 0
        && p_PyDict_SetItemString(kwargs, "visible", visible) == 0)
        s->inst = p_PyObject_Call(s->cls, args, kwargs);
    if (s->inst) s->log_queue = p_PyObject_CallMethodObjArgs(s->inst, n_get_log_queue, NULL);
    if (s->inst && s->log_queue && !(s->access_function = p_PyObject_GetAttr(s->inst, n_access_function)))
        p_PyErr_Clear(); /* not one of our shells: pythonfmu's methods it is */
    decref(args), decref(kwargs), decref(name), decref(res), decref(logger), decref(visible);
    return s->inst && s->log_queue;
}

/* "file:///a%20b/resources", "file://localhost/...", "file:/..." or a plain path -> "/a b/resources". */
static char *resource_path(const char *uri)
{
    const char *p = uri ? uri : "";
    if (strncmp(p, "file://localhost/", 17) == 0) p += 16;
    else if (strncmp(p, "file:///", 8) == 0) p += 7;
    else if (strncmp(p, "file:/", 6) == 0) p += 5;
    char *out = malloc(strlen(p) + 1), *o = out;
    if (!out) return NULL;
    for (; *p; p++) {
        unsigned int byte;
        if (p[0] == '%' && p[1] && p[2] && sscanf(p + 1, "%2x", &byte) == 1) {
            *o++ = (char)byte;
            p += 2;
        } else {
            *o++ = *p;
        }
    }
    *o = '\0';
    size_t n = strlen(out);
    while (n > 1 && out[n - 1] == '/') out[--n] = '\0';
    return out;
}

static void free_slave(Slave *s)
{
    if (!s) return;
    for (size_t i = 0; i < s->n_categories; i++) free(s->categories[i]);
    free(s->categories);
    free(s->name);
    free(s->resources);
    free(s);
}

/* ------------------------------------------------------------------------------ calls into Python */

/* ENTER_AS/LEAVE/FAIL_AS bracket a call into Python (the GIL, the log queue, a failure's report) in a function
 * that reports as ``fn``; ENTER and FAIL report as the function they are in. */
#define ENTER_AS(s, fn)                                                                    \
    if ((s)->dead) {                                                                       \
        slave_logf((s), QCS_ERROR, "%s called after a fatal error", (fn));                \
        return QCS_ERROR;                                                                  \
    }                                                                                      \
    int gil_ = p_PyGILState_Ensure()
#define ENTER(s) ENTER_AS(s, __func__)
#define LEAVE(s, status)                                                                   \
    do {                                                                                   \
        drain_log_queue(s);                                                                \
        p_PyGILState_Release(gil_);                                                        \
        return (status);                                                                   \
    } while (0)
#define FAIL_AS(s, fn)                                                                     \
    do {                                                                                   \
        int st_ = python_failed((s), (fn));                                                \
        p_PyGILState_Release(gil_);                                                        \
        return st_;                                                                        \
    } while (0)
#define FAIL(s) FAIL_AS(s, __func__)

/* Call a method with the given arguments; the result is discarded. */
#define CALL_VOID(s, fn, name, ...)                                                        \
    do {                                                                                   \
        PyObject *r_ = p_PyObject_CallMethodObjArgs((s)->inst, name, __VA_ARGS__);          \
        if (!r_) FAIL_AS(s, fn);                                                           \
        decref(r_);                                                                        \
    } while (0)

static PyObject *vr_list(const QcsVr vr[], size_t nvr)
{
    PyObject *list = p_PyList_New((Py_ssize_t)nvr);
    for (size_t i = 0; list && i < nvr; i++) p_PyList_SetItem(list, (Py_ssize_t)i, p_PyLong_FromUnsignedLong(vr[i]));
    return list;
}

/* The access function for these references (borrowed: the cache holds it), asked for on a miss; None when the
 * shell keeps no plan for them (not yet, or its cache is full: this call goes through the slave's method, and
 * the next miss asks again); NULL with a
 * Python exception when the shell refuses them (an unknown reference, another type). */
static PyObject *access_function(Slave *s, int slot, const QcsVr vr[], size_t nvr)
{
    Plan *ways = s->plans[slot];
    size_t bytes = nvr * sizeof *vr;
    for (int way = 0; way < PLAN_WAYS; way++)
        if (ways[way].fn && ways[way].nvr == nvr && (!nvr || memcmp(ways[way].vrs, vr, bytes) == 0))
            return ways[way].fn;
    PyObject *vrs = vr_list(vr, nvr), *code = p_PyLong_FromLong(slot);
    PyObject *fn = vrs && code ? p_PyObject_CallFunctionObjArgs(s->access_function, code, vrs, NULL) : NULL;
    decref(vrs), decref(code);
    if (!fn || fn == g_none) {
        decref(fn);
        return fn; /* None stays alive without our reference */
    }
    QcsVr *copy = malloc(bytes ? bytes : 1);
    if (!copy) {
        decref(fn);
        p_PyErr_SetString(g_value_error, "out of memory for the value references");
        return NULL;
    }
    memcpy(copy, vr, bytes);
    Plan *p = &ways[s->next_way[slot]++ % PLAN_WAYS];
    decref(p->fn), free(p->vrs);
    p->nvr = nvr, p->vrs = copy, p->fn = fn;
    return fn;
}

/* Setters: a list of values to the access function of these references (a shell), else the list of
 * references and the list of values to the slave's set_<type>. */
static PyObject *set_values(Slave *s, int slot, PyObject *method, const QcsVr vr[], size_t nvr,
                            PyObject *vals)
{
    if (!vals) return NULL;
    PyObject *fn = s->access_function ? access_function(s, slot, vr, nvr) : g_none;
    if (!fn) return NULL;
    if (fn != g_none) return p_PyObject_CallFunctionObjArgs(fn, vals, NULL);
    PyObject *vrs = vr_list(vr, nvr);
    PyObject *r = vrs ? p_PyObject_CallMethodObjArgs(s->inst, method, vrs, vals, NULL) : NULL;
    decref(vrs);
    return r;
}

/* Getters: the access function of these references (a shell) or the slave's get_<type>(vrs) returns a list
 * of nvr values. */
static PyObject *get_values(Slave *s, int slot, PyObject *method, const QcsVr vr[], size_t nvr)
{
    PyObject *r, *fn = s->access_function ? access_function(s, slot, vr, nvr) : g_none;
    if (!fn) {
        r = NULL;
    } else if (fn != g_none) {
        r = p_PyObject_CallFunctionObjArgs(fn, NULL);
    } else {
        PyObject *vrs = vr_list(vr, nvr);
        r = vrs ? p_PyObject_CallMethodObjArgs(s->inst, method, vrs, NULL) : NULL;
        decref(vrs);
    }
    if (r && p_PyList_Size(r) != (Py_ssize_t)nvr) {
        decref(r);
        if (!p_PyErr_Occurred())
            p_PyErr_SetString(g_value_error, "the slave's getter did not return a list of one value per reference");
        return NULL;
    }
    return r;
}

/* ------------------------------------------------------------------- the FMI calls, for either version */

/* A new Slave for instance ``name`` of the FMU whose resources are at ``resource_location`` (a file: URI or a
 * path); the binary then sets its host fields and calls start_slave. NULL when out of memory. */
static Slave *new_slave(const char *instantiate, const char *name, const char *resource_location, int visible,
                        int logging_on)
{
    Slave *s = calloc(1, sizeof *s);
    if (!s || !(s->name = strdup(name)) || !(s->resources = resource_path(resource_location))) {
        free_slave(s);
        return NULL;
    }
    s->instantiate = instantiate;
    s->visible = visible ? 1 : 0;
    s->logging_on = logging_on ? 1 : 0;
    s->last_successful_time = 0.0 / 0.0;
    return s;
}

/* Start Python (once per process) and create the slave object; 0 after reporting why (then free_slave). */
static int start_slave(Slave *s)
{
    char err[4 * PATH_MAX], needs[2 * PATH_MAX + 512]; /* err: find_python lists the libpythons it tried */
    if (!start_python(s->resources, err, sizeof err)) {
        describe_needs(s->resources, needs, sizeof needs);
        size_t n = strlen(err) + strlen(needs) + 4;
        char *text = malloc(n);
        if (text) snprintf(text, n, "%s. %s", err, needs);
        report_start_failure(s, QCS_FATAL, text ? text : err);
        free(text);
        return 0;
    }
    int gil = p_PyGILState_Ensure();
    PyObject *res = p_PyUnicode_DecodeFSDefault(s->resources);
    s->cls = res ? p_PyObject_CallFunctionObjArgs(g_load_slave_class, res, NULL) : NULL;
    decref(res);
    s->instantiating = 1;
    int ok = s->cls && create_python_slave(s);
    if (!ok) {
        python_failed(s, s->instantiate);
        describe_needs(s->resources, needs, sizeof needs);
        report_start_failure(s, QCS_FATAL, needs);
        decref(s->inst), decref(s->log_queue), decref(s->cls);
    }
    s->instantiating = 0;
    p_PyGILState_Release(gil);
    return ok;
}

static void release_slave(Slave *s)
{
    if (!s) return;
    int gil = p_PyGILState_Ensure();
    if (!s->dead) drain_log_queue(s);
    clear_plans(s);
    decref(s->strings), decref(s->log_queue), decref(s->inst), decref(s->cls);
    if (g_own_interpreter) decref(p_PyObject_CallFunctionObjArgs(g_flush_std_streams, NULL));
    if (p_PyErr_Occurred()) p_PyErr_Clear();
    p_PyGILState_Release(gil);
    free_slave(s);
}

static int set_debug_logging(Slave *s, int logging_on, size_t n_categories, const char *const categories[])
{
    for (size_t i = 0; i < s->n_categories; i++) free(s->categories[i]);
    free(s->categories);
    s->categories = NULL;
    s->n_categories = 0;
    s->logging_on = logging_on ? 1 : 0;
    if (n_categories) {
        if (!(s->categories = calloc(n_categories, sizeof *s->categories))) return QCS_ERROR;
        for (size_t i = 0; i < n_categories; i++)
            if ((s->categories[i] = strdup(categories[i] ? categories[i] : ""))) s->n_categories++;
    }
    return QCS_OK;
}

static int setup_experiment(Slave *s, const char *fn, int tolerance_defined, double tolerance, double start_time,
                            int stop_time_defined, double stop_time)
{
    ENTER_AS(s, fn);
    PyObject *start = p_PyFloat_FromDouble(start_time);
    PyObject *stop = stop_time_defined ? p_PyFloat_FromDouble(stop_time) : (p_Py_IncRef(g_none), g_none);
    PyObject *tol = tolerance_defined ? p_PyFloat_FromDouble(tolerance) : (p_Py_IncRef(g_none), g_none);
    PyObject *r = p_PyObject_CallMethodObjArgs(s->inst, n_setup_experiment, start, stop, tol, NULL);
    decref(start), decref(stop), decref(tol);
    if (!r) FAIL_AS(s, fn);
    decref(r);
    LEAVE(s, QCS_OK);
}

/* A method of the slave without arguments (enter/exit_initialization_mode, terminate). */
static int call_slave(Slave *s, const char *fn, PyObject *method)
{
    ENTER_AS(s, fn);
    CALL_VOID(s, fn, method, NULL);
    LEAVE(s, QCS_OK);
}

static int reset_slave(Slave *s, const char *fn)
{
    ENTER_AS(s, fn);
    if (!create_python_slave(s)) FAIL_AS(s, fn);
    s->last_successful_time = 0.0 / 0.0;
    s->wants_to_terminate = 0;
    LEAVE(s, QCS_OK);
}

/* OK, or Discard when the slave's do_step returned False (pythonfmu: it asks to stop; wants_to_terminate). */
static int do_step(Slave *s, const char *fn, double t, double h)
{
    ENTER_AS(s, fn);
    PyObject *t_ = p_PyFloat_FromDouble(t), *h_ = p_PyFloat_FromDouble(h);
    PyObject *r = p_PyObject_CallMethodObjArgs(s->inst, n_do_step, t_, h_, NULL);
    decref(t_), decref(h_);
    if (!r) FAIL_AS(s, fn);
    int ok = p_PyObject_IsTrue(r);
    decref(r);
    if (ok < 0) FAIL_AS(s, fn);
    if (ok) {
        s->last_successful_time = t + h;
        LEAVE(s, QCS_OK);
    }
    s->last_successful_time = t;
    s->wants_to_terminate = 1;
    LEAVE(s, QCS_DISCARD);
}

/* set_<name>(s, fn, vr, nvr, values) and get_<name>(...): the values of these (FMI 2) value references. */
#define QCS_SETTER(name, ctype, slot, method, make)                                        \
    static int set_##name(Slave *s, const char *fn, const QcsVr vr[], size_t nvr, const ctype value[]) \
    {                                                                                      \
        ENTER_AS(s, fn);                                                                   \
        PyObject *vals = p_PyList_New((Py_ssize_t)nvr);                                    \
        for (size_t i = 0; vals && i < nvr; i++) p_PyList_SetItem(vals, (Py_ssize_t)i, make(value[i])); \
        PyObject *r = set_values(s, SLOT_SET + (slot), method, vr, nvr, vals);             \
        decref(vals);                                                                      \
        if (!r) FAIL_AS(s, fn);                                                            \
        decref(r);                                                                         \
        LEAVE(s, QCS_OK);                                                                  \
    }
#define QCS_GETTER(name, ctype, slot, method, convert)                                     \
    static int get_##name(Slave *s, const char *fn, const QcsVr vr[], size_t nvr, ctype value[]) \
    {                                                                                      \
        ENTER_AS(s, fn);                                                                   \
        PyObject *r = get_values(s, slot, method, vr, nvr);                                \
        if (!r) FAIL_AS(s, fn);                                                            \
        for (size_t i = 0; i < nvr; i++) {                                                 \
            PyObject *item = p_PyList_GetItem(r, (Py_ssize_t)i);                           \
            convert;                                                                       \
        }                                                                                  \
        decref(r);                                                                         \
        if (p_PyErr_Occurred()) FAIL_AS(s, fn);                                            \
        LEAVE(s, QCS_OK);                                                                  \
    }

#define MAKE_REAL(v) p_PyFloat_FromDouble(v)
#define MAKE_INTEGER(v) p_PyLong_FromLong(v)
#define MAKE_BOOLEAN(v) p_PyBool_FromLong(v)
#define MAKE_STRING(v) p_PyUnicode_FromString((v) ? (v) : "")
QCS_SETTER(reals, double, 0, n_set_real, MAKE_REAL)
QCS_SETTER(integers, int, 1, n_set_integer, MAKE_INTEGER)
QCS_SETTER(strings, char *const, 3, n_set_string, MAKE_STRING)
QCS_GETTER(reals, double, 0, n_get_real, value[i] = p_PyFloat_AsDouble(item))
QCS_GETTER(integers, int, 1, n_get_integer, value[i] = (int)p_PyLong_AsLong(item))
/* (the Booleans are an int in FMI 2 and a bool in FMI 3: each binary instantiates its own) */

/* The strings stay valid until the next get_strings on this instance (kept in s->strings). */
static int get_strings(Slave *s, const char *fn, const QcsVr vr[], size_t nvr, const char *value[])
{
    ENTER_AS(s, fn);
    PyObject *r = get_values(s, 3, n_get_string, vr, nvr);
    if (!r) FAIL_AS(s, fn);
    PyObject *keep = p_PyList_New((Py_ssize_t)nvr);
    for (size_t i = 0; keep && i < nvr; i++) {
        PyObject *b = utf8_of(p_PyList_GetItem(r, (Py_ssize_t)i));
        value[i] = b ? p_PyBytes_AsString(b) : "";
        if (b) p_PyList_SetItem(keep, (Py_ssize_t)i, b);
    }
    decref(r);
    if (!keep || p_PyErr_Occurred()) {
        decref(keep);
        FAIL_AS(s, fn);
    }
    decref(s->strings);
    s->strings = keep;
    LEAVE(s, QCS_OK);
}

/* ------------------------------------------------------------------------------------- FMU state */

/* An FMU state is the Python object _get_fmu_state returns (a reference held by the host's pointer). */
static int get_state(Slave *s, const char *fn, void **state)
{
    ENTER_AS(s, fn);
    PyObject *r = p_PyObject_CallMethodObjArgs(s->inst, n_get_state, NULL);
    if (!r) FAIL_AS(s, fn);
    decref((PyObject *)*state); /* FMI: a non-NULL *state is a previous state of ours to overwrite */
    *state = r;
    LEAVE(s, QCS_OK);
}

static int set_state(Slave *s, const char *fn, void *state)
{
    ENTER_AS(s, fn);
    if (!state) {
        slave_logf(s, QCS_ERROR, "%s: the state is NULL", fn);
        LEAVE(s, QCS_ERROR);
    }
    CALL_VOID(s, fn, n_set_state, (PyObject *)state, NULL);
    LEAVE(s, QCS_OK);
}

static int free_state(void **state)
{
    if (!state || !*state) return QCS_OK;
    int gil = p_PyGILState_Ensure();
    decref((PyObject *)*state);
    p_PyGILState_Release(gil);
    *state = NULL;
    return QCS_OK;
}

/* pythonfmu calls the (static) byte converters on the class. */
static PyObject *state_bytes(Slave *s, void *state)
{
    return p_PyObject_CallMethodObjArgs(s->cls, n_state_to_bytes, (PyObject *)state, NULL);
}

static int serialized_state_size(Slave *s, const char *fn, void *state, size_t *size)
{
    ENTER_AS(s, fn);
    PyObject *b = state_bytes(s, state);
    if (!b) FAIL_AS(s, fn);
    Py_ssize_t n = p_PyBytes_Size(b);
    decref(b);
    if (n < 0) FAIL_AS(s, fn);
    *size = (size_t)n;
    LEAVE(s, QCS_OK);
}

static int serialize_state(Slave *s, const char *fn, void *state, char bytes[], size_t size)
{
    ENTER_AS(s, fn);
    PyObject *b = state_bytes(s, state);
    if (!b) FAIL_AS(s, fn);
    Py_ssize_t n = p_PyBytes_Size(b);
    char *data = p_PyBytes_AsString(b);
    if (n < 0 || !data) {
        decref(b);
        FAIL_AS(s, fn);
    }
    if ((size_t)n != size) {
        decref(b);
        slave_logf(s, QCS_ERROR, "%s: buffer of %zu bytes for a state of %zd bytes", fn, size, n);
        LEAVE(s, QCS_ERROR);
    }
    memcpy(bytes, data, size);
    decref(b);
    LEAVE(s, QCS_OK);
}

static int deserialize_state(Slave *s, const char *fn, const char bytes[], size_t size, void **state)
{
    ENTER_AS(s, fn);
    PyObject *b = p_PyBytes_FromStringAndSize(bytes, (Py_ssize_t)size);
    PyObject *r = b ? p_PyObject_CallMethodObjArgs(s->cls, n_state_from_bytes, b, NULL) : NULL;
    decref(b);
    if (!r) FAIL_AS(s, fn);
    *state = r;
    LEAVE(s, QCS_OK);
}

#endif /* QCS_PYTHON_EMBED_H */
