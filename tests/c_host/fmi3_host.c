/* A bare FMI 3.0 co-simulation host, as a C/C++ tool would be: the FMU's binary dlopened, no Python in the
 * process until the FMU brings it. fmi2_host.c's FMI 3 counterpart, general enough for any FMI 3 co-simulation
 * FMU whose variables are numbers, Booleans or Strings.
 *
 *   fmi3_host FMU_DIR SCRIPT
 *
 * FMU_DIR  the extracted FMU: its binary is FMU_DIR/binaries/x86_64-linux/<model>.so, its resourcePath
 *          FMU_DIR/resources/ (NULL when there is none)
 * SCRIPT   a small text file, one command a line ('#' starts a comment):
 *            model ID            the modelIdentifier                        (required)
 *            token TOKEN         the instantiationToken                     (required)
 *            steps N             fmi3DoStep calls                           (required)
 *            step H              the communication step size                (required)
 *            rounds R            how many times the whole run is repeated   (default 2)
 *            set TYPE VR V...    in Instantiated, before fmi3EnterInitializationMode (start values, parameters)
 *            init TYPE VR V...   in Initialization Mode
 *            at K TYPE VR V...   in Step Mode, just before the step from t_K = K * H (scripted inputs, events);
 *                                its status is printed as "round R at K status S" when not fmi3OK, and the run
 *                                goes on unless it is fmi3Fatal
 *            get TYPE VR COUNT   printed after initialization and after every step
 *          TYPE is Float64, Float32, Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Boolean (0/1,
 *          false/true) or String (one value: the rest of the line, empty when nothing follows VR); V... are the
 *          values of the variable VR (its array elements in row-major order), as many as it holds.
 *
 * Each round dlopens the binary, runs fmi3InstantiateCoSimulation / the sets / fmi3EnterInitializationMode
 * (start 0, stop STEPS * H) / the inits / fmi3ExitInitializationMode / STEPS fmi3DoStep / fmi3Terminate /
 * fmi3FreeInstance, and dlcloses it. Output lines: "round R t v1 v2 ..." with every get's values in order
 * (floats as %.17g, which round-trips a double). Exit status 0 only if every call returned fmi3OK (the `at`
 * sets excepted); the first failing call is named on stderr; 2 for a bad command line or script.
 */
#include <dlfcn.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fmi3Functions.h"

#define MAX_COMMANDS 4096
#define MAX_VALUES 4096
#define MAX_LINE 65536

typedef enum { SET, INIT, AT, GET } When;

typedef enum {
    T_FLOAT64, T_FLOAT32, T_INT8, T_UINT8, T_INT16, T_UINT16, T_INT32, T_UINT32, T_INT64, T_UINT64, T_BOOLEAN,
    T_STRING, N_TYPES
} Type;

static const char *const TYPE_NAMES[N_TYPES] = {"Float64", "Float32", "Int8",   "UInt8",   "Int16",  "UInt16",
                                                "Int32",   "UInt32",  "Int64",  "UInt64",  "Boolean", "String"};

/* One set or get: its values as the widest C type of its kind (converted at the call). */
typedef struct {
    When when;
    long step; /* AT: K */
    Type type;
    fmi3ValueReference vr;
    size_t count;
    double *floats;
    long long *ints;
    unsigned long long *uints;
    char *string;
} Command;

typedef struct {
    char model[256], token[1024];
    long steps, rounds;
    double h;
    Command commands[MAX_COMMANDS];
    size_t n_commands;
} Script;

static void fail_script(const char *path, int line, const char *what, const char *text) {
    fprintf(stderr, "fmi3_host: %s, line %d: %s%s%s\n", path, line, what, text ? ": " : "", text ? text : "");
    exit(2);
}

static Type parse_type(const char *path, int line, const char *name) {
    for (int t = 0; t < N_TYPES; t++)
        if (name && strcmp(name, TYPE_NAMES[t]) == 0) return (Type)t;
    fail_script(path, line, "expected a type (Float64, Float32, Int8 ... UInt64, Boolean, String)", name);
    return T_FLOAT64;
}

static int is_float(Type t) { return t == T_FLOAT64 || t == T_FLOAT32; }
static int is_unsigned(Type t) { return t == T_UINT8 || t == T_UINT16 || t == T_UINT32 || t == T_UINT64; }

static void allocate_values(const char *path, int line, Command *c) {
    c->floats = calloc(MAX_VALUES, sizeof(double));
    c->ints = calloc(MAX_VALUES, sizeof(long long));
    c->uints = calloc(MAX_VALUES, sizeof(unsigned long long));
    if (!c->floats || !c->ints || !c->uints) fail_script(path, line, "out of memory", NULL);
}

/* The values after TYPE VR on a set/init/at line (rest: what strtok has not read yet). */
static void parse_values(const char *path, int line, Command *c, char *rest) {
    if (c->type == T_STRING) {
        while (rest && (*rest == ' ' || *rest == '\t')) rest++;
        c->string = strdup(rest ? rest : ""); /* nothing after VR: the empty String */
        if (!c->string) fail_script(path, line, "out of memory", NULL);
        c->count = 1;
        return;
    }
    allocate_values(path, line, c);
    for (char *token = strtok(rest, " \t"); token; token = strtok(NULL, " \t")) {
        if (c->count == MAX_VALUES) fail_script(path, line, "more values than the host takes (4096)", NULL);
        char *end;
        errno = 0;
        if (c->type == T_BOOLEAN) {
            const int truth = strcmp(token, "1") == 0 || strcmp(token, "true") == 0;
            if (!truth && strcmp(token, "0") != 0 && strcmp(token, "false") != 0)
                fail_script(path, line, "a Boolean is 0, 1, false or true", token);
            c->ints[c->count++] = truth;
            continue;
        }
        if (is_float(c->type)) c->floats[c->count] = strtod(token, &end);
        else if (is_unsigned(c->type)) c->uints[c->count] = strtoull(token, &end, 10);
        else c->ints[c->count] = strtoll(token, &end, 10);
        if (*end || errno) fail_script(path, line, "not a number of the variable's type", token);
        c->count++;
    }
    if (c->count == 0) fail_script(path, line, "a set needs at least one value", NULL);
}

static void read_script(const char *path, Script *s) {
    struct stat st;
    if (stat(path, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size > 16 * 1024 * 1024)
        fail_script(path, 0, "expected a regular file of at most 16 MiB", NULL);
    FILE *f = fopen(path, "r");
    if (!f) fail_script(path, 0, "cannot be read", strerror(errno));
    static char text[MAX_LINE];
    memset(s, 0, sizeof *s);
    s->rounds = 2;
    s->steps = -1;
    int line = 0;
    while (fgets(text, sizeof text, f)) {
        line++;
        char *hash = strchr(text, '#');
        if (hash) *hash = '\0';
        text[strcspn(text, "\r\n")] = '\0';
        char *word = strtok(text, " \t");
        if (!word) continue;
        char *arg = strtok(NULL, " \t");
        if (strcmp(word, "model") == 0 && arg) snprintf(s->model, sizeof s->model, "%s", arg);
        else if (strcmp(word, "token") == 0 && arg) snprintf(s->token, sizeof s->token, "%s", arg);
        else if (strcmp(word, "steps") == 0 && arg) s->steps = strtol(arg, NULL, 10);
        else if (strcmp(word, "step") == 0 && arg) s->h = strtod(arg, NULL);
        else if (strcmp(word, "rounds") == 0 && arg) s->rounds = strtol(arg, NULL, 10);
        else if (strcmp(word, "set") == 0 || strcmp(word, "init") == 0 || strcmp(word, "at") == 0 ||
                 strcmp(word, "get") == 0) {
            if (s->n_commands == MAX_COMMANDS) fail_script(path, line, "more commands than the host takes", NULL);
            Command *c = &s->commands[s->n_commands++];
            c->when = word[0] == 's' ? SET : word[0] == 'i' ? INIT : word[0] == 'a' ? AT : GET;
            if (c->when == AT) {
                char *end;
                c->step = arg ? strtol(arg, &end, 10) : -1;
                if (!arg || *end || c->step < 0) fail_script(path, line, "expected at K TYPE VR V...", NULL);
                arg = strtok(NULL, " \t");
            }
            c->type = parse_type(path, line, arg);
            char *vr = strtok(NULL, " \t"), *end;
            if (!vr) fail_script(path, line, "expected a value reference after the type", NULL);
            c->vr = (fmi3ValueReference)strtoul(vr, &end, 10);
            if (*end) fail_script(path, line, "not a value reference", vr);
            if (c->when == GET) {
                char *count = strtok(NULL, " \t");
                c->count = count ? strtoul(count, &end, 10) : 0;
                if (!count || *end || c->count == 0 || c->count > MAX_VALUES)
                    fail_script(path, line, "expected get TYPE VR COUNT (COUNT 1..4096)", NULL);
                if (c->type == T_STRING && c->count != 1) fail_script(path, line, "a String get has COUNT 1", NULL);
                allocate_values(path, line, c);
            } else {
                parse_values(path, line, c, strtok(NULL, ""));
            }
        } else {
            fail_script(path, line, "expected model, token, steps, step, rounds, set, init, at or get", word);
        }
    }
    fclose(f);
    if (!s->model[0] || !s->token[0] || s->steps < 0 || !(s->h > 0.0) || s->rounds < 1)
        fail_script(path, line, "model, token, steps (>= 0), step (> 0) and rounds (>= 1) are required", NULL);
}

/* ------------------------------------------------------------------------------------------ the FMU */
typedef struct {
    void *lib;
    fmi3InstantiateCoSimulationTYPE *instantiate;
    fmi3EnterInitializationModeTYPE *enter;
    fmi3ExitInitializationModeTYPE *exit_init;
    fmi3DoStepTYPE *do_step;
    fmi3TerminateTYPE *terminate;
    fmi3FreeInstanceTYPE *free_instance;
    void *get[N_TYPES], *set[N_TYPES];
} Api;

static void *resolve(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "fmi3_host: %s missing from the FMU binary: %s\n", name, dlerror());
        exit(3);
    }
    return f;
}

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    fprintf(stderr, "[%s] status %d %s: %s\n", env ? (const char *)env : "?", (int)status, category ? category : "",
            message ? message : "");
}

/* The call of a set or get on the FMU, its values converted to the variable's C type. */
#define NUMBERS(CTYPE, SOURCE)                                                                                 \
    do {                                                                                                       \
        CTYPE buffer[MAX_VALUES];                                                                              \
        if (setting) {                                                                                         \
            for (size_t i = 0; i < c->count; i++) buffer[i] = (CTYPE)c->SOURCE[i];                             \
            return ((fmi3Status(*)(fmi3Instance, const fmi3ValueReference *, size_t, const CTYPE *, size_t))   \
                        api->set[c->type])(instance, &c->vr, 1, buffer, c->count);                             \
        }                                                                                                      \
        fmi3Status status = ((fmi3Status(*)(fmi3Instance, const fmi3ValueReference *, size_t, CTYPE *,         \
                                            size_t))api->get[c->type])(instance, &c->vr, 1, buffer, c->count); \
        for (size_t i = 0; i < c->count; i++) c->SOURCE[i] = buffer[i];                                        \
        return status;                                                                                         \
    } while (0)

static fmi3Status transfer(const Api *api, fmi3Instance instance, Command *c, int setting) {
    switch (c->type) {
    case T_FLOAT64: NUMBERS(fmi3Float64, floats);
    case T_FLOAT32: NUMBERS(fmi3Float32, floats);
    case T_INT8: NUMBERS(fmi3Int8, ints);
    case T_UINT8: NUMBERS(fmi3UInt8, uints);
    case T_INT16: NUMBERS(fmi3Int16, ints);
    case T_UINT16: NUMBERS(fmi3UInt16, uints);
    case T_INT32: NUMBERS(fmi3Int32, ints);
    case T_UINT32: NUMBERS(fmi3UInt32, uints);
    case T_INT64: NUMBERS(fmi3Int64, ints);
    case T_UINT64: NUMBERS(fmi3UInt64, uints);
    case T_BOOLEAN: NUMBERS(fmi3Boolean, ints);
    case T_STRING:
        if (setting) {
            fmi3String value = c->string;
            return ((fmi3SetStringTYPE *)api->set[T_STRING])(instance, &c->vr, 1, &value, 1);
        } else {
            fmi3String value = NULL;
            fmi3Status status = ((fmi3GetStringTYPE *)api->get[T_STRING])(instance, &c->vr, 1, &value, 1);
            free(c->string);
            c->string = strdup(value ? value : "");
            return status;
        }
    default: return fmi3Fatal;
    }
}

static void print_values(long round, double t, Script *s) {
    printf("round %ld %.17g", round, t);
    for (size_t j = 0; j < s->n_commands; j++) {
        const Command *c = &s->commands[j];
        if (c->when != GET) continue;
        for (size_t i = 0; i < c->count; i++) {
            if (c->type == T_FLOAT64) printf(" %.17g", c->floats[i]);
            else if (c->type == T_FLOAT32) printf(" %.9g", c->floats[i]);
            else if (c->type == T_STRING) printf(" %s", c->string);
            else if (is_unsigned(c->type)) printf(" %llu", c->uints[i]);
            else printf(" %lld", c->ints[i]);
        }
    }
    putchar('\n');
}

#define CHECK(call)                                                                   \
    do {                                                                              \
        fmi3Status s_ = (call);                                                       \
        if (s_ != fmi3OK) {                                                           \
            fprintf(stderr, "fmi3_host: %s returned status %d\n", #call, (int)s_);    \
            return 1;                                                                 \
        }                                                                             \
    } while (0)

static int run_commands(const Api *api, fmi3Instance instance, Script *s, When when, long round, long step) {
    for (size_t j = 0; j < s->n_commands; j++) {
        Command *c = &s->commands[j];
        if (c->when != when || (when == AT && c->step != step)) continue;
        fmi3Status status = transfer(api, instance, c, when != GET);
        if (when == AT) {
            if (status != fmi3OK) printf("round %ld at %ld status %d\n", round, step, (int)status);
            if (status == fmi3Fatal) return 1;
        } else if (status != fmi3OK) {
            fprintf(stderr, "fmi3_host: fmi3%s%s of value reference %u returned status %d\n",
                    when == GET ? "Get" : "Set", TYPE_NAMES[c->type], c->vr, (int)status);
            return 1;
        }
    }
    return 0;
}

static int run_round(long round, const char *binary, const char *resources, Script *s) {
    Api api;
    api.lib = dlopen(binary, RTLD_NOW | RTLD_LOCAL);
    if (!api.lib) {
        fprintf(stderr, "fmi3_host: dlopen %s: %s\n", binary, dlerror());
        return 1;
    }
    api.instantiate = resolve(api.lib, "fmi3InstantiateCoSimulation");
    api.enter = resolve(api.lib, "fmi3EnterInitializationMode");
    api.exit_init = resolve(api.lib, "fmi3ExitInitializationMode");
    api.do_step = resolve(api.lib, "fmi3DoStep");
    api.terminate = resolve(api.lib, "fmi3Terminate");
    api.free_instance = resolve(api.lib, "fmi3FreeInstance");
    for (int t = 0; t < N_TYPES; t++) {
        char name[32];
        snprintf(name, sizeof name, "fmi3Get%s", TYPE_NAMES[t]);
        api.get[t] = resolve(api.lib, name);
        snprintf(name, sizeof name, "fmi3Set%s", TYPE_NAMES[t]);
        api.set[t] = resolve(api.lib, name);
    }
    char name[32];
    snprintf(name, sizeof name, "host_round_%ld", round);
    fmi3Instance instance = api.instantiate(name, s->token, resources, fmi3False, fmi3True, fmi3False, fmi3False,
                                            NULL, 0, name, logger, NULL);
    if (!instance) {
        fprintf(stderr, "fmi3_host: fmi3InstantiateCoSimulation returned NULL in round %ld\n", round);
        return 1;
    }
    if (run_commands(&api, instance, s, SET, round, 0)) return 1;
    CHECK(api.enter(instance, fmi3False, 0.0, 0.0, fmi3True, (double)s->steps * s->h));
    if (run_commands(&api, instance, s, INIT, round, 0)) return 1;
    CHECK(api.exit_init(instance));
    double t = 0.0;
    if (run_commands(&api, instance, s, GET, round, 0)) return 1;
    print_values(round, t, s);
    for (long k = 0; k < s->steps; k++) {
        if (run_commands(&api, instance, s, AT, round, k)) return 1;
        fmi3Boolean event = fmi3False, terminate = fmi3False, early = fmi3False;
        fmi3Float64 reached = 0.0;
        CHECK(api.do_step(instance, t, s->h, fmi3True, &event, &terminate, &early, &reached));
        if (early) {
            fprintf(stderr, "fmi3_host: fmi3DoStep returned early (at t = %.17g) though not allowed\n", reached);
            return 1;
        }
        t = (double)(k + 1) * s->h;
        if (run_commands(&api, instance, s, GET, round, 0)) return 1;
        print_values(round, t, s);
        if (terminate) {
            printf("round %ld terminated by the FMU at %.17g\n", round, t);
            break;
        }
    }
    CHECK(api.terminate(instance));
    api.free_instance(instance);
    fflush(stdout);
    if (dlclose(api.lib) != 0) {
        fprintf(stderr, "fmi3_host: dlclose: %s\n", dlerror());
        return 1;
    }
    return 0;
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s FMU_DIR SCRIPT (see the comment at the top of fmi3_host.c)\n", argv[0]);
        return 2;
    }
    static Script script;
    read_script(argv[2], &script);
    char binary[4096], resources[4096];
    snprintf(binary, sizeof binary, "%s/binaries/x86_64-linux/%s.so", argv[1], script.model);
    snprintf(resources, sizeof resources, "%s/resources/", argv[1]);
    struct stat st;
    const char *resource_path = stat(resources, &st) == 0 && S_ISDIR(st.st_mode) ? resources : NULL;
    for (long r = 1; r <= script.rounds; r++)
        if (run_round(r, binary, resource_path, &script) != 0) return 1;
    return 0;
}
