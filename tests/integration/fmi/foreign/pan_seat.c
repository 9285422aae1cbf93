/* A seat FMU that is not one of ours: a single-DOF sprung pan, FMI 2.0 co-simulation, written
 * from scratch in plain C for the bring-your-own-seat tests (nothing of lumbar-fmu's native core
 * is used), with its own port names and units (kN, g, mm).
 *
 * The pan (mass `mass`) rides on a linear spring and damper on the floor; the spring is preloaded
 * so that the pan rests at z = 0 under `preload` (kN). With z the pan's travel relative to the
 * floor (m, up positive) and F the occupant's force on it (kN, down positive):
 *     mass (a_floor + z'') = -stiffness z - damping z' + 1000 (preload - F)
 * (gravity cancels: the preload holds the pan's and the occupant's weight), integrated with a
 * semi-implicit Euler step of at most 10 us inside each communication step. Inputs: the floor
 * acceleration base_acc (g) and occupant_load (kN); outputs: the pan's absolute acceleration
 * pan_acc = a_floor + z'' (g) and pan_disp = z (mm).
 *
 * Value references: 0 base_acc, 1 occupant_load, 2 pan_acc, 3 pan_disp, 4 mass, 5 stiffness,
 * 6 damping, 7 preload. (The earlier pythonfmu version of this seat embeds the host's Python and,
 * stepped on libcosim's worker threads inside a Python process, was seen to corrupt the heap.)
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#define G0 9.80665
#define SUBSTEP 1e-5
#define NVR 8

typedef struct {
    double v[NVR];
    double z, vz, time;
    fmi2CallbackFunctions cb;
    char name[64];
} Pan;

static double relative_acceleration(const Pan *p, double z, double vz) {
    double force = -p->v[5] * z - p->v[6] * vz + 1000.0 * (p->v[7] - p->v[1]);
    return force / p->v[4] - p->v[0] * G0;
}

static void outputs(Pan *p) {
    p->v[2] = (p->v[0] * G0 + relative_acceleration(p, p->z, p->vz)) / G0;
    p->v[3] = 1000.0 * p->z;
}

static fmi2Status refuse(Pan *p, const char *msg) {
    if (p && p->cb.logger) p->cb.logger(p->cb.componentEnvironment, p->name, fmi2Error, "error", msg);
    return fmi2Error;
}

FMI2_Export const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
FMI2_Export const char *fmi2GetVersion(void) { return fmi2Version; }

FMI2_Export fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                                          fmi2String resources, const fmi2CallbackFunctions *cb,
                                          fmi2Boolean visible, fmi2Boolean logging) {
    (void)guid; (void)resources; (void)visible; (void)logging;
    if (type != fmi2CoSimulation) return NULL;
    Pan *p = (Pan *)calloc(1, sizeof(Pan));
    if (!p) return NULL;
    if (cb) p->cb = *cb;
    strncpy(p->name, name ? name : "PanSeat", sizeof(p->name) - 1);
    p->v[4] = 10.0;
    p->v[5] = 20000.0;
    p->v[6] = 400.0;
    p->v[7] = 0.6;
    outputs(p);
    return p;
}

FMI2_Export void fmi2FreeInstance(fmi2Component c) { free(c); }

FMI2_Export fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
    (void)c; (void)on; (void)n; (void)cat;
    return fmi2OK;
}

FMI2_Export fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_on, fmi2Real tol, fmi2Real start,
                                           fmi2Boolean stop_on, fmi2Real stop) {
    (void)tol_on; (void)tol; (void)stop_on; (void)stop;
    ((Pan *)c)->time = start;
    return fmi2OK;
}

FMI2_Export fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }

FMI2_Export fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Pan *p = (Pan *)c;
    if (!(p->v[4] > 0.0)) return refuse(p, "mass must be positive");
    outputs(p);
    return fmi2OK;
}

FMI2_Export fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }

FMI2_Export fmi2Status fmi2Reset(fmi2Component c) {
    Pan *p = (Pan *)c;
    p->z = p->vz = p->time = 0.0;
    outputs(p);
    return fmi2OK;
}

FMI2_Export fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Pan *p = (Pan *)c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= NVR) return refuse(p, "unknown value reference");
        value[i] = p->v[vr[i]];
    }
    return fmi2OK;
}

FMI2_Export fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Pan *p = (Pan *)c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= NVR || vr[i] == 2 || vr[i] == 3) return refuse(p, "not an input or parameter");
        p->v[vr[i]] = value[i];
    }
    return fmi2OK;
}

FMI2_Export fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    (void)no_prior;
    Pan *p = (Pan *)c;
    if (!(h > 0.0)) return refuse(p, "communication step must be positive");
    int n = (int)llround(h / SUBSTEP);
    if (n < 1) n = 1;
    double dt = h / n;
    for (int k = 0; k < n; k++) {
        p->vz += dt * relative_acceleration(p, p->z, p->vz);
        p->z += dt * p->vz;
    }
    p->time = t + h;
    outputs(p);
    return isfinite(p->z) ? fmi2OK : refuse(p, "the pan's state is not finite");
}

/* what this seat does not provide */
#define NOT_PROVIDED(c) do { (void)(c); return fmi2Error; } while (0)
FMI2_Export fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    (void)vr; (void)n; (void)v; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    (void)vr; (void)n; (void)v; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)vr; (void)n; (void)v; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    (void)vr; (void)n; (void)v; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)vr; (void)n; (void)v; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    (void)vr; (void)n; (void)v; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; NOT_PROVIDED(c); }
FMI2_Export fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)s; NOT_PROVIDED(c); }
FMI2_Export fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; NOT_PROVIDED(c); }
FMI2_Export fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
    (void)s; (void)n; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    (void)s; (void)b; (void)n; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
    (void)b; (void)n; (void)s; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                                    const fmi2ValueReference z[], size_t nz,
                                                    const fmi2Real du[], fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)du; (void)dz; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                                   const fmi2Integer o[], const fmi2Real v[]) {
    (void)vr; (void)n; (void)o; (void)v; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                                    const fmi2Integer o[], fmi2Real v[]) {
    (void)vr; (void)n; (void)o; (void)v; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2CancelStep(fmi2Component c) { NOT_PROVIDED(c); }
FMI2_Export fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v) {
    (void)k; (void)v; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v) {
    (void)k; (void)v; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v) {
    (void)k; (void)v; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v) {
    (void)k; (void)v; NOT_PROVIDED(c);
}
FMI2_Export fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v) {
    (void)k; (void)v; NOT_PROVIDED(c);
}
