/* Component pointers that are not a live instance of the library they are given to (issue 16,
 * defect 1), for both FMUs loaded in one process: plant components handed to every controller
 * function (and the reverse), in both interfaces, made in a thread of their own (a fresh heap
 * arena on Linux, where the block may end its mapping); then many instances made and freed and
 * every function called on the freed pointers (the Windows heap decommits freed pages). Every
 * call must answer fmi2Error (fmi2FreeInstance: nothing), and the instances handed over must
 * still work. Both libraries are unloaded at the end (valgrind: nothing definitely lost).
 * Official FMI 2.0 headers only; builds natively and with x86_64-w64-mingw32-gcc.
 *
 * usage: foreign_instances PLANT_LIB PLANT_GUID PLANT_RES CONTROLLER_LIB CONTROLLER_GUID CONTROLLER_RES N
 * N: instances of each FMU freed before the calls on freed pointers (N/10 handed over per
 * interface). Prints "REFUSED <calls> calls" and "OK: 0 check(s) failed"; exit 0 when every
 * check passed. */

#define FMU_FUNCTIONS(X)                                                                             \
  X(Instantiate) X(FreeInstance) X(SetDebugLogging) X(SetupExperiment) X(EnterInitializationMode)  \
  X(ExitInitializationMode) X(Terminate) X(Reset) X(GetReal) X(GetInteger) X(GetBoolean)           \
  X(GetString) X(SetReal) X(SetInteger) X(SetBoolean) X(SetString) X(GetFMUstate) X(SetFMUstate)   \
  X(FreeFMUstate) X(SerializedFMUstateSize) X(SerializeFMUstate) X(DeSerializeFMUstate)           \
  X(GetDirectionalDerivative) X(SetRealInputDerivatives) X(GetRealOutputDerivatives) X(DoStep)     \
  X(CancelStep) X(GetStatus) X(GetRealStatus) X(GetIntegerStatus) X(GetBooleanStatus)              \
  X(GetStringStatus) X(EnterEventMode) X(NewDiscreteStates) X(EnterContinuousTimeMode)             \
  X(CompletedIntegratorStep) X(SetTime) X(SetContinuousStates) X(GetDerivatives)                   \
  X(GetEventIndicators) X(GetContinuousStates) X(GetNominalsOfContinuousStates)
#include "fmi2_loader.h"

#ifdef _WIN32
typedef HANDLE Thread;
#else
#include <pthread.h>
typedef pthread_t Thread;
#endif

static long refused = 0;

/* Calls every function of `f` that takes a component (40 and fmi2FreeInstance) on `c`, with
 * arguments valid for a live instance; counts the answers other than fmi2Error. */
static int accepted_calls(const Fmu *f, fmi2Component c) {
  const fmi2ValueReference vr[1] = {0};
  const fmi2String cats[1] = {"logAll"};
  const fmi2Integer order[1] = {1};
  const fmi2Real seed[1] = {1.0};
  fmi2Real r[1] = {0.0};
  fmi2Integer i[1] = {0};
  fmi2Boolean b[1] = {0}, enter = 0, terminate = 0;
  fmi2String s[1] = {NULL};
  fmi2FMUstate st = NULL;
  size_t size = 0;
  fmi2Byte buf[64] = {0};
  fmi2Status status = fmi2OK;
  fmi2EventInfo info;
  fmi2Status answers[40];
  int k, n = 0, accepted = 0;
  memset(&info, 0, sizeof info);
  answers[n++] = f->SetDebugLogging(c, fmi2True, 1, cats);
  answers[n++] = f->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, 1.0);
  answers[n++] = f->EnterInitializationMode(c);
  answers[n++] = f->ExitInitializationMode(c);
  answers[n++] = f->Terminate(c);
  answers[n++] = f->Reset(c);
  answers[n++] = f->GetReal(c, vr, 1, r);
  answers[n++] = f->GetInteger(c, vr, 1, i);
  answers[n++] = f->GetBoolean(c, vr, 1, b);
  answers[n++] = f->GetString(c, vr, 1, s);
  answers[n++] = f->SetReal(c, vr, 1, r);
  answers[n++] = f->SetInteger(c, vr, 1, i);
  answers[n++] = f->SetBoolean(c, vr, 1, b);
  answers[n++] = f->SetString(c, vr, 1, s);
  answers[n++] = f->GetFMUstate(c, &st);
  answers[n++] = f->SetFMUstate(c, st);
  answers[n++] = f->FreeFMUstate(c, &st);
  answers[n++] = f->SerializedFMUstateSize(c, st, &size);
  answers[n++] = f->SerializeFMUstate(c, st, buf, sizeof buf);
  answers[n++] = f->DeSerializeFMUstate(c, buf, sizeof buf, &st);
  answers[n++] = f->GetDirectionalDerivative(c, vr, 1, vr, 1, seed, r);
  answers[n++] = f->SetRealInputDerivatives(c, vr, 1, order, r);
  answers[n++] = f->GetRealOutputDerivatives(c, vr, 1, order, r);
  answers[n++] = f->DoStep(c, 0.0, 1e-3, fmi2True);
  answers[n++] = f->CancelStep(c);
  answers[n++] = f->GetStatus(c, fmi2DoStepStatus, &status);
  answers[n++] = f->GetRealStatus(c, fmi2LastSuccessfulTime, r);
  answers[n++] = f->GetIntegerStatus(c, fmi2DoStepStatus, i);
  answers[n++] = f->GetBooleanStatus(c, fmi2Terminated, b);
  answers[n++] = f->GetStringStatus(c, fmi2PendingStatus, s);
  answers[n++] = f->EnterEventMode(c);
  answers[n++] = f->NewDiscreteStates(c, &info);
  answers[n++] = f->EnterContinuousTimeMode(c);
  answers[n++] = f->CompletedIntegratorStep(c, fmi2True, &enter, &terminate);
  answers[n++] = f->SetTime(c, 0.0);
  answers[n++] = f->SetContinuousStates(c, r, 1);
  answers[n++] = f->GetDerivatives(c, r, 1);
  answers[n++] = f->GetEventIndicators(c, r, 1);
  answers[n++] = f->GetContinuousStates(c, r, 1);
  answers[n++] = f->GetNominalsOfContinuousStates(c, r, 1);
  f->FreeInstance(c);
  for (k = 0; k < n; k++) {
    if (answers[k] != fmi2Error) accepted++;
  }
  refused += n - accepted;
  return accepted;
}

typedef struct {
  const Fmu *fmu;
  fmi2Type type;
  const fmi2CallbackFunctions *cb;
  long n;
  fmi2Component *made;
} Batch;

static fmi2Component instantiate(const Fmu *f, fmi2Type type, const fmi2CallbackFunctions *cb) {
  return f->Instantiate("inst", type, f->guid, f->resources, cb, fmi2False, fmi2False);
}

#ifdef _WIN32
static DWORD WINAPI make_batch(LPVOID arg) {
#else
static void *make_batch(void *arg) {
#endif
  Batch *b = (Batch *)arg;
  long k;
  for (k = 0; k < b->n; k++) b->made[k] = instantiate(b->fmu, b->type, b->cb);
  return 0;
}

/* Fills `b` with `b->n` instances made in a new thread (which fills its heap arena's mapping on
 * Linux, so that some instances end it). */
static void batch_in_thread(Batch *b) {
#ifdef _WIN32
  Thread t = CreateThread(NULL, 0, make_batch, b, 0, NULL);
  CHECK(t != NULL, "CreateThread failed");
  if (!t) return;
  WaitForSingleObject(t, INFINITE);
  CloseHandle(t);
#else
  Thread t;
  int e = pthread_create(&t, NULL, make_batch, b);
  CHECK(e == 0, "pthread_create failed: %d", e);
  if (e) return;
  pthread_join(t, NULL);
#endif
}

/* `n` instances of `owner` given to every function of `other`: refused, and still working after. */
static void hand_over(const Fmu *owner, const Fmu *other, fmi2Type type, long n, const char *what) {
  LogState log = {0};
  const fmi2CallbackFunctions cb = {logger, calloc, free, NULL, &log};
  Batch b;
  long k, accepted = 0, working = 0;
  b.fmu = owner, b.type = type, b.cb = &cb, b.n = n;
  b.made = (fmi2Component *)calloc((size_t)n, sizeof *b.made);
  CHECK(b.made != NULL, "out of memory");
  if (!b.made) return;
  batch_in_thread(&b);
  for (k = 0; k < n; k++) {
    CHECK(b.made[k] != NULL, "%s: fmi2Instantiate failed", what);
    if (b.made[k]) accepted += accepted_calls(other, b.made[k]);
  }
  CHECK(accepted == 0, "%s: %ld call(s) given to the other library not refused", what, accepted);
  CHECK(log.messages == 0, "%s: the owner's logger was reached %d time(s)", what, log.messages);
  for (k = 0; k < n; k++) {
    if (!b.made[k]) continue;
    if (owner->SetupExperiment(b.made[k], fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK &&
        owner->EnterInitializationMode(b.made[k]) == fmi2OK && owner->ExitInitializationMode(b.made[k]) == fmi2OK)
      working++;
    owner->FreeInstance(b.made[k]);
  }
  CHECK(working == n, "%s: only %ld of %ld instances still work", what, working, n);
  printf("handed over: %s\n", what);
  fflush(stdout);
  free(b.made);
}

/* `n` instances of `f` made (all alive at once, then freed), and `n` instantiate/free cycles;
 * then every function on every freed pointer. */
static void freed(const Fmu *f, long n, const char *what) {
  fmi2Component *made = (fmi2Component *)calloc((size_t)n, sizeof *made);
  long k, accepted = 0;
  CHECK(made != NULL, "out of memory");
  if (!made) return;
  for (k = 0; k < n; k++) made[k] = instantiate(f, fmi2CoSimulation, NULL);
  for (k = 0; k < n; k++) f->FreeInstance(made[k]);
  for (k = 0; k < n; k++) {
    fmi2Component c = instantiate(f, k % 2 ? fmi2CoSimulation : fmi2ModelExchange, NULL);
    CHECK(c != NULL, "%s: fmi2Instantiate failed", what);
    if (c) f->FreeInstance(c);
    if (k % 97 == 0) made[k] = c; /* some of the cycles' pointers too */
  }
  for (k = 0; k < n; k++) {
    if (made[k]) accepted += accepted_calls(f, made[k]);
  }
  CHECK(accepted == 0, "%s: %ld call(s) on freed instances not refused", what, accepted);
  free(made);
}

int main(int argc, char **argv) {
  Fmu plant, ctrl;
  long n;
  if (argc != 8) {
    fprintf(stderr, "usage: %s PLANT_LIB PLANT_GUID PLANT_RES CONTROLLER_LIB CONTROLLER_GUID CONTROLLER_RES N\n",
            argv[0]);
    return 2;
  }
  n = strtol(argv[7], NULL, 10);
  if (!load_fmu(&plant, argv[1], argv[2], argv[3]) || !load_fmu(&ctrl, argv[4], argv[5], argv[6])) return 2;

  hand_over(&plant, &ctrl, fmi2CoSimulation, n / 10 + 1, "plant (Co-Simulation) to the controller");
  hand_over(&plant, &ctrl, fmi2ModelExchange, n / 10 + 1, "plant (Model Exchange) to the controller");
  hand_over(&ctrl, &plant, fmi2CoSimulation, n / 10 + 1, "controller (Co-Simulation) to the plant");
  hand_over(&ctrl, &plant, fmi2ModelExchange, n / 10 + 1, "controller (Model Exchange) to the plant");
  freed(&ctrl, n, "controller");
  freed(&plant, n, "plant");
  printf("REFUSED %ld calls\n", refused);

  library_close(plant.lib);
  library_close(ctrl.lib);
  printf("%s: %d check(s) failed\n", failures ? "FAILED" : "OK", failures);
  return failures ? 1 : 0;
}
