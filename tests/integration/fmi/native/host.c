/* A plain C FMI 2.0 co-simulation host for the tests: loads an FMU's binary (dlopen / LoadLibrary)
 * and plays a script of FMI calls read from a file, printing each call's status and every log
 * message. Compiled by the tests with `python -m ziglang cc` for Linux and for Windows (run under
 * wine). No Python, no FMI library: what Simulink, Dymola or libcosim's C++ do at the C level.
 *
 * usage: host <library> <script>
 * script lines (one call each; values are numbers, NULL/EMPTY stand for a NULL or "" string):
 *   use <k>: the instance slot (0-3) the following calls go to (default 0)
 *   instantiate <name> <guid> <resourceLocation> <loggingOn 0|1>
 *   setup <t0> | enter | exit | terminate | reset | free | logging <0|1>
 *   setreal <vr> <v> | setint <vr> <v> | setbool <vr> <v> | getreal <vr> | getint <vr> | getbool <vr>
 *   step <t> <h>
 *   pulse <vr_in> <vr_out> <h> <steps> <amplitude m/s2> <duration s>: a half-sine on vr_in from the
 *         FMU's time 0, one doStep per step, prints "out <t> <value>" after each (stops at a failure)
 *   bench <vr_in> <h> <steps>: doSteps with the input 0 and a half-sine, prints "bench <s per step>"
 *   getstate <slot> | setstate <slot> | freestate <slot>
 *   serialize <slot>: serialise then deserialise into the same slot (round trip)
 *   deserialize <slot> <kind>: garbage (random bytes of the right size), truncated, or flipped (one
 *         byte of a genuine serialisation changed)
 *   time_instantiate <name> <guid> <resourceLocation>: instantiate + setup + enter + exit, prints
 *         "instantiate_s <seconds>"
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdarg.h>

#ifdef _WIN32
#include <windows.h>
#define LOAD(p) (void *)LoadLibraryA(p)
#define SYM(h, n) (void *)GetProcAddress((HMODULE)(h), n)
static double now_s(void) {
    LARGE_INTEGER f, c;
    QueryPerformanceFrequency(&f);
    QueryPerformanceCounter(&c);
    return (double)c.QuadPart / (double)f.QuadPart;
}
#else
#include <dlfcn.h>
#include <time.h>
#define LOAD(p) dlopen(p, RTLD_NOW | RTLD_LOCAL)
#define SYM(h, n) dlsym(h, n)
static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
#endif

#include "fmi2FunctionTypes.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    char buf[4096];
    va_list ap;
    (void)env;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message, ap);
    va_end(ap);
    printf("LOG %d %s %s %s\n", (int)status, name ? name : "?", category ? category : "?", buf);
    fflush(stdout);
}

/* every FMI function the host calls: declared once, looked up once */
#define FMI_FUNCTIONS(F)                                                                                   \
    F(fmi2Instantiate) F(fmi2FreeInstance) F(fmi2SetupExperiment) F(fmi2EnterInitializationMode)         \
    F(fmi2ExitInitializationMode) F(fmi2Terminate) F(fmi2Reset) F(fmi2SetReal) F(fmi2GetReal)             \
    F(fmi2SetInteger) F(fmi2GetInteger) F(fmi2SetBoolean) F(fmi2GetBoolean) F(fmi2DoStep)                 \
    F(fmi2GetFMUstate) F(fmi2SetFMUstate) F(fmi2FreeFMUstate) F(fmi2SerializedFMUstateSize)              \
    F(fmi2SerializeFMUstate) F(fmi2DeSerializeFMUstate) F(fmi2SetDebugLogging)
#define DECLARE(name) static name##TYPE *name;
FMI_FUNCTIONS(DECLARE)

static const char *arg_string(const char *s) {
    if (strcmp(s, "NULL") == 0) return NULL;
    if (strcmp(s, "EMPTY") == 0) return "";
    return s;
}

static void said(const char *what, int status) {
    printf("%s %d\n", what, status);
    fflush(stdout);
}

int main(int argc, char **argv) {
    static const fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component slots[4] = {0}, c = NULL;
    int slot = 0;
    fmi2FMUstate states[8] = {0};
    char line[8192];
    FILE *script;
    void *lib;
    if (argc != 3) {
        fprintf(stderr, "usage: host <library> <script>\n");
        return 2;
    }
    lib = LOAD(argv[1]);
    if (!lib) {
#ifndef _WIN32
        printf("LOADFAIL %s\n", dlerror());
#else
        printf("LOADFAIL %lu\n", (unsigned long)GetLastError());
#endif
        return 3;
    }
#define LOOK_UP(name)                           \
    name = (name##TYPE *)SYM(lib, #name);       \
    if (!name) {                                \
        printf("NOSYMBOL %s\n", #name);         \
        return 4;                               \
    }
    FMI_FUNCTIONS(LOOK_UP)
    script = fopen(argv[2], "r");
    if (!script) return 5;
    while (fgets(line, sizeof line, script)) {
        char cmd[64], a[4096], b[4096], d[4096];
        double x = 0, y = 0, z = 0, w = 0;
        unsigned vr = 0, vr2 = 0;
        int n = 0, k = 0;
        if (sscanf(line, "%63s", cmd) != 1) continue;
        if (strcmp(cmd, "use") == 0 && sscanf(line, "%*s %d", &k) == 1 && k >= 0 && k < 4) {
            slots[slot] = c;
            slot = k;
            c = slots[slot];
            said("use", k);
        } else if (strcmp(cmd, "instantiate") == 0 && sscanf(line, "%*s %4095s %4095s %4095s %d", a, b, d, &k) == 4) {
            c = fmi2Instantiate(a, fmi2CoSimulation, arg_string(b), arg_string(d), &cb, fmi2False, k);
            printf("instantiate %s\n", c ? "ok" : "NULL");
        } else if (strcmp(cmd, "time_instantiate") == 0 && sscanf(line, "%*s %4095s %4095s %4095s", a, b, d) == 3) {
            double t0 = now_s(), t1;
            int s;
            c = fmi2Instantiate(a, fmi2CoSimulation, arg_string(b), arg_string(d), &cb, fmi2False, 0);
            if (!c) {
                printf("instantiate NULL\n");
                continue;
            }
            s = fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
            s |= fmi2EnterInitializationMode(c);
            s |= fmi2ExitInitializationMode(c);
            t1 = now_s();
            printf("instantiate_s %.9f status %d\n", t1 - t0, s);
        } else if (strcmp(cmd, "setup") == 0 && sscanf(line, "%*s %lf", &x) == 1) {
            said("setup", fmi2SetupExperiment(c, fmi2False, 0.0, x, fmi2False, 0.0));
        } else if (strcmp(cmd, "enter") == 0) {
            said("enter", fmi2EnterInitializationMode(c));
        } else if (strcmp(cmd, "exit") == 0) {
            said("exit", fmi2ExitInitializationMode(c));
        } else if (strcmp(cmd, "terminate") == 0) {
            said("terminate", fmi2Terminate(c));
        } else if (strcmp(cmd, "reset") == 0) {
            said("reset", fmi2Reset(c));
        } else if (strcmp(cmd, "logging") == 0 && sscanf(line, "%*s %d", &k) == 1) {
            said("logging", fmi2SetDebugLogging(c, k, 0, NULL));
        } else if (strcmp(cmd, "free") == 0) {
            fmi2FreeInstance(c);
            c = NULL;
            said("free", 0);
        } else if (strcmp(cmd, "setreal") == 0 && sscanf(line, "%*s %u %lf", &vr, &x) == 2) {
            said("setreal", fmi2SetReal(c, &vr, 1, &x));
        } else if (strcmp(cmd, "setint") == 0 && sscanf(line, "%*s %u %d", &vr, &k) == 2) {
            fmi2Integer v = k;
            said("setint", fmi2SetInteger(c, &vr, 1, &v));
        } else if (strcmp(cmd, "setbool") == 0 && sscanf(line, "%*s %u %d", &vr, &k) == 2) {
            fmi2Boolean v = k;
            said("setbool", fmi2SetBoolean(c, &vr, 1, &v));
        } else if (strcmp(cmd, "getreal") == 0 && sscanf(line, "%*s %u", &vr) == 1) {
            int s = fmi2GetReal(c, &vr, 1, &x);
            printf("getreal %d %.17g\n", s, x);
        } else if (strcmp(cmd, "getint") == 0 && sscanf(line, "%*s %u", &vr) == 1) {
            fmi2Integer v = 0;
            int s = fmi2GetInteger(c, &vr, 1, &v);
            printf("getint %d %d\n", s, (int)v);
        } else if (strcmp(cmd, "getbool") == 0 && sscanf(line, "%*s %u", &vr) == 1) {
            fmi2Boolean v = 0;
            int s = fmi2GetBoolean(c, &vr, 1, &v);
            printf("getbool %d %d\n", s, (int)v);
        } else if (strcmp(cmd, "step") == 0 && sscanf(line, "%*s %lf %lf", &x, &y) == 2) {
            said("step", fmi2DoStep(c, x, y, fmi2True));
        } else if (strcmp(cmd, "pulse") == 0 &&
                   sscanf(line, "%*s %u %u %lf %d %lf %lf", &vr, &vr2, &x, &n, &y, &z) == 6) {
            for (int i = 0; i < n; i++) {
                double t = i * x, a_in = t < z ? y * sin(M_PI * t / z) : 0.0, out = 0;
                int s = fmi2SetReal(c, &vr, 1, &a_in);
                s |= fmi2DoStep(c, t, x, fmi2True);
                if (s > fmi2Warning) {
                    printf("pulse_failed %d at %d\n", s, i);
                    break;
                }
                fmi2GetReal(c, &vr2, 1, &out);
                printf("out %.17g %.17g\n", (i + 1) * x, out);
            }
            fflush(stdout);
        } else if (strcmp(cmd, "bench") == 0 && sscanf(line, "%*s %u %lf %d", &vr, &x, &n) == 3) {
            double t0 = now_s(), t1;
            int bad = 0;
            for (int i = 0; i < n; i++) {
                double t = i * x, a_in = t < 0.05 ? 98.0665 * sin(M_PI * t / 0.05) : 0.0;
                fmi2SetReal(c, &vr, 1, &a_in);
                bad |= fmi2DoStep(c, t, x, fmi2True) > fmi2Warning;
            }
            t1 = now_s();
            printf("bench %.9e bad %d\n", (t1 - t0) / n, bad);
        } else if (strcmp(cmd, "getstate") == 0 && sscanf(line, "%*s %d", &k) == 1 && k >= 0 && k < 8) {
            said("getstate", fmi2GetFMUstate(c, &states[k]));
        } else if (strcmp(cmd, "setstate") == 0 && sscanf(line, "%*s %d", &k) == 1 && k >= 0 && k < 8) {
            said("setstate", fmi2SetFMUstate(c, states[k]));
        } else if (strcmp(cmd, "freestate") == 0 && sscanf(line, "%*s %d", &k) == 1 && k >= 0 && k < 8) {
            said("freestate", fmi2FreeFMUstate(c, &states[k]));
        } else if (strcmp(cmd, "serialize") == 0 && sscanf(line, "%*s %d", &k) == 1 && k >= 0 && k < 8) {
            size_t size = 0;
            int s = fmi2SerializedFMUstateSize(c, states[k], &size);
            fmi2Byte *buf = (fmi2Byte *)malloc(size ? size : 1);
            s |= fmi2SerializeFMUstate(c, states[k], buf, size);
            fmi2FreeFMUstate(c, &states[k]);
            s |= fmi2DeSerializeFMUstate(c, buf, size, &states[k]);
            free(buf);
            printf("serialize %d %zu\n", s, size);
        } else if (strcmp(cmd, "deserialize") == 0 && sscanf(line, "%*s %d %4095s", &k, a) == 2 && k >= 0 && k < 8) {
            size_t size = 0;
            fmi2FMUstate tmp = NULL;
            fmi2Byte *buf;
            int s;
            fmi2GetFMUstate(c, &tmp);
            fmi2SerializedFMUstateSize(c, tmp, &size);
            buf = (fmi2Byte *)malloc(size);
            fmi2SerializeFMUstate(c, tmp, buf, size);
            fmi2FreeFMUstate(c, &tmp);
            if (strcmp(a, "garbage") == 0) {
                srand(7);
                for (size_t i = 0; i < size; i++) buf[i] = (fmi2Byte)(rand() & 0xff);
            } else if (strcmp(a, "truncated") == 0) {
                size -= 9;
            } else {
                buf[size / 2] ^= 0x10;
            }
            s = fmi2DeSerializeFMUstate(c, buf, size, &states[k]);
            free(buf);
            printf("deserialize %d\n", s);
        } else {
            printf("BADLINE %s", line);
        }
        (void)w;
        fflush(stdout);
    }
    fclose(script);
    printf("END\n");
    return 0;
}
