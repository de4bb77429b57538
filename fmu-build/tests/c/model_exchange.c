/* A minimal FMI 2.0 Model Exchange master in C for WingRockPlant (dlopen/dlsym on POSIX,
 * LoadLibrary/GetProcAddress on Windows; official headers only): integrates the plant with its
 * own fixed-step RK4 for 1 s at 1 ms, reads the exact Jacobian, runs the open-loop large start
 * into the runaway limit (locating the crossing of the event indicators by halving the step) and
 * checks that the FMU ends the simulation there, and checks that misuse returns fmi2Error. The
 * same source builds natively and with x86_64-w64-mingw32-gcc.
 *
 * usage: model_exchange PLANT_LIB PLANT_GUID PLANT_RESOURCES NX PHI_INDEX P_INDEX
 * NX is the number of continuous states, PHI_INDEX and P_INDEX the positions of phi and p in the
 * state vector (a master reads them from the model description: ModelStructure/Derivatives).
 * Prints "RESULT rk4 t=... phi=... p=...", "JACOBIAN dphi=... dp=...", "TERMINATED t=... phi=...
 * p=..." and "OK: <n> check(s) failed"; exit 0 when every check passed. */

/* The entry points this master uses: the fields of Fmu (tests/c/fmi2_loader.h). */
#define FMU_FUNCTIONS(X)                                                                      \
  X(Instantiate) X(FreeInstance) X(SetupExperiment) X(EnterInitializationMode)               \
  X(ExitInitializationMode) X(Terminate) X(GetReal) X(SetReal) X(DoStep)                     \
  X(GetDirectionalDerivative) X(EnterEventMode) X(NewDiscreteStates) X(EnterContinuousTimeMode) \
  X(CompletedIntegratorStep) X(SetTime) X(SetContinuousStates) X(GetDerivatives)              \
  X(GetEventIndicators) X(GetContinuousStates) X(GetNominalsOfContinuousStates)
#include "fmi2_loader.h"

/* Value references from modelDescription/WingRockPlant.xml (the Rust test checks them). */
#define VR_PLANT_PHI 0u /* WingRockPlant.phi */
#define VR_PLANT_P 1u /* WingRockPlant.p */
#define VR_PLANT_DER_P 4u /* WingRockPlant.der(p) */
#define VR_PLANT_U 10u /* WingRockPlant.u */
#define VR_PLANT_ALPHA 20u /* WingRockPlant.alpha */
#define VR_PLANT_PHI0 31u /* WingRockPlant.phi0 */
#define VR_PLANT_P0 32u /* WingRockPlant.p0 */

#define MAX_NX 64
#define NZ 2

/* The state vector's length and where phi and p are in it (the command line). */
static int nx, i_phi, i_p;

/* An ME instance with alpha, phi0, p0, u set, initialized, after the first event update, in
 * continuous-time mode; NULL on failure. */
static fmi2Component start(const Fmu *f, const fmi2CallbackFunctions *cb, double phi0, double p0, double u) {
  const fmi2ValueReference vrs[] = {VR_PLANT_ALPHA, VR_PLANT_PHI0, VR_PLANT_P0, VR_PLANT_U};
  const fmi2Real values[] = {25.0, phi0, p0, u};
  fmi2EventInfo info;
  fmi2Component c = f->Instantiate("plant", fmi2ModelExchange, f->guid, f->resources, cb, fmi2False, fmi2False);
  CHECK(c != NULL, "fmi2Instantiate(fmi2ModelExchange) returned NULL");
  if (!c) return NULL;
  CHECK(f->SetReal(c, vrs, 4, values) == fmi2OK, "fmi2SetReal");
  CHECK(f->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK, "fmi2SetupExperiment");
  CHECK(f->EnterInitializationMode(c) == fmi2OK, "fmi2EnterInitializationMode");
  CHECK(f->ExitInitializationMode(c) == fmi2OK, "fmi2ExitInitializationMode");
  memset(&info, 0, sizeof info);
  CHECK(f->NewDiscreteStates(c, &info) == fmi2OK && !info.terminateSimulation && !info.newDiscreteStatesNeeded,
        "first fmi2NewDiscreteStates");
  CHECK(f->EnterContinuousTimeMode(c) == fmi2OK, "fmi2EnterContinuousTimeMode");
  return c;
}

/* dx at (t, x) through the FMU. */
static int derivatives(const Fmu *f, fmi2Component c, double t, const double *x, double *dx) {
  return f->SetTime(c, t) == fmi2OK && f->SetContinuousStates(c, x, nx) == fmi2OK &&
         f->GetDerivatives(c, dx, nx) == fmi2OK;
}

/* One RK4 step of size h from (t, x) into y; 0 if a call failed. */
static int rk4(const Fmu *f, fmi2Component c, double t, const double *x, double h, double *y) {
  double k1[MAX_NX], k2[MAX_NX], k3[MAX_NX], k4[MAX_NX], z[MAX_NX];
  int i, ok = derivatives(f, c, t, x, k1);
  for (i = 0; i < nx; i++) z[i] = x[i] + h / 2 * k1[i];
  ok = ok && derivatives(f, c, t + h / 2, z, k2);
  for (i = 0; i < nx; i++) z[i] = x[i] + h / 2 * k2[i];
  ok = ok && derivatives(f, c, t + h / 2, z, k3);
  for (i = 0; i < nx; i++) z[i] = x[i] + h * k3[i];
  ok = ok && derivatives(f, c, t + h, z, k4);
  for (i = 0; i < nx; i++) y[i] = x[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return ok;
}

/* Accept (t, x): set it and complete the integrator step; the terminateSimulation flag. */
static int accept(const Fmu *f, fmi2Component c, double t, const double *x) {
  fmi2Boolean enter = fmi2True, terminate = fmi2True;
  CHECK(f->SetTime(c, t) == fmi2OK && f->SetContinuousStates(c, x, nx) == fmi2OK, "set t = %g", t);
  CHECK(f->CompletedIntegratorStep(c, fmi2True, &enter, &terminate) == fmi2OK, "fmi2CompletedIntegratorStep");
  CHECK(!enter, "enterEventMode requested");
  return terminate;
}

static void nominal_run(const Fmu *f) {
  LogState log = {0};
  const fmi2CallbackFunctions cb = {logger, calloc, free, NULL, &log};
  double t = 0.0, x[MAX_NX], y[MAX_NX], nominal[MAX_NX], a[2], out[2];
  const fmi2ValueReference der[] = {VR_PLANT_DER_P}, states[] = {VR_PLANT_PHI, VR_PLANT_P};
  const fmi2Real seed_phi[] = {1.0, 0.0}, seed_p[] = {0.0, 1.0};
  int k;
  fmi2Component c = start(f, &cb, 0.2, 0.05, 0.1);
  if (!c) return;
  CHECK(f->GetContinuousStates(c, x, nx) == fmi2OK && x[i_phi] == 0.2 && x[i_p] == 0.05, "initial states");
  CHECK(f->GetNominalsOfContinuousStates(c, nominal, nx) == fmi2OK && nominal[i_phi] == 1.0 && nominal[i_p] == 1.0,
        "nominals");
  for (k = 1; k <= 1000; k++) {
    CHECK(rk4(f, c, t, x, 1e-3, y), "RK4 step %d", k);
    t = k * 1e-3;
    memcpy(x, y, (size_t)nx * sizeof *x);
    CHECK(!accept(f, c, t, x), "terminated at t = %g", t);
  }
  CHECK(f->GetReal(c, states, 2, out) == fmi2OK && out[0] == x[i_phi] && out[1] == x[i_p], "outputs = states");
  printf("RESULT rk4 t=%.17g phi=%.17g p=%.17g\n", t, x[i_phi], x[i_p]);
  CHECK(f->GetDirectionalDerivative(c, der, 1, states, 2, seed_phi, &a[0]) == fmi2OK &&
            f->GetDirectionalDerivative(c, der, 1, states, 2, seed_p, &a[1]) == fmi2OK,
        "fmi2GetDirectionalDerivative");
  printf("JACOBIAN dphi=%.17g dp=%.17g\n", a[0], a[1]);
  CHECK(f->Terminate(c) == fmi2OK, "fmi2Terminate");
  CHECK(log.errors == 0, "%d error(s) logged", log.errors);
  f->FreeInstance(c);
}

static void runaway_run(const Fmu *f) {
  LogState log = {0};
  const fmi2CallbackFunctions cb = {logger, calloc, free, NULL, &log};
  double t = 0.0, h = 1e-3, x[MAX_NX], y[MAX_NX], z[NZ];
  fmi2EventInfo info;
  fmi2Status status;
  int steps = 0;
  fmi2Component c = start(f, &cb, 1.8, 1.0, 0.0);
  if (!c) return;
  CHECK(f->GetContinuousStates(c, x, nx) == fmi2OK && x[i_phi] == 1.8 && x[i_p] == 1.0, "initial states");
  /* Step; across a sign change of an indicator (or a non-finite state) halve the step. */
  while (h > 1e-14 && t < 10.0 && steps++ < 100000) {
    int inside = rk4(f, c, t, x, h, y) && isfinite(y[i_phi]) && isfinite(y[i_p]);
    if (inside) {
      CHECK(f->SetContinuousStates(c, y, nx) == fmi2OK, "set states");
      CHECK(f->GetEventIndicators(c, z, NZ) == fmi2OK, "fmi2GetEventIndicators");
      inside = z[0] > 0 && z[1] > 0;
    }
    if (inside) {
      t += h;
      memcpy(x, y, (size_t)nx * sizeof *x);
      CHECK(!accept(f, c, t, x), "terminated inside the region at t = %g", t);
    } else {
      h /= 2;
    }
  }
  CHECK(h <= 1e-14, "no escape found: t = %g", t);
  CHECK(f->SetContinuousStates(c, x, nx) == fmi2OK, "set located state");
  CHECK(f->EnterEventMode(c) == fmi2OK, "fmi2EnterEventMode");
  memset(&info, 0, sizeof info);
  log.warnings = 0;
  status = f->NewDiscreteStates(c, &info);
  CHECK(status == fmi2Warning && info.terminateSimulation == fmi2True,
        "fmi2NewDiscreteStates at the crossing: status %d, terminateSimulation %d", (int)status,
        (int)info.terminateSimulation);
  CHECK(log.warnings == 1 && strstr(log.last, "terminateSimulation") && strstr(log.last, "phi = "),
        "no terminateSimulation message: %s", log.last);
  printf("TERMINATED t=%.17g phi=%.17g p=%.17g\n", t, x[i_phi], x[i_p]);
  CHECK(f->Terminate(c) == fmi2OK, "fmi2Terminate");
  f->FreeInstance(c);
}

static void error_paths(const Fmu *f) {
  LogState log = {0};
  const fmi2CallbackFunctions cb = {logger, calloc, free, NULL, &log};
  double x[MAX_NX + 1] = {0.0}, nan_state[MAX_NX];
  fmi2EventInfo info;
  int before, i;
  fmi2Component c = start(f, &cb, 0.2, 0.05, 0.0);
  if (!c) return;
  for (i = 0; i < nx; i++) nan_state[i] = 0.1;
  nan_state[i_p] = strtod("nan", NULL);
  before = log.errors;
  CHECK(f->GetDerivatives(c, x, nx + 1) == fmi2Error, "wrong nx accepted");
  CHECK(f->GetEventIndicators(c, x, 1) == fmi2Error, "wrong ni accepted");
  CHECK(f->SetContinuousStates(c, nan_state, nx) == fmi2Error, "NaN state accepted");
  CHECK(f->SetContinuousStates(c, NULL, nx) == fmi2Error, "NULL states accepted");
  CHECK(f->NewDiscreteStates(c, &info) == fmi2Error, "fmi2NewDiscreteStates in continuous-time mode");
  CHECK(f->DoStep(c, 0.0, 1e-3, fmi2True) == fmi2Error, "fmi2DoStep on an ME instance");
  CHECK(log.errors - before == 6, "%d error(s) logged for 6 refused calls", log.errors - before);
  CHECK(f->GetContinuousStates(c, x, nx) == fmi2OK && x[i_phi] == 0.2 && x[i_p] == 0.05, "state changed");
  printf("error paths: %d refused with a log message\n", log.errors - before);
  f->FreeInstance(c);
}

int main(int argc, char **argv) {
  Fmu plant;
  if (argc != 7) {
    fprintf(stderr, "usage: %s PLANT_LIB PLANT_GUID PLANT_RESOURCES NX PHI_INDEX P_INDEX\n", argv[0]);
    return 2;
  }
  nx = atoi(argv[4]);
  i_phi = atoi(argv[5]);
  i_p = atoi(argv[6]);
  if (nx < 2 || nx > MAX_NX || i_phi < 0 || i_phi >= nx || i_p < 0 || i_p >= nx || i_phi == i_p) {
    fprintf(stderr, "bad state layout: NX %s (2..%d), PHI_INDEX %s, P_INDEX %s\n", argv[4], MAX_NX, argv[5], argv[6]);
    return 2;
  }
  if (!load_fmu(&plant, argv[1], argv[2], argv[3])) return 1;
  nominal_run(&plant);
  runaway_run(&plant);
  error_paths(&plant);
  library_close(plant.lib);
  printf("%s: %d check(s) failed\n", failures ? "FAILED" : "OK", failures);
  return failures ? 1 : 0;
}
