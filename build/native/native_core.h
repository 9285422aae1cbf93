/* The core of the project's native FMI layers: what fmi2_native.c (FMI 2.0) and fmi3_native.c (FMI 3.0)
 * share, included by each after it has defined
 *   FMI            the prefix its messages name functions with ("fmi2", "fmi3"),
 *   FN_SET_STATE   its function that restores an FMU state, FN_RESET its reset function,
 *   FN_EXIT_INIT   its function that leaves initialisation, FN_DO_STEP its step function,
 *   CORE_LOGGER    the type of its logging callback,
 * and followed by its own definition of emit() (one log message to the host).
 *
 * One generic core for every FMU: what differs is the generated header "model.h" (the variable
 * table, the token, the engine's messages, the sizes; written by build/native_build.py) and the
 * engine it is linked with (engine_init / engine_step: the Numba kernels compiled ahead of time,
 * lumbar_fmu/fmi/native). No global state: an instance owns one block of doubles (the layout of
 * lumbar_fmu/fmi/native/memory.py) and the contents of its data file.
 *
 * Statuses (the same numbers in FMI 2.0 and 3.0): a call in the wrong mode, an unknown value
 * reference, a set of an output or of a parameter after initialisation, an invalid parameter when
 * initialisation ends, a state that leaves the model's valid range and a malformed FMU state give
 * Error with the reason logged; a NaN, infinite or out-of-range input gives Discard from the step
 * with nothing done. Warnings and errors are always logged; info messages only with debug logging on.
 */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
#else
#include <dlfcn.h>
#endif

#include <cpuid.h>

enum { ST_OK, ST_WARNING, ST_DISCARD, ST_ERROR, ST_FATAL }; /* fmi2Status and fmi3Status alike */
enum { T_REAL, T_INTEGER, T_BOOLEAN };
enum { C_INPUT, C_PARAMETER, C_OUTPUT };
enum { F_RANGE = 1, F_CHECK = 2 };

typedef struct {
    const char *name;
    int type, causality, flags;
    double start, min, max;
    const char *unit;    /* " m/s2" as a message puts it after a value ("" for none or "1") */
    const char *span;    /* the accepted range as a message gives it ("2-40", "-4903 to 4903 m/s2") */
    const char *choices; /* an enumeration's accepted values, "" otherwise */
} Variable;

typedef struct {
    int code;
    const char *format;
} Message;

/* an FMI 3.0 array variable: its name and the value references of its elements (FMI 3.0 only) */
typedef struct {
    const char *name;
    int n;
    int index[32];
} Array;

#include "model.h"

/* memory layout (lumbar_fmu/fmi/native/memory.py) */
enum { H_MAGIC, H_VALUES, H_NV, H_MSG, H_STATE, H_NSTATE, H_MODEL, H_NMODEL, H_WORK, H_NWORK, H_TOTAL,
       H_MODE, H_T0, H_VARIANT };
#define NHEADER 16
#define NMSG 10
#define MSG_CODE 0
#define MSG_LEVEL 1
#define MSG_ARG 2
#define MEMORY_MAGIC 1954051118.0
enum { LEVEL_INFO, LEVEL_WARNING, LEVEL_DISCARD, LEVEL_ERROR };
/* data file (memory.py) */
enum { F_MAGIC, F_VERSION, F_NV, F_NSTATE, F_NWORK, F_NMODEL, F_NSEL, F_NVAR, F_HASH_HI, F_HASH_LO };
#define NFILE_HEADER 16
#define F_MAGIC_VALUE 1280658753.0
#define F_FORMAT 1.0

enum { MODE_INSTANTIATED = 1, MODE_INIT, MODE_STEP, MODE_FAILED, MODE_ERROR, MODE_TERMINATED };
static const char *const MODE_NAMES[] = {"?", "instantiated", "initialization", "step", "step failed",
                                         "error", "terminated"};

#define INSTANCE_MAGIC 0x4c554d4241464d55ULL /* "LUMBAFMU" */
#define STATE_MAGIC 0x4c554d4253544154ULL    /* "LUMBSTAT" */
#define MIN_STEP 1e-9
#define MAX_STEP 10.0

/* the engine (object code from lumbar_fmu.fmi.native.objects), for any x86-64 and for x86-64-v3 */
extern int32_t engine_init(double *mem);
extern int32_t engine_step(double *mem, double h);
extern int32_t engine_init_v3(double *mem);
extern int32_t engine_step_v3(double *mem, double h);
typedef int32_t (*EngineInit)(double *);
typedef int32_t (*EngineStep)(double *, double);


typedef struct {
    uint64_t magic;
    CORE_LOGGER logger;
    void *env;
    char *name;
    int logging;
    double *mem;
    size_t n_mem;
    double *data;
    size_t n_data;
    EngineInit engine_init; /* the CPU level's engine, chosen at instantiation */
    EngineStep engine_step;
    const char *cpu;
} Instance;

typedef struct {
    uint64_t magic;
    size_t n;
    double mem[];
} State;

static void emit(const Instance *inst, int status, const char *category, const char *message);

/* -- logging ------------------------------------------------------------------------------------ */
static void say(Instance *inst, int status, const char *category, const char *fmt, ...) {
    char buf[2048], esc[4100];
    va_list ap;
    if (!inst || !inst->logger) return;
    if (status == ST_OK && !inst->logging) return;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    /* the text itself is the format (hosts that do not format varargs still read it), any % doubled */
    for (size_t i = 0, k = 0; i < sizeof esc - 1; i++) {
        if (buf[k] == '%') {
            if (i + 2 >= sizeof esc) break;
            esc[i++] = '%';
        }
        esc[i] = buf[k];
        if (!buf[k++]) break;
    }
    esc[sizeof esc - 1] = 0;
    emit(inst, status, category, esc);
}
#define ERROR(inst, ...) say(inst, ST_ERROR, "logStatusError", __VA_ARGS__)
#define WARNING(inst, ...) say(inst, ST_WARNING, "logStatusWarning", __VA_ARGS__)
#define INFO(inst, ...) say(inst, ST_OK, "logAll", __VA_ARGS__)

/* the engine's message (code, level, arguments) as text: the model's printf formats, a %s takes a
   name of NAMES by index */
static void format_message(const double *msg, char *out, size_t n) {
    const char *fmt = NULL;
    int code = (int)msg[MSG_CODE], arg = 0;
    size_t k = 0;
    for (size_t i = 0; i < sizeof MESSAGES / sizeof MESSAGES[0]; i++)
        if (MESSAGES[i].code == code) fmt = MESSAGES[i].format;
    if (!fmt) {
        snprintf(out, n, "message %d", code);
        return;
    }
    while (*fmt && k + 1 < n) {
        char spec[32], piece[512];
        size_t s = 0;
        if (*fmt != '%') {
            out[k++] = *fmt++;
            continue;
        }
        if (fmt[1] == '%') {
            out[k++] = '%';
            fmt += 2;
            continue;
        }
        spec[s++] = *fmt++;
        while (*fmt && !strchr("diouxXeEfFgGs", *fmt) && s < sizeof spec - 2) spec[s++] = *fmt++;
        if (!*fmt) break;
        spec[s++] = *fmt;
        spec[s] = 0;
        {
            double v = arg < 8 ? msg[MSG_ARG + arg] : 0.0;
            arg++;
            if (*fmt == 's') {
                int j = (int)v;
                snprintf(piece, sizeof piece, spec,
                         (j >= 0 && j < (int)(sizeof NAMES / sizeof NAMES[0])) ? NAMES[j] : "?");
            } else if (strchr("diouxX", *fmt)) {
                snprintf(piece, sizeof piece, spec, (int)v);
            } else {
                snprintf(piece, sizeof piece, spec, v);
            }
        }
        fmt++;
        for (const char *p = piece; *p && k + 1 < n; p++) out[k++] = *p;
    }
    out[k] = 0;
}

/* log the engine's message, if any, and clear it; returns its level (-1: none) */
static int report(Instance *inst, const char *what, const char *suffix) {
    double *msg = inst->mem + (size_t)inst->mem[H_MSG];
    char text[1600];
    int level = (int)msg[MSG_LEVEL];
    if (msg[MSG_CODE] == 0.0) return -1;
    format_message(msg, text, sizeof text);
    if (level >= LEVEL_DISCARD)
        ERROR(inst, "%s: %s%s", what, text, suffix ? suffix : "");
    else if (level == LEVEL_WARNING)
        WARNING(inst, "%s: %s", what, text);
    else
        INFO(inst, "%s", text);
    memset(msg, 0, NMSG * sizeof(double));
    return level;
}

/* -- helpers ------------------------------------------------------------------------------------ *//* -- helpers ------------------------------------------------------------------------------------ */
static Instance *instance_of(void *c) {
    Instance *inst = (Instance *)c;
    return (inst && inst->magic == INSTANCE_MAGIC) ? inst : NULL;
}

static double *values_of(Instance *inst) { return inst->mem + (size_t)inst->mem[H_VALUES]; }
static int mode_of(Instance *inst) { return (int)inst->mem[H_MODE]; }
static void set_mode(Instance *inst, int mode) { inst->mem[H_MODE] = mode; }
static double time_of(Instance *inst) { return inst->mem[H_T0] + inst->mem[(size_t)inst->mem[H_STATE]]; }

static uint64_t fnv1a(const unsigned char *p, size_t n) {
    uint64_t h = 0xcbf29ce484222325ULL;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

static const char *type_name(int t) { return t == T_REAL ? "Real" : t == T_INTEGER ? "Integer" : "Boolean"; }
static const char *causality_name(int c) {
    return c == C_INPUT ? "input" : c == C_PARAMETER ? "parameter" : "output";
}

/* -- the CPU level ----------------------------------------------------------------------------------- */
/* x86-64-v3: AVX, AVX2, FMA, F16C, MOVBE, BMI1, BMI2, LZCNT, with the YMM state enabled by the OS */
static int cpu_has_v3(void) {
    unsigned a, b, c, d, lo, hi;
    if (!__get_cpuid(1, &a, &b, &c, &d)) return 0;
    if (!((c >> 12) & 1) || !((c >> 22) & 1) || !((c >> 27) & 1) || !((c >> 28) & 1) || !((c >> 29) & 1)) return 0;
    __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
    (void)hi;
    if ((lo & 6) != 6) return 0;
    if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return 0;
    if (!((b >> 3) & 1) || !((b >> 5) & 1) || !((b >> 8) & 1)) return 0;
    if (!__get_cpuid(0x80000001, &a, &b, &c, &d) || !((c >> 5) & 1)) return 0;
    return 1;
}

/* the engine for this CPU; LUMBAR_FMU_CPU=x86-64 forces the baseline one (for comparisons) */
static void choose_engine(Instance *inst) {
    const char *force = getenv("LUMBAR_FMU_CPU");
    if (!(force && strcmp(force, "x86-64") == 0) && cpu_has_v3()) {
        inst->engine_init = engine_init_v3;
        inst->engine_step = engine_step_v3;
        inst->cpu = "x86-64-v3";
    } else {
        inst->engine_init = engine_init;
        inst->engine_step = engine_step;
        inst->cpu = "x86-64";
    }
}

/* -- resources ---------------------------------------------------------------------------------- */
static int hexval(int ch) {
    if (ch >= '0' && ch <= '9') return ch - '0';
    if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
    if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
    return -1;
}

/* the folder of the FMU's binary (<fmu>/binaries/<platform>) */
static int library_folder(char *out, size_t n) {
#ifdef _WIN32
    HMODULE h = NULL;
    wchar_t wpath[MAX_PATH];
    char *slash;
    if (!GetModuleHandleExW(GET_MODULE_HANDLE_EX_FLAG_FROM_ADDRESS | GET_MODULE_HANDLE_EX_FLAG_UNCHANGED_REFCOUNT,
                            (LPCWSTR)(void *)&library_folder, &h))
        return 0;
    if (!GetModuleFileNameW(h, wpath, MAX_PATH)) return 0;
    if (!WideCharToMultiByte(CP_UTF8, 0, wpath, -1, out, (int)n, NULL, NULL)) return 0;
    for (char *p = out; *p; p++)
        if (*p == '\\') *p = '/';
    slash = strrchr(out, '/');
    if (!slash) return 0;
    *slash = 0;
    return 1;
#else
    Dl_info info;
    char *slash;
    if (!dladdr((void *)&library_folder, &info) || !info.dli_fname) return 0;
    if (strlen(info.dli_fname) >= n) return 0;
    strcpy(out, info.dli_fname);
    slash = strrchr(out, '/');
    if (!slash) return 0;
    *slash = 0;
    return 1;
#endif
}

/* resourceLocation (a file URI, a plain path, or NULL/empty: next to the binary) -> folder;
   0 with the reason in `why` when it cannot be used */
static int resource_folder(const char *loc, char *out, size_t n, char *why, size_t nwhy) {
    const char *p;
    size_t k = 0;
    if (!loc || !*loc) {
        if (!library_folder(out, n - 20)) {
            snprintf(why, nwhy, "no resourceLocation given and the FMU's binary could not be located");
            return 0;
        }
        strcat(out, "/../../resources");
        return 1;
    }
    if (strncmp(loc, "file:", 5) == 0) {
        p = loc + 5;
        if (strncmp(p, "///", 3) == 0) {
            p += 2;
        } else if (strncmp(p, "//", 2) == 0) {
            const char *host = p + 2, *slash = strchr(host, '/');
            size_t hl = slash ? (size_t)(slash - host) : strlen(host);
            if (!slash) {
                snprintf(why, nwhy, "resourceLocation %s names no path", loc);
                return 0;
            }
            if (hl == 0 || (hl == 9 && strncmp(host, "localhost", 9) == 0)) {
                p = slash;
            } else { /* a UNC path: //host/share/... */
                if (hl + 3 >= n) {
                    snprintf(why, nwhy, "resourceLocation %.200s...: the host name is too long", loc);
                    return 0;
                }
                out[k++] = '/';
                out[k++] = '/';
                memcpy(out + k, host, hl);
                k += hl;
                p = slash;
            }
        }
        for (; *p && k + 1 < n; p++) {
            if (*p == '%' && hexval(p[1]) >= 0 && hexval(p[2]) >= 0) {
                out[k++] = (char)(hexval(p[1]) * 16 + hexval(p[2]));
                p += 2;
            } else {
                out[k++] = *p;
            }
        }
        out[k] = 0;
#ifdef _WIN32
        if (out[0] == '/' && out[1] && out[2] == ':') memmove(out, out + 1, strlen(out));
#endif
    } else if (strstr(loc, "://")) {
        snprintf(why, nwhy, "resourceLocation %s: only file URIs (file:///path, file:/path, file://host/path) "
                 "or plain paths are accepted", loc);
        return 0;
    } else {
        if (strlen(loc) >= n) {
            snprintf(why, nwhy, "resourceLocation %.200s...: the path is too long", loc);
            return 0;
        }
        strcpy(out, loc);
    }
    k = strlen(out);
    while (k > 1 && (out[k - 1] == '/' || out[k - 1] == '\\')) out[--k] = 0;
    if (!k) {
        snprintf(why, nwhy, "resourceLocation %s names no folder", loc);
        return 0;
    }
    return 1;
}

static FILE *open_file(const char *path) {
#ifdef _WIN32
    wchar_t w[4096];
    if (!MultiByteToWideChar(CP_UTF8, 0, path, -1, w, 4096)) return NULL;
    return _wfopen(w, L"rb");
#else
    return fopen(path, "rb");
#endif
}

/* read and check the data file; NULL with the reason in `why` */
static double *load_data(const char *folder, size_t *count, char *why, size_t nwhy) {
    char path[4200];
    FILE *f;
    long size;
    double *d;
    snprintf(path, sizeof path, "%s/%s.bin", folder, MODEL_IDENTIFIER_STRING);
    f = open_file(path);
    if (!f) {
        snprintf(why, nwhy, "cannot open the model data %s (is resourceLocation the FMU's resources folder?)",
                 path);
        return NULL;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (size = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        snprintf(why, nwhy, "cannot read %s", path);
        return NULL;
    }
    if (size < (long)(NFILE_HEADER * sizeof(double)) || size % sizeof(double)) {
        fclose(f);
        snprintf(why, nwhy, "%s is not a model data file of this FMU (%ld bytes)", path, size);
        return NULL;
    }
    d = (double *)malloc((size_t)size);
    if (!d || fread(d, 1, (size_t)size, f) != (size_t)size) {
        fclose(f);
        free(d);
        snprintf(why, nwhy, "cannot read %s", path);
        return NULL;
    }
    fclose(f);
    *count = (size_t)size / sizeof(double);
    {
        uint64_t h = fnv1a((const unsigned char *)(d + NFILE_HEADER), (size_t)size - NFILE_HEADER * sizeof(double));
        size_t k = (size_t)d[F_NSEL], m = (size_t)d[F_NVAR], ok = 1;
        if (d[F_MAGIC] != F_MAGIC_VALUE || d[F_VERSION] != F_FORMAT || d[F_NV] != N_VARIABLES ||
            d[F_NSTATE] != N_STATE || d[F_NWORK] != N_WORK || (double)(h >> 32) != d[F_HASH_HI] ||
            (double)(h & 0xffffffffULL) != d[F_HASH_LO] || k > 16 || m == 0 ||
            NFILE_HEADER + k + m * (k + 2) > *count)
            ok = 0;
        for (size_t i = 0; ok && i < m; i++) {
            const double *row = d + NFILE_HEADER + k + i * (k + 2);
            if (row[k] < 0 || row[k] + row[k + 1] > (double)*count || row[k + 1] > d[F_NMODEL]) ok = 0;
        }
        for (size_t i = 0; ok && i < k; i++)
            if (d[NFILE_HEADER + i] < 0 || d[NFILE_HEADER + i] >= N_VARIABLES) ok = 0;
        if (!ok) {
            free(d);
            snprintf(why, nwhy, "%s is damaged or belongs to another build of %s", path, MODEL_IDENTIFIER_STRING);
            return NULL;
        }
    }
    return d;
}

static void layout(double *mem, size_t n_model) {
    size_t off = NHEADER;
    memset(mem, 0, NHEADER * sizeof(double));
    mem[H_VALUES] = (double)off;
    off += N_VARIABLES;
    mem[H_MSG] = (double)off;
    off += NMSG;
    mem[H_STATE] = (double)off;
    off += N_STATE;
    mem[H_MODEL] = (double)off;
    off += n_model;
    mem[H_WORK] = (double)off;
    off += N_WORK;
    mem[H_MAGIC] = MEMORY_MAGIC;
    mem[H_NV] = N_VARIABLES;
    mem[H_NSTATE] = N_STATE;
    mem[H_NMODEL] = (double)n_model;
    mem[H_NWORK] = N_WORK;
    mem[H_TOTAL] = (double)off;
}

static void start_values(Instance *inst) {
    double *v = values_of(inst);
    for (int i = 0; i < N_VARIABLES; i++) v[i] = VARIABLES[i].causality == C_OUTPUT ? 0.0 : VARIABLES[i].start;
}

static void fresh(Instance *inst) {
    size_t n_model = (size_t)inst->data[F_NMODEL];
    memset(inst->mem, 0, inst->n_mem * sizeof(double));
    layout(inst->mem, n_model);
    start_values(inst);
    set_mode(inst, MODE_INSTANTIATED);
}

/* -- instances ---------------------------------------------------------------------------------- */
/* a new instance for `tmp` (its logger, environment, name and logging set), after the token check:
   the model data from `resource` (a file URI, a plain path, or NULL/empty: next to the binary);
   NULL with the reason logged */
static Instance *core_instantiate(Instance *tmp, const char *what, const char *token_name, const char *token,
                                  const char *resource) {
    Instance *inst;
    char folder[4096], why[4400];
    if (!token || strcmp(token, MODEL_GUID) != 0) {
        ERROR(tmp, "%s: %s %s does not match this %s binary (%s): the modelDescription.xml and the binary come "
              "from different builds", what, token_name, token ? token : "(null)", MODEL_IDENTIFIER_STRING,
              MODEL_GUID);
        return NULL;
    }
    if (!resource_folder(resource, folder, sizeof folder, why, sizeof why)) {
        ERROR(tmp, "%s: %s", what, why);
        return NULL;
    }
    inst = (Instance *)calloc(1, sizeof(Instance));
    if (!inst) return NULL;
    *inst = *tmp;
    inst->name = NULL;
    inst->data = load_data(folder, &inst->n_data, why, sizeof why);
    if (!inst->data) {
        ERROR(tmp, "%s: %s", what, why);
        free(inst);
        return NULL;
    }
    inst->n_mem = NHEADER + N_VARIABLES + NMSG + N_STATE + (size_t)inst->data[F_NMODEL] + N_WORK;
    inst->mem = (double *)calloc(inst->n_mem, sizeof(double));
    inst->name = (char *)malloc(strlen(tmp->name) + 1);
    if (!inst->mem || !inst->name) {
        ERROR(tmp, "%s: out of memory", what);
        free(inst->mem);
        free(inst->name);
        free(inst->data);
        free(inst);
        return NULL;
    }
    strcpy(inst->name, tmp->name);
    choose_engine(inst);
    fresh(inst);
    INFO(inst, "%s instantiated (native, %s, engine for %s), model data from %s", MODEL_IDENTIFIER_STRING,
         MODEL_GUID, inst->cpu, folder);
    return inst;
}

static void core_free(Instance *inst) {
    if (!inst) return;
    inst->magic = 0;
    free(inst->mem);
    free(inst->data);
    free(inst->name);
    free(inst);
}

/* -- initialisation and stepping ------------------------------------------------------------------ */
static int in_mode(Instance *inst, const char *what, int a, int b) {
    int m = mode_of(inst);
    if (m == a || m == b) return 1;
    ERROR(inst, "%s called in mode %s%s", what, MODE_NAMES[m >= 1 && m <= 6 ? m : 0],
          m == MODE_ERROR ? " (initialisation failed: see the error above; " FN_RESET " to start again)" : "");
    return 0;
}

static int core_start_time(Instance *inst, const char *what, double start) {
    if (!in_mode(inst, what, MODE_INSTANTIATED, MODE_INSTANTIATED)) return ST_ERROR;
    if (!isfinite(start)) {
        ERROR(inst, "%s: start time %g s is not finite", what, start);
        return ST_ERROR;
    }
    inst->mem[H_T0] = start;
    return ST_OK;
}

static int check_parameters(Instance *inst) {
    const double *v = values_of(inst);
    for (int i = 0; i < N_VARIABLES; i++) {
        const Variable *var = &VARIABLES[i];
        if (var->causality != C_PARAMETER || !(var->flags & F_RANGE)) continue;
        if (!(v[i] >= var->min && v[i] <= var->max) && var->choices[0]) {
            ERROR(inst, FN_EXIT_INIT ": parameter %s = %d is not accepted: %s", var->name, (int)v[i], var->choices);
            return 0;
        }
        if (!(v[i] >= var->min && v[i] <= var->max)) {
            ERROR(inst, FN_EXIT_INIT ": parameter %s = %.10g%s outside the accepted range %s", var->name, v[i],
                  var->unit, var->span);
            return 0;
        }
    }
    return 1;
}

static long select_variant(Instance *inst) {
    const double *d = inst->data, *v = values_of(inst);
    size_t k = (size_t)d[F_NSEL], m = (size_t)d[F_NVAR];
    for (size_t i = 0; i < m; i++) {
        const double *row = d + NFILE_HEADER + k + i * (k + 2);
        size_t j = 0;
        while (j < k && row[j] == v[(size_t)d[NFILE_HEADER + j]]) j++;
        if (j == k) return (long)i;
    }
    return -1;
}

/* the end of initialisation: parameters checked, the variant's model data copied in, the engine's
   initial state (static equilibrium) solved */
static int core_exit_init(Instance *inst) {
    long row;
    size_t k;
    const double *sel;
    if (!in_mode(inst, FN_EXIT_INIT, MODE_INIT, MODE_INIT)) return ST_ERROR;
    if (!check_parameters(inst)) {
        set_mode(inst, MODE_ERROR);
        return ST_ERROR;
    }
    row = select_variant(inst);
    if (row < 0) {
        ERROR(inst, FN_EXIT_INIT ": no model data for these parameters");
        set_mode(inst, MODE_ERROR);
        return ST_ERROR;
    }
    k = (size_t)inst->data[F_NSEL];
    sel = inst->data + NFILE_HEADER + k + (size_t)row * (k + 2);
    memcpy(inst->mem + (size_t)inst->mem[H_MODEL], inst->data + (size_t)sel[k], (size_t)sel[k + 1] * sizeof(double));
    inst->mem[H_VARIANT] = (double)row;
    memset(inst->mem + (size_t)inst->mem[H_STATE], 0, N_STATE * sizeof(double));
    if (inst->engine_init(inst->mem) != 0) {
        report(inst, FN_EXIT_INIT, NULL);
        set_mode(inst, MODE_ERROR);
        return ST_ERROR;
    }
    report(inst, FN_EXIT_INIT, NULL);
    set_mode(inst, MODE_STEP);
    return ST_OK;
}

static int check_inputs(Instance *inst) {
    const double *v = values_of(inst);
    for (int k = 0; k < N_INPUTS; k++) {
        int i = INPUTS[k];
        const Variable *var = &VARIABLES[i];
        if (!isfinite(v[i])) {
            ERROR(inst, FN_DO_STEP ": input %s = %.10g: NaN or infinite; inputs must be finite (nothing was done)",
                  var->name, v[i]);
            return 0;
        }
        if ((var->flags & F_CHECK) && !(v[i] >= var->min && v[i] <= var->max)) {
            ERROR(inst, FN_DO_STEP ": input %s = %.10g%s outside the accepted range %s (nothing was done)", var->name,
                  v[i], var->unit, var->span);
            return 0;
        }
    }
    return 1;
}

/* one communication step of h from t */
static int core_do_step(Instance *inst, double t, double h) {
    double now;
    int status, level;
    char suffix[256];
    if (mode_of(inst) != MODE_STEP) {
        int m = mode_of(inst);
        ERROR(inst, FN_DO_STEP " refused: %s", m == MODE_FAILED ? "the last step left the model's valid range; "
              "restore a saved FMU state (" FN_SET_STATE ") or " FN_RESET : m == MODE_ERROR ?
              "initialisation failed (see the error above)" : "the FMU is not in step mode; call "
              FN_EXIT_INIT " first");
        return ST_ERROR;
    }
    now = time_of(inst);
    if (!(isfinite(t) && fabs(t - now) <= 1e-9 * (fabs(now) > 1.0 ? fabs(now) : 1.0))) {
        ERROR(inst, FN_DO_STEP " from t = %.10g s but the FMU is at t = %.10g s; steps must follow each other (roll "
              "back with " FN_SET_STATE ")", t, now);
        return ST_ERROR;
    }
    if (!(isfinite(h) && h >= MIN_STEP && h <= MAX_STEP)) {
        ERROR(inst, FN_DO_STEP ": communication step %.10g s outside the accepted range %g to %g s", h, MIN_STEP,
              MAX_STEP);
        return ST_ERROR;
    }
    if (!check_inputs(inst)) return ST_DISCARD;
    status = inst->engine_step(inst->mem, h);
    if (status == 2)
        snprintf(suffix, sizeof suffix, " (the step from t = %.6g s); restore a saved FMU state (" FN_SET_STATE
                 ") to go on from before it", now);
    level = report(inst, FN_DO_STEP, status == 2 ? suffix : NULL);
    if (status == 2) {
        set_mode(inst, MODE_FAILED);
        return ST_ERROR;
    }
    if (status == 1) return ST_DISCARD;
    return level == LEVEL_WARNING ? ST_WARNING : ST_OK;
}

static int core_terminate(Instance *inst, const char *what) {
    if (mode_of(inst) != MODE_ERROR && !in_mode(inst, what, MODE_STEP, MODE_FAILED)) return ST_ERROR;
    set_mode(inst, MODE_TERMINATED);
    return ST_OK;
}

/* -- variables ------------------------------------------------------------------------------------ */
static int check_vr(Instance *inst, const char *what, const unsigned int vr[], size_t nvr, int type) {
    if (nvr && !vr) {
        ERROR(inst, "%s: no value references given for %zu values", what, nvr);
        return 0;
    }
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] >= N_VARIABLES) {
            ERROR(inst, "%s: unknown value reference %u (this FMU has 0 to %d)", what, vr[i], N_VARIABLES - 1);
            return 0;
        }
        if (VARIABLES[vr[i]].type != type) {
            ERROR(inst, "%s: value reference %u (%s) is a%s %s, not a%s %s", what, vr[i], VARIABLES[vr[i]].name,
                  VARIABLES[vr[i]].type == T_INTEGER ? "n" : "", type_name(VARIABLES[vr[i]].type),
                  type == T_INTEGER ? "n" : "", type_name(type));
            return 0;
        }
    }
    return 1;
}

static int check_set(Instance *inst, const char *what, const unsigned int vr[], size_t nvr, int type) {
    int m = mode_of(inst);
    if (!check_vr(inst, what, vr, nvr, type)) return 0;
    if (m == MODE_TERMINATED) {
        ERROR(inst, "%s: the FMU is terminated", what);
        return 0;
    }
    for (size_t i = 0; i < nvr; i++) {
        const Variable *var = &VARIABLES[vr[i]];
        if (var->causality == C_OUTPUT) {
            ERROR(inst, "%s: %s is an output and cannot be set (nothing was set)", what, var->name);
            return 0;
        }
        if (var->causality == C_PARAMETER && m != MODE_INSTANTIATED && m != MODE_INIT) {
            ERROR(inst, "%s: parameter %s is fixed after initialisation (mode %s; nothing was set)", what, var->name,
                  MODE_NAMES[m >= 1 && m <= 6 ? m : 0]);
            return 0;
        }
    }
    return 1;
}

/* a get or set of a type this FMU has no variable of: fine for none, an error for any */
static int none_of(Instance *inst, const char *what, size_t nvr, const char *type) {
    if (!inst) return ST_ERROR;
    if (nvr) {
        ERROR(inst, "%s: this FMU has no %s variables", what, type);
        return ST_ERROR;
    }
    return ST_OK;
}

/* -- FMU state (the whole memory block, byte-exact) ------------------------------------------------ */
static uint64_t guid_hash(void) { return fnv1a((const unsigned char *)MODEL_GUID, strlen(MODEL_GUID)); }

/* a memory block that this instance can take: its layout, a known mode and variant */
static int acceptable(Instance *inst, const double *mem, size_t n, const char *what) {
    int mode = (int)mem[H_MODE];
    if (n != inst->n_mem || mem[H_MAGIC] != MEMORY_MAGIC || mem[H_TOTAL] != (double)n ||
        memcmp(mem + H_VALUES, inst->mem + H_VALUES, (H_TOTAL - H_VALUES) * sizeof(double)) != 0 ||
        mode < MODE_INSTANTIATED || mode > MODE_TERMINATED || !(mem[H_VARIANT] >= 0.0) ||
        mem[H_VARIANT] >= inst->data[F_NVAR] || !isfinite(mem[H_T0])) {
        ERROR(inst, "%s: not a state of this FMU instance (%s)", what, MODEL_IDENTIFIER_STRING);
        return 0;
    }
    return 1;
}

static int core_get_state(Instance *inst, const char *what, void **state) {
    State *s;
    if (!state) return ST_ERROR;
    s = (State *)*state;
    if (!s || s->magic != STATE_MAGIC || s->n != inst->n_mem) {
        s = (State *)malloc(sizeof(State) + inst->n_mem * sizeof(double));
        if (!s) {
            ERROR(inst, "%s: out of memory", what);
            return ST_ERROR;
        }
        s->magic = STATE_MAGIC;
        s->n = inst->n_mem;
    }
    memcpy(s->mem, inst->mem, inst->n_mem * sizeof(double));
    *state = s;
    return ST_OK;
}

static int core_set_state(Instance *inst, const char *what, const void *state) {
    const State *s = (const State *)state;
    if (!s || s->magic != STATE_MAGIC) {
        ERROR(inst, "%s: not a state of this FMU", what);
        return ST_ERROR;
    }
    if (!acceptable(inst, s->mem, s->n, what)) return ST_ERROR;
    memcpy(inst->mem, s->mem, inst->n_mem * sizeof(double));
    return ST_OK;
}

static int core_free_state(Instance *inst, const char *what, void **state) {
    if (!state) return ST_ERROR;
    if (*state) {
        State *s = (State *)*state;
        if (s->magic != STATE_MAGIC) {
            ERROR(inst, "%s: not a state of this FMU", what);
            return ST_ERROR;
        }
        s->magic = 0;
        free(s);
        *state = NULL;
    }
    return ST_OK;
}

/* serialised: STATE_MAGIC, the token's hash, the block, the block's FNV-1a hash (8 bytes each) */
static int core_state_size(Instance *inst, const char *what, const void *state, size_t *size) {
    const State *s = (const State *)state;
    if (!size) return ST_ERROR;
    if (!s || s->magic != STATE_MAGIC) {
        ERROR(inst, "%s: not a state of this FMU", what);
        return ST_ERROR;
    }
    *size = 3 * sizeof(uint64_t) + s->n * sizeof(double);
    return ST_OK;
}

static int core_serialize(Instance *inst, const char *what, const void *state, unsigned char *out, size_t size) {
    const State *s = (const State *)state;
    uint64_t head[2], h;
    size_t nb;
    if (!s || s->magic != STATE_MAGIC || !out) {
        ERROR(inst, "%s: not a state of this FMU", what);
        return ST_ERROR;
    }
    nb = s->n * sizeof(double);
    if (size != 3 * sizeof(uint64_t) + nb) {
        ERROR(inst, "%s: buffer of %zu bytes for a state of %zu", what, size, 3 * sizeof(uint64_t) + nb);
        return ST_ERROR;
    }
    head[0] = STATE_MAGIC;
    head[1] = guid_hash();
    h = fnv1a((const unsigned char *)s->mem, nb);
    memcpy(out, head, sizeof head);
    memcpy(out + sizeof head, s->mem, nb);
    memcpy(out + sizeof head + nb, &h, sizeof h);
    return ST_OK;
}

static int core_deserialize(Instance *inst, const char *what, const unsigned char *in, size_t size, void **state) {
    uint64_t head[2], h;
    size_t nb;
    State *s;
    if (!state) return ST_ERROR;
    nb = inst->n_mem * sizeof(double);
    if (!in || size != 3 * sizeof(uint64_t) + nb) {
        ERROR(inst, "%s: %zu bytes are not a serialised state of this FMU (%zu bytes)", what, size,
              3 * sizeof(uint64_t) + nb);
        return ST_ERROR;
    }
    memcpy(head, in, sizeof head);
    memcpy(&h, in + sizeof head + nb, sizeof h);
    if (head[0] != STATE_MAGIC || head[1] != guid_hash() || h != fnv1a(in + sizeof head, nb)) {
        ERROR(inst, "%s: not a serialised state of this FMU, or a damaged one", what);
        return ST_ERROR;
    }
    s = (State *)malloc(sizeof(State) + nb);
    if (!s) return ST_ERROR;
    s->magic = STATE_MAGIC;
    s->n = inst->n_mem;
    memcpy(s->mem, in + sizeof head, nb);
    if (!acceptable(inst, s->mem, s->n, what)) {
        free(s);
        return ST_ERROR;
    }
    *state = s;
    return ST_OK;
}
