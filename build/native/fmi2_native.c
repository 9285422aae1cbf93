/* The FMI 2.0 co-simulation layer of the project's native FMUs.
 *
 * One generic layer for every FMU: what differs is the generated header "model.h" (the variable
 * table, the GUID, the engine's messages, the sizes; written by build/native_build.py) and the
 * engine it is linked with (engine_init / engine_step: the Numba kernels compiled ahead of time,
 * lumbar_fmu/fmi/native). No global state: an instance owns one block of doubles (the layout of
 * lumbar_fmu/fmi/native/memory.py) and the contents of its data file.
 *
 * Statuses: a call in the wrong mode, an unknown value reference, a set of an output or of a
 * parameter after initialisation, an invalid parameter at fmi2ExitInitializationMode, a state that
 * leaves the model's valid range and a malformed FMU state give fmi2Error with the reason logged;
 * a NaN, infinite or out-of-range input gives fmi2Discard from fmi2DoStep with nothing done.
 * Warnings and errors are always logged; info messages only with debug logging on.
 */
#ifndef _WIN32
#define _GNU_SOURCE /* dladdr */
#endif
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

#include "fmi2Functions.h"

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
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment env;
    char *name;
    int logging;
    double *mem;
    size_t n_mem;
    double *data;
    size_t n_data;
    EngineInit engine_init; /* the CPU level's engine, chosen at fmi2Instantiate */
    EngineStep engine_step;
    const char *cpu;
} Instance;

typedef struct {
    uint64_t magic;
    size_t n;
    double mem[];
} State;

/* -- logging ------------------------------------------------------------------------------------ */
static void say(Instance *inst, fmi2Status status, const char *category, const char *fmt, ...) {
    char buf[2048], esc[4100];
    va_list ap;
    if (!inst || !inst->logger) return;
    if (status == fmi2OK && !inst->logging) return;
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
    inst->logger(inst->env, inst->name ? inst->name : "", status, category, esc);
}
#define ERROR(inst, ...) say(inst, fmi2Error, "logStatusError", __VA_ARGS__)
#define WARNING(inst, ...) say(inst, fmi2Warning, "logStatusWarning", __VA_ARGS__)
#define INFO(inst, ...) say(inst, fmi2OK, "logAll", __VA_ARGS__)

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

/* -- helpers ------------------------------------------------------------------------------------ */
static Instance *instance_of(fmi2Component c) {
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

/* -- FMI 2.0: inquiry, logging, instances --------------------------------------------------------- */
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    Instance *inst = instance_of(c);
    (void)nCategories;
    (void)categories;
    if (!inst) return fmi2Error;
    inst->logging = loggingOn ? 1 : 0;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    Instance tmp, *inst;
    char folder[4096], why[4400];
    (void)visible;
    memset(&tmp, 0, sizeof tmp);
    tmp.magic = INSTANCE_MAGIC;
    tmp.name = (char *)(instanceName ? instanceName : "");
    if (functions) {
        tmp.logger = functions->logger;
        tmp.env = functions->componentEnvironment;
    }
    tmp.logging = loggingOn ? 1 : 0;
    if (!functions) return NULL;
    if (fmuType != fmi2CoSimulation) {
        ERROR(&tmp, "fmi2Instantiate: %s is a co-simulation FMU (fmi2CoSimulation); model exchange is not provided",
              MODEL_IDENTIFIER_STRING);
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, MODEL_GUID) != 0) {
        ERROR(&tmp, "fmi2Instantiate: GUID %s does not match this %s binary (%s): the modelDescription.xml and "
              "the binary come from different builds", fmuGUID ? fmuGUID : "(null)", MODEL_IDENTIFIER_STRING,
              MODEL_GUID);
        return NULL;
    }
    if (!resource_folder(fmuResourceLocation, folder, sizeof folder, why, sizeof why)) {
        ERROR(&tmp, "fmi2Instantiate: %s", why);
        return NULL;
    }
    inst = (Instance *)calloc(1, sizeof(Instance));
    if (!inst) return NULL;
    *inst = tmp;
    inst->name = NULL;
    inst->data = load_data(folder, &inst->n_data, why, sizeof why);
    if (!inst->data) {
        ERROR(&tmp, "fmi2Instantiate: %s", why);
        free(inst);
        return NULL;
    }
    inst->n_mem = NHEADER + N_VARIABLES + NMSG + N_STATE + (size_t)inst->data[F_NMODEL] + N_WORK;
    inst->mem = (double *)calloc(inst->n_mem, sizeof(double));
    inst->name = (char *)malloc(strlen(tmp.name) + 1);
    if (!inst->mem || !inst->name) {
        ERROR(&tmp, "fmi2Instantiate: out of memory");
        free(inst->mem);
        free(inst->name);
        free(inst->data);
        free(inst);
        return NULL;
    }
    strcpy(inst->name, tmp.name);
    choose_engine(inst);
    fresh(inst);
    INFO(inst, "%s instantiated (native, %s, engine for %s), model data from %s", MODEL_IDENTIFIER_STRING,
         MODEL_GUID, inst->cpu, folder);
    return inst;
}

void fmi2FreeInstance(fmi2Component c) {
    Instance *inst = instance_of(c);
    if (!inst) return;
    inst->magic = 0;
    free(inst->mem);
    free(inst->data);
    free(inst->name);
    free(inst);
}

/* -- FMI 2.0: initialisation and stepping -------------------------------------------------------- */
static int in_mode(Instance *inst, const char *what, int a, int b) {
    int m = mode_of(inst);
    if (m == a || m == b) return 1;
    ERROR(inst, "%s called in mode %s%s", what, MODE_NAMES[m >= 1 && m <= 6 ? m : 0],
          m == MODE_ERROR ? " (initialisation failed: see the error above; fmi2Reset to start again)" : "");
    return 0;
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    Instance *inst = instance_of(c);
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (!inst) return fmi2Error;
    if (!in_mode(inst, "fmi2SetupExperiment", MODE_INSTANTIATED, MODE_INSTANTIATED)) return fmi2Error;
    if (!isfinite(startTime)) {
        ERROR(inst, "fmi2SetupExperiment: start time %g s is not finite", startTime);
        return fmi2Error;
    }
    inst->mem[H_T0] = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Instance *inst = instance_of(c);
    if (!inst) return fmi2Error;
    if (!in_mode(inst, "fmi2EnterInitializationMode", MODE_INSTANTIATED, MODE_INSTANTIATED)) return fmi2Error;
    set_mode(inst, MODE_INIT);
    return fmi2OK;
}

static int check_parameters(Instance *inst) {
    const double *v = values_of(inst);
    for (int i = 0; i < N_VARIABLES; i++) {
        const Variable *var = &VARIABLES[i];
        if (var->causality != C_PARAMETER || !(var->flags & F_RANGE)) continue;
        if (!(v[i] >= var->min && v[i] <= var->max) && var->choices[0]) {
            ERROR(inst, "fmi2ExitInitializationMode: parameter %s = %d is not accepted: %s", var->name, (int)v[i],
                  var->choices);
            return 0;
        }
        if (!(v[i] >= var->min && v[i] <= var->max)) {
            ERROR(inst, "fmi2ExitInitializationMode: parameter %s = %.10g%s outside the accepted range %s", var->name,
                  v[i], var->unit, var->span);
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

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *inst = instance_of(c);
    long row;
    size_t k;
    const double *sel;
    if (!inst) return fmi2Error;
    if (!in_mode(inst, "fmi2ExitInitializationMode", MODE_INIT, MODE_INIT)) return fmi2Error;
    if (!check_parameters(inst)) {
        set_mode(inst, MODE_ERROR);
        return fmi2Error;
    }
    row = select_variant(inst);
    if (row < 0) {
        ERROR(inst, "fmi2ExitInitializationMode: no model data for these parameters");
        set_mode(inst, MODE_ERROR);
        return fmi2Error;
    }
    k = (size_t)inst->data[F_NSEL];
    sel = inst->data + NFILE_HEADER + k + (size_t)row * (k + 2);
    memcpy(inst->mem + (size_t)inst->mem[H_MODEL], inst->data + (size_t)sel[k], (size_t)sel[k + 1] * sizeof(double));
    inst->mem[H_VARIANT] = (double)row;
    memset(inst->mem + (size_t)inst->mem[H_STATE], 0, N_STATE * sizeof(double));
    if (inst->engine_init(inst->mem) != 0) {
        report(inst, "fmi2ExitInitializationMode", NULL);
        set_mode(inst, MODE_ERROR);
        return fmi2Error;
    }
    report(inst, "fmi2ExitInitializationMode", NULL);
    set_mode(inst, MODE_STEP);
    return fmi2OK;
}

static int check_inputs(Instance *inst) {
    const double *v = values_of(inst);
    for (int k = 0; k < N_INPUTS; k++) {
        int i = INPUTS[k];
        const Variable *var = &VARIABLES[i];
        if (!isfinite(v[i])) {
            ERROR(inst, "fmi2DoStep: input %s = %.10g: NaN or infinite; inputs must be finite (nothing was done)",
                  var->name, v[i]);
            return 0;
        }
        if ((var->flags & F_CHECK) && !(v[i] >= var->min && v[i] <= var->max)) {
            ERROR(inst, "fmi2DoStep: input %s = %.10g%s outside the accepted range %s (nothing was done)", var->name,
                  v[i], var->unit, var->span);
            return 0;
        }
    }
    return 1;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    Instance *inst = instance_of(c);
    double now;
    int status, level;
    char suffix[256];
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!inst) return fmi2Error;
    if (mode_of(inst) != MODE_STEP) {
        int m = mode_of(inst);
        ERROR(inst, "fmi2DoStep refused: %s", m == MODE_FAILED ? "the last step left the model's valid range; "
              "restore a saved FMU state (fmi2SetFMUstate) or fmi2Reset" : m == MODE_ERROR ?
              "initialisation failed (see the error above)" : "the FMU is not in step mode; call "
              "fmi2ExitInitializationMode first");
        return fmi2Error;
    }
    now = time_of(inst);
    if (!(isfinite(currentCommunicationPoint) &&
          fabs(currentCommunicationPoint - now) <= 1e-9 * (fabs(now) > 1.0 ? fabs(now) : 1.0))) {
        ERROR(inst, "fmi2DoStep from t = %.10g s but the FMU is at t = %.10g s; steps must follow each other (roll "
              "back with fmi2SetFMUstate)", currentCommunicationPoint, now);
        return fmi2Error;
    }
    if (!(isfinite(communicationStepSize) && communicationStepSize >= MIN_STEP && communicationStepSize <= MAX_STEP)) {
        ERROR(inst, "fmi2DoStep: communication step %.10g s outside the accepted range %g to %g s",
              communicationStepSize, MIN_STEP, MAX_STEP);
        return fmi2Error;
    }
    if (!check_inputs(inst)) return fmi2Discard;
    status = inst->engine_step(inst->mem, communicationStepSize);
    if (status == 2)
        snprintf(suffix, sizeof suffix, " (the step from t = %.6g s); restore a saved FMU state (fmi2SetFMUstate) "
                 "to go on from before it", now);
    level = report(inst, "fmi2DoStep", status == 2 ? suffix : NULL);
    if (status == 2) {
        set_mode(inst, MODE_FAILED);
        return fmi2Error;
    }
    if (status == 1) return fmi2Discard;
    return level == LEVEL_WARNING ? fmi2Warning : fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    Instance *inst = instance_of(c);
    if (!inst) return fmi2Error;
    ERROR(inst, "fmi2CancelStep: steps are synchronous; there is nothing to cancel");
    return fmi2Error;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    Instance *inst = instance_of(c);
    if (!inst) return fmi2Error;
    if (mode_of(inst) != MODE_ERROR && !in_mode(inst, "fmi2Terminate", MODE_STEP, MODE_FAILED)) return fmi2Error;
    set_mode(inst, MODE_TERMINATED);
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    Instance *inst = instance_of(c);
    if (!inst) return fmi2Error;
    fresh(inst);
    return fmi2OK;
}

/* -- FMI 2.0: variables --------------------------------------------------------------------------- */
static int check_vr(Instance *inst, const char *what, const fmi2ValueReference vr[], size_t nvr, int type) {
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

static int check_set(Instance *inst, const char *what, const fmi2ValueReference vr[], size_t nvr, int type) {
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

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    Instance *inst = instance_of(c);
    const double *v;
    if (!inst || !check_vr(inst, "fmi2GetReal", vr, nvr, T_REAL) || (nvr && !value)) return fmi2Error;
    v = values_of(inst);
    for (size_t i = 0; i < nvr; i++) value[i] = v[vr[i]];
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    Instance *inst = instance_of(c);
    const double *v;
    if (!inst || !check_vr(inst, "fmi2GetInteger", vr, nvr, T_INTEGER) || (nvr && !value)) return fmi2Error;
    v = values_of(inst);
    for (size_t i = 0; i < nvr; i++) value[i] = (fmi2Integer)v[vr[i]];
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    Instance *inst = instance_of(c);
    const double *v;
    if (!inst || !check_vr(inst, "fmi2GetBoolean", vr, nvr, T_BOOLEAN) || (nvr && !value)) return fmi2Error;
    v = values_of(inst);
    for (size_t i = 0; i < nvr; i++) value[i] = v[vr[i]] != 0.0 ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    Instance *inst = instance_of(c);
    (void)value;
    if (!inst) return fmi2Error;
    if (nvr) {
        ERROR(inst, "fmi2GetString: this FMU has no String variables");
        return fmi2Error;
    }
    (void)vr;
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    Instance *inst = instance_of(c);
    double *v;
    if (!inst || !check_set(inst, "fmi2SetReal", vr, nvr, T_REAL) || (nvr && !value)) return fmi2Error;
    v = values_of(inst);
    for (size_t i = 0; i < nvr; i++) v[vr[i]] = value[i];
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    Instance *inst = instance_of(c);
    double *v;
    if (!inst || !check_set(inst, "fmi2SetInteger", vr, nvr, T_INTEGER) || (nvr && !value)) return fmi2Error;
    v = values_of(inst);
    for (size_t i = 0; i < nvr; i++) v[vr[i]] = (double)value[i];
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    Instance *inst = instance_of(c);
    double *v;
    if (!inst || !check_set(inst, "fmi2SetBoolean", vr, nvr, T_BOOLEAN) || (nvr && !value)) return fmi2Error;
    v = values_of(inst);
    for (size_t i = 0; i < nvr; i++) v[vr[i]] = value[i] ? 1.0 : 0.0;
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    Instance *inst = instance_of(c);
    (void)vr;
    (void)value;
    if (!inst) return fmi2Error;
    if (nvr) {
        ERROR(inst, "fmi2SetString: this FMU has no String variables");
        return fmi2Error;
    }
    return fmi2OK;
}

/* -- FMI 2.0: FMU state (the whole memory block, byte-exact) ------------------------------------- */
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

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    Instance *inst = instance_of(c);
    State *s;
    if (!inst || !FMUstate) return fmi2Error;
    s = (State *)*FMUstate;
    if (!s || s->magic != STATE_MAGIC || s->n != inst->n_mem) {
        s = (State *)malloc(sizeof(State) + inst->n_mem * sizeof(double));
        if (!s) {
            ERROR(inst, "fmi2GetFMUstate: out of memory");
            return fmi2Error;
        }
        s->magic = STATE_MAGIC;
        s->n = inst->n_mem;
    }
    memcpy(s->mem, inst->mem, inst->n_mem * sizeof(double));
    *FMUstate = s;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    Instance *inst = instance_of(c);
    const State *s = (const State *)FMUstate;
    if (!inst) return fmi2Error;
    if (!s || s->magic != STATE_MAGIC || !acceptable(inst, s->mem, s->n, "fmi2SetFMUstate")) {
        if (!s || s->magic != STATE_MAGIC) ERROR(inst, "fmi2SetFMUstate: not a state of this FMU");
        return fmi2Error;
    }
    memcpy(inst->mem, s->mem, inst->n_mem * sizeof(double));
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    Instance *inst = instance_of(c);
    if (!inst || !FMUstate) return fmi2Error;
    if (*FMUstate) {
        State *s = (State *)*FMUstate;
        if (s->magic != STATE_MAGIC) {
            ERROR(inst, "fmi2FreeFMUstate: not a state of this FMU");
            return fmi2Error;
        }
        s->magic = 0;
        free(s);
        *FMUstate = NULL;
    }
    return fmi2OK;
}

/* serialised: STATE_MAGIC, the GUID's hash, the block, the block's FNV-1a hash (8 bytes each) */
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    Instance *inst = instance_of(c);
    const State *s = (const State *)FMUstate;
    if (!inst || !size) return fmi2Error;
    if (!s || s->magic != STATE_MAGIC) {
        ERROR(inst, "fmi2SerializedFMUstateSize: not a state of this FMU");
        return fmi2Error;
    }
    *size = 3 * sizeof(uint64_t) + s->n * sizeof(double);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size) {
    Instance *inst = instance_of(c);
    const State *s = (const State *)FMUstate;
    uint64_t head[2], h;
    size_t nb;
    if (!inst) return fmi2Error;
    if (!s || s->magic != STATE_MAGIC || !serializedState) {
        ERROR(inst, "fmi2SerializeFMUstate: not a state of this FMU");
        return fmi2Error;
    }
    nb = s->n * sizeof(double);
    if (size != 3 * sizeof(uint64_t) + nb) {
        ERROR(inst, "fmi2SerializeFMUstate: buffer of %zu bytes for a state of %zu", size, 3 * sizeof(uint64_t) + nb);
        return fmi2Error;
    }
    head[0] = STATE_MAGIC;
    head[1] = guid_hash();
    h = fnv1a((const unsigned char *)s->mem, nb);
    memcpy(serializedState, head, sizeof head);
    memcpy(serializedState + sizeof head, s->mem, nb);
    memcpy(serializedState + sizeof head + nb, &h, sizeof h);
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate) {
    Instance *inst = instance_of(c);
    uint64_t head[2], h;
    size_t nb;
    State *s;
    if (!inst || !FMUstate) return fmi2Error;
    nb = inst->n_mem * sizeof(double);
    if (!serializedState || size != 3 * sizeof(uint64_t) + nb) {
        ERROR(inst, "fmi2DeSerializeFMUstate: %zu bytes are not a serialised state of this FMU (%zu bytes)", size,
              3 * sizeof(uint64_t) + nb);
        return fmi2Error;
    }
    memcpy(head, serializedState, sizeof head);
    memcpy(&h, serializedState + sizeof head + nb, sizeof h);
    if (head[0] != STATE_MAGIC || head[1] != guid_hash() ||
        h != fnv1a((const unsigned char *)(serializedState + sizeof head), nb)) {
        ERROR(inst, "fmi2DeSerializeFMUstate: not a serialised state of this FMU, or a damaged one");
        return fmi2Error;
    }
    s = (State *)malloc(sizeof(State) + nb);
    if (!s) return fmi2Error;
    s->magic = STATE_MAGIC;
    s->n = inst->n_mem;
    memcpy(s->mem, serializedState + sizeof head, nb);
    if (!acceptable(inst, s->mem, s->n, "fmi2DeSerializeFMUstate")) {
        free(s);
        return fmi2Error;
    }
    *FMUstate = s;
    return fmi2OK;
}

/* -- FMI 2.0: what this FMU does not provide ------------------------------------------------------ */
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    Instance *inst = instance_of(c);
    (void)vUnknown_ref; (void)nUnknown; (void)vKnown_ref; (void)nKnown; (void)dvKnown; (void)dvUnknown;
    if (inst) ERROR(inst, "fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative = false)");
    return fmi2Error;
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    Instance *inst = instance_of(c);
    (void)vr; (void)nvr; (void)order; (void)value;
    if (inst) ERROR(inst, "fmi2SetRealInputDerivatives: inputs are held over a step (canInterpolateInputs = false)");
    return fmi2Error;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    Instance *inst = instance_of(c);
    (void)vr; (void)nvr; (void)order; (void)value;
    if (inst) ERROR(inst, "fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder = 0)");
    return fmi2Error;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    Instance *inst = instance_of(c);
    (void)s;
    if (!inst || !value) return fmi2Error;
    *value = mode_of(inst) == MODE_FAILED ? fmi2Error : fmi2OK;
    return s == fmi2DoStepStatus ? fmi2OK : fmi2Discard;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    Instance *inst = instance_of(c);
    if (!inst || !value) return fmi2Error;
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    *value = time_of(inst);
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    (void)c; (void)s; (void)value;
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    Instance *inst = instance_of(c);
    if (!inst || !value) return fmi2Error;
    if (s != fmi2Terminated) return fmi2Discard;
    *value = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)c; (void)s; (void)value;
    return fmi2Discard;
}

#ifdef LUMBAR_BENCH
/* benchmarks only (benchmarks/bench_native.py builds a copy of the binary with this): n steps of h
   from the instance's time, the input `vr` held at `value`, through fmi2SetReal + fmi2DoStep
   (engine_only = 0) or straight into the engine (1); returns the seconds they took. */
#include <time.h>
FMI2_Export double lumbar_bench(fmi2Component c, int engine_only, unsigned vr, double value, double h, int n) {
    Instance *inst = instance_of(c);
    struct timespec a, b;
    if (!inst) return -1.0;
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (int i = 0; i < n; i++) {
        if (engine_only) {
            values_of(inst)[vr] = value;
            inst->engine_step(inst->mem, h);
        } else {
            fmi2SetReal(c, &vr, 1, &value);
            fmi2DoStep(c, time_of(inst), h, fmi2True);
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &b);
    return (b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec);
}
#endif
