/*
 * FMU-state functions of both FMUs driven the way a careless master would, for valgrind memcheck
 * (scripts/memcheck.sh): get/set/free, slot reuse by fmi2GetFMUstate and fmi2DeSerializeFMUstate,
 * serialize/deserialize, freed and foreign state pointers (refused, never dereferenced), a state
 * of the other model, fmi2FreeInstance with states outstanding, and a logger that frees the
 * instance during fmi2DoStep. Official FMI 2.0 headers only; the loader of fmi2_loader.h.
 *
 * usage: fmu_state_memcheck PLANT_LIB PLANT_GUID CONTROLLER_LIB CONTROLLER_GUID
 * Exit status 0 when every call answered as expected.
 */
/* The entry points this program uses: the fields of Fmu (tests/c/fmi2_loader.h). */
#define FMU_FUNCTIONS(X)                                                                           \
    X(Instantiate) X(FreeInstance) X(SetupExperiment) X(EnterInitializationMode)                   \
    X(ExitInitializationMode) X(DoStep) X(GetReal) X(GetFMUstate) X(SetFMUstate) X(FreeFMUstate)   \
    X(SerializedFMUstateSize) X(SerializeFMUstate) X(DeSerializeFMUstate)
#include "fmi2_loader.h"

#define EXPECT(cond) CHECK(cond, "expected %s", #cond)

/* The logger's environment: when `free_on_next` is set, the next message frees the instance. */
typedef struct {
    const Fmu *fmu;
    fmi2Component c;
    int free_on_next;
    int freed;
    int messages;
} Env;

static void freeing_logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                           fmi2String message, ...) {
    Env *e = (Env *)env;
    char text[512];
    va_list ap;
    (void)name;
    (void)status;
    (void)category;
    va_start(ap, message);
    vsnprintf(text, sizeof text, message, ap);
    va_end(ap);
    e->messages++;
    if (e->free_on_next) {
        e->free_on_next = 0;
        e->freed = 1;
        e->fmu->FreeInstance(e->c);
    }
}

static fmi2Component start(const Fmu *f, Env *env, fmi2CallbackFunctions *cb) {
    fmi2Component c;
    memset(env, 0, sizeof *env);
    env->fmu = f;
    cb->logger = freeing_logger;
    cb->allocateMemory = calloc;
    cb->freeMemory = free;
    cb->stepFinished = NULL;
    cb->componentEnvironment = env;
    c = f->Instantiate("memcheck", fmi2CoSimulation, f->guid, f->resources, cb, fmi2False, fmi2False);
    EXPECT(c != NULL);
    env->c = c;
    EXPECT(f->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK);
    EXPECT(f->EnterInitializationMode(c) == fmi2OK);
    EXPECT(f->ExitInitializationMode(c) == fmi2OK);
    return c;
}

static double t_now = 0.0;

static void steps(const Fmu *f, fmi2Component c, int n) {
    int k;
    for (k = 0; k < n; k++) {
        EXPECT(f->DoStep(c, t_now, 1e-3, fmi2True) == fmi2OK);
        t_now += 1e-3;
    }
}

/* Serialize `s` into a fresh malloc'd buffer of *n bytes. */
static fmi2Byte *serialize(const Fmu *f, fmi2Component c, fmi2FMUstate s, size_t *n) {
    fmi2Byte *buf;
    EXPECT(f->SerializedFMUstateSize(c, s, n) == fmi2OK);
    buf = malloc(*n);
    EXPECT(f->SerializeFMUstate(c, s, buf, *n) == fmi2OK);
    return buf;
}

/* Everything for one model; `other` is the other model, for a state handed to the wrong FMU. */
static void exercise(const Fmu *f, const Fmu *other) {
    fmi2CallbackFunctions cb, cb2;
    Env env, env2;
    fmi2Component c, d;
    fmi2FMUstate s1 = NULL, s2 = NULL, s3 = NULL, copy, reused, theirs = NULL;
    fmi2Byte *blob;
    size_t n = 0;
    void *junk;
    int k;
    fmi2ValueReference vr0 = 0;
    fmi2Real v;

    t_now = 0.0;
    c = start(f, &env, &cb);
    steps(f, c, 10);
    EXPECT(f->GetFMUstate(c, &s1) == fmi2OK && s1 != NULL);
    reused = s1;
    steps(f, c, 5);
    EXPECT(f->GetFMUstate(c, &s1) == fmi2OK && s1 == reused); /* overwritten in place */
    EXPECT(f->GetFMUstate(c, &s2) == fmi2OK && s2 != NULL);
    EXPECT(f->SetFMUstate(c, s1) == fmi2OK);
    EXPECT(f->GetReal(c, &vr0, 1, &v) == fmi2OK);

    blob = serialize(f, c, s1, &n);
    EXPECT(f->DeSerializeFMUstate(c, blob, n, &s3) == fmi2OK && s3 != NULL);
    reused = s3;
    for (k = 0; k < 100; k++) /* the slot is reused: no allocation left behind */
        EXPECT(f->DeSerializeFMUstate(c, blob, n, &s3) == fmi2OK && s3 == reused);
    EXPECT(f->DeSerializeFMUstate(c, blob, n, &s1) == fmi2OK);
    blob[n / 2] ^= 0x55; /* corrupted: refused, the slot is left alone */
    EXPECT(f->DeSerializeFMUstate(c, blob, n, &s3) == fmi2Error && s3 == reused);
    free(blob);

    /* A freed state through a copy of its pointer: refused, not a double free. */
    copy = s2;
    EXPECT(f->FreeFMUstate(c, &s2) == fmi2OK && s2 == NULL);
    EXPECT(f->FreeFMUstate(c, &copy) == fmi2Error);
    EXPECT(f->SetFMUstate(c, copy) == fmi2Error);
    EXPECT(f->SerializedFMUstateSize(c, copy, &n) == fmi2Error);
    EXPECT(f->GetFMUstate(c, &copy) == fmi2Error);

    /* Foreign pointers: a small heap block, a state of the other model. */
    junk = malloc(8);
    EXPECT(f->SetFMUstate(c, (fmi2FMUstate)junk) == fmi2Error);
    free(junk);
    d = start(other, &env2, &cb2);
    EXPECT(other->GetFMUstate(d, &theirs) == fmi2OK);
    EXPECT(f->SetFMUstate(c, theirs) == fmi2Error);
    EXPECT(other->FreeFMUstate(d, &theirs) == fmi2OK);
    other->FreeInstance(d);

    /* Freed with s1 and s3 outstanding: the instance frees them (the pointers are now dead). */
    f->FreeInstance(c);
    s1 = s3 = NULL;

    /* A logger that frees the instance while fmi2DoStep reports an error. */
    t_now = 0.0;
    c = start(f, &env, &cb);
    EXPECT(f->GetFMUstate(c, &s1) == fmi2OK);
    env.free_on_next = 1;
    EXPECT(f->DoStep(c, 0.0, -1.0, fmi2True) == fmi2Error);
    EXPECT(env.freed == 1);
    EXPECT(env.messages >= 1);
}

int main(int argc, char **argv) {
    Fmu plant, ctrl;
    if (argc != 5) {
        fprintf(stderr, "usage: %s PLANT_LIB PLANT_GUID CONTROLLER_LIB CONTROLLER_GUID\n", argv[0]);
        return 2;
    }
    if (!load_fmu(&plant, argv[1], argv[2], "file:///nonexistent") ||
        !load_fmu(&ctrl, argv[3], argv[4], "file:///nonexistent"))
        return 2;
    exercise(&plant, &ctrl);
    exercise(&ctrl, &plant);
    library_close(plant.lib);
    library_close(ctrl.lib);
    if (failures) {
        fprintf(stderr, "%d unexpected results\n", failures);
        return 1;
    }
    printf("fmu_state_memcheck: all FMU-state calls answered as expected\n");
    return 0;
}
