/* A minimal FMI 2.0 co-simulation master in C: loads WingRockPlant and WingRockController
 * (dlopen/dlsym on POSIX, LoadLibrary/GetProcAddress on Windows; official headers only), runs the
 * closed loop for 1 s at 1 ms in Gauss-Seidel and Jacobi order, checks the result, and checks that
 * misuse returns fmi2Error. The same source builds natively and with x86_64-w64-mingw32-gcc.
 *
 * usage: closed_loop PLANT_LIB PLANT_GUID PLANT_RESOURCES CONTROLLER_LIB CONTROLLER_GUID CONTROLLER_RESOURCES
 * Prints one "RESULT <ordering> t=... phi=... p=... u=... e1=..." line per run; exit 0 when every
 * check passed. */

/* The entry points this master uses: the fields of Fmu (tests/c/fmi2_loader.h). */
#define FMU_FUNCTIONS(X)                                                                     \
  X(GetVersion) X(GetTypesPlatform) X(SetDebugLogging) X(Instantiate) X(FreeInstance)       \
  X(SetupExperiment) X(EnterInitializationMode) X(ExitInitializationMode) X(Terminate)      \
  X(Reset) X(GetReal) X(SetReal) X(DoStep) X(GetDirectionalDerivative)
#include "fmi2_loader.h"

/* Value references from modelDescription/WingRock{Plant,Controller}.xml (the Rust test checks
 * them against the packaged FMUs). */
#define VR_PLANT_PHI 0u /* WingRockPlant.phi */
#define VR_PLANT_P 1u /* WingRockPlant.p */
#define VR_PLANT_U 10u /* WingRockPlant.u */
#define VR_PLANT_ALPHA 20u /* WingRockPlant.alpha */
#define VR_PLANT_PHI0 31u /* WingRockPlant.phi0 */
#define VR_PLANT_P0 32u /* WingRockPlant.p0 */
#define VR_CTRL_PHI 0u /* WingRockController.phi */
#define VR_CTRL_P 1u /* WingRockController.p */
#define VR_CTRL_U 10u /* WingRockController.u */
#define VR_CTRL_E1 12u /* WingRockController.e1 */
#define VR_CTRL_K2 102u /* WingRockController.k2 */
#define VR_CTRL_SIGMA_MIN 109u /* WingRockController.sigma_min */
#define VR_UNKNOWN 999999u

#define STEP 1e-3
#define STOP 1.0
#define N_STEPS 1000
/* docs/model.md §4: position tolerance on e1. */
#define E1_TOL 0.01

static fmi2Component instantiate(const Fmu *f, const char *name, const fmi2CallbackFunctions *cb) {
  return f->Instantiate(name, fmi2CoSimulation, f->guid, f->resources, cb, fmi2False, fmi2False);
}

typedef struct {
  double phi[N_STEPS + 1], p[N_STEPS + 1], u[N_STEPS + 1], e1[N_STEPS + 1];
  double t_end;
} Run;

/* The large case at alpha = 25 deg (docs/model.md §3) for 1 s; 1 when every call succeeded. */
static int closed_loop(const Fmu *plant, const Fmu *ctrl, int jacobi, Run *run) {
  LogState plant_log = {0}, ctrl_log = {0};
  const fmi2CallbackFunctions plant_cb = {logger, calloc, free, NULL, &plant_log};
  const fmi2CallbackFunctions ctrl_cb = {logger, calloc, free, NULL, &ctrl_log};
  const fmi2ValueReference p_params[] = {VR_PLANT_ALPHA, VR_PLANT_PHI0, VR_PLANT_P0};
  const fmi2Real p_values[] = {25.0, 1.8, 1.0};
  const fmi2ValueReference p_out[] = {VR_PLANT_PHI, VR_PLANT_P}, p_in[] = {VR_PLANT_U};
  const fmi2ValueReference c_in[] = {VR_CTRL_PHI, VR_CTRL_P}, c_out[] = {VR_CTRL_U, VR_CTRL_E1};
  fmi2Real y[2], cu[2], t = 0.0;
  int k, ok = 1;
  fmi2Component pc = instantiate(plant, "plant", &plant_cb);
  fmi2Component cc = instantiate(ctrl, "controller", &ctrl_cb);
  CHECK(pc && cc, "fmi2Instantiate returned NULL");
  if (!pc || !cc) return 0;
  /* The stop time is where this clock ends (1 + 7e-16 s): an FMU ends a step that reaches a
     stop time within its tolerance on that stop time, and the last values would be those at
     1 s, not at the core loop's last time. */
  fmi2Real stop = 0.0;
  for (k = 0; k < N_STEPS; k++) stop += STEP;
  ok &= plant->SetupExperiment(pc, fmi2False, 0.0, 0.0, fmi2True, stop) == fmi2OK;
  ok &= ctrl->SetupExperiment(cc, fmi2False, 0.0, 0.0, fmi2True, stop) == fmi2OK;
  ok &= plant->SetReal(pc, p_params, 3, p_values) == fmi2OK;
  ok &= plant->EnterInitializationMode(pc) == fmi2OK && plant->ExitInitializationMode(pc) == fmi2OK;
  ok &= ctrl->EnterInitializationMode(cc) == fmi2OK && ctrl->ExitInitializationMode(cc) == fmi2OK;
  CHECK(ok, "initialization failed");
  for (k = 0; ok && k <= N_STEPS; k++) {
    ok &= plant->GetReal(pc, p_out, 2, y) == fmi2OK;
    if (jacobi) { /* all outputs first, then all inputs */
      ok &= ctrl->GetReal(cc, c_out, 2, cu) == fmi2OK;
      ok &= ctrl->SetReal(cc, c_in, 2, y) == fmi2OK;
    } else { /* plant outputs -> controller inputs, then u at the same point */
      ok &= ctrl->SetReal(cc, c_in, 2, y) == fmi2OK;
      ok &= ctrl->GetReal(cc, c_out, 2, cu) == fmi2OK;
    }
    ok &= plant->SetReal(pc, p_in, 1, cu) == fmi2OK;
    run->phi[k] = y[0], run->p[k] = y[1], run->u[k] = cu[0], run->e1[k] = cu[1];
    CHECK(isfinite(y[0]) && isfinite(y[1]) && isfinite(cu[0]) && isfinite(cu[1]),
          "non-finite value at t = %g", t);
    if (k == N_STEPS) break;
    ok &= ctrl->DoStep(cc, t, STEP, fmi2True) == fmi2OK;
    ok &= plant->DoStep(pc, t, STEP, fmi2True) == fmi2OK;
    t += STEP; /* the master's clock: t_{k+1} = t_k + h */
  }
  CHECK(ok, "%s run stopped at step %d (t = %g)", jacobi ? "Jacobi" : "Gauss-Seidel", k, t);
  run->t_end = t;
  CHECK(plant_log.errors == 0 && ctrl_log.errors == 0, "errors were logged during the run");
  ok &= plant->Terminate(pc) == fmi2OK && ctrl->Terminate(cc) == fmi2OK;
  plant->FreeInstance(pc);
  ctrl->FreeInstance(cc);
  return ok;
}

/* Misuse must return fmi2Error (or NULL from fmi2Instantiate) and log a reason. */
static void error_paths(const Fmu *ctrl) {
  LogState log = {0};
  const fmi2CallbackFunctions cb = {logger, calloc, free, NULL, &log};
  const fmi2ValueReference vr_u = VR_CTRL_U, vr_unknown = VR_UNKNOWN, vr_k2 = VR_CTRL_K2,
                           vr_sigma_min = VR_CTRL_SIGMA_MIN;
  const fmi2String bad_category[] = {"noSuchCategory"};
  fmi2Real value = 0.0, one = 1.0, minus_one = -1.0, seed = 1.0;
  fmi2Component c;
  int before;

  CHECK(ctrl->DoStep(NULL, 0.0, STEP, fmi2True) == fmi2Error, "fmi2DoStep(NULL) is not fmi2Error");
  CHECK(ctrl->GetReal(NULL, &vr_u, 1, &value) == fmi2Error, "fmi2GetReal(NULL) is not fmi2Error");
  CHECK(ctrl->Terminate(NULL) == fmi2Error, "fmi2Terminate(NULL) is not fmi2Error");

  before = log.errors;
  c = ctrl->Instantiate("bad-guid", fmi2CoSimulation, "{00000000-0000-0000-0000-000000000000}",
                        ctrl->resources, &cb, fmi2False, fmi2False);
  CHECK(c == NULL && log.errors > before, "a wrong GUID was accepted or not logged");
  if (c) ctrl->FreeInstance(c);
  /* The controller is a sampled Model Exchange unit too. */
  c = ctrl->Instantiate("model-exchange", fmi2ModelExchange, ctrl->guid, ctrl->resources, &cb,
                        fmi2False, fmi2False);
  CHECK(c != NULL, "fmi2ModelExchange was refused");
  if (c) ctrl->FreeInstance(c);

  c = instantiate(ctrl, "errors", &cb);
  CHECK(c != NULL, "fmi2Instantiate failed");
  if (!c) return;

#define EXPECT_ERROR(call, what)                                                          \
  do {                                                                                    \
    before = log.errors;                                                                  \
    CHECK((call) == fmi2Error, "%s: not fmi2Error", what);                                \
    CHECK(log.errors > before, "%s: no error logged", what);                              \
    CHECK(ctrl->Reset(c) == fmi2OK, "fmi2Reset after %s failed", what);                  \
  } while (0)

  EXPECT_ERROR(ctrl->DoStep(c, 0.0, STEP, fmi2True), "fmi2DoStep before initialization");
  EXPECT_ERROR(ctrl->ExitInitializationMode(c), "fmi2ExitInitializationMode without Enter");
  EXPECT_ERROR(ctrl->SetDebugLogging(c, fmi2True, 1, bad_category), "an unknown log category");

  /* In step mode (where the calls themselves are allowed): bad arguments and bad sequences. */
#define TO_STEP_MODE()                                                                    \
  CHECK(ctrl->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK &&         \
            ctrl->EnterInitializationMode(c) == fmi2OK &&                                 \
            ctrl->ExitInitializationMode(c) == fmi2OK,                                    \
        "initialization failed")
  TO_STEP_MODE();
  CHECK(ctrl->GetReal(c, &vr_u, 1, &value) == fmi2OK && isfinite(value), "fmi2GetReal(u) failed");
  EXPECT_ERROR(ctrl->GetReal(c, &vr_unknown, 1, &value), "fmi2GetReal of an unknown VR");
  TO_STEP_MODE();
  EXPECT_ERROR(ctrl->SetReal(c, &vr_unknown, 1, &one), "fmi2SetReal of an unknown VR");
  TO_STEP_MODE();
  EXPECT_ERROR(ctrl->GetReal(c, &vr_u, 1, NULL), "fmi2GetReal with value NULL");
  TO_STEP_MODE();
  EXPECT_ERROR(ctrl->GetDirectionalDerivative(c, &vr_u, 1, &vr_k2, 1, &seed, &value),
               "fmi2GetDirectionalDerivative");
  TO_STEP_MODE();
  EXPECT_ERROR(ctrl->SetReal(c, &vr_sigma_min, 1, &one),
               "setting the fixed parameter sigma_min after initialization");
  TO_STEP_MODE();
  CHECK(ctrl->SetReal(c, &vr_k2, 1, &one) == fmi2OK, "retuning the tunable k2 after initialization failed");
  EXPECT_ERROR(ctrl->SetReal(c, &vr_k2, 1, &minus_one), "retuning k2 to -1 (k2 > 0)");
  TO_STEP_MODE();
  EXPECT_ERROR(ctrl->SetReal(c, &vr_u, 1, &one), "setting the output u");
  TO_STEP_MODE();
  EXPECT_ERROR(ctrl->DoStep(c, 0.5, STEP, fmi2True), "fmi2DoStep at t = 0.5 when the FMU is at 0");
  TO_STEP_MODE();
  EXPECT_ERROR(ctrl->EnterInitializationMode(c), "fmi2EnterInitializationMode in step mode");
  /* Still usable after all that. */
  TO_STEP_MODE();
  CHECK(ctrl->DoStep(c, 0.0, STEP, fmi2True) == fmi2OK, "fmi2DoStep after the error paths failed");
  CHECK(ctrl->Terminate(c) == fmi2OK, "fmi2Terminate failed");
  ctrl->FreeInstance(c);
  printf("error paths: %d errors logged, last: %s\n", log.errors, log.last);
}

static void report(const char *ordering, const Run *r) {
  printf("RESULT %s t=%.17g phi=%.17g p=%.17g u=%.17g e1=%.17g\n", ordering, r->t_end,
         r->phi[N_STEPS], r->p[N_STEPS], r->u[N_STEPS], r->e1[N_STEPS]);
}

int main(int argc, char **argv) {
  static Run gs, jacobi;
  Fmu plant, ctrl;
  double gap_end, gap_max = 0.0;
  int k;
  if (argc != 7) {
    fprintf(stderr, "usage: %s PLANT_LIB PLANT_GUID PLANT_RESOURCES CONTROLLER_LIB CONTROLLER_GUID "
                    "CONTROLLER_RESOURCES\n", argv[0]);
    return 2;
  }
  if (!load_fmu(&plant, argv[1], argv[2], argv[3]) || !load_fmu(&ctrl, argv[4], argv[5], argv[6]))
    return 1;
  CHECK(strcmp(plant.GetVersion(), fmi2Version) == 0, "fmi2GetVersion: %s", plant.GetVersion());
  CHECK(strcmp(ctrl.GetTypesPlatform(), fmi2TypesPlatform) == 0, "fmi2GetTypesPlatform: %s",
        ctrl.GetTypesPlatform());

  CHECK(closed_loop(&plant, &ctrl, 0, &gs), "Gauss-Seidel run failed");
  CHECK(closed_loop(&plant, &ctrl, 1, &jacobi), "Jacobi run failed");
  report("gauss-seidel", &gs);
  report("jacobi", &jacobi);
  CHECK(fabs(gs.e1[N_STEPS]) <= E1_TOL, "Gauss-Seidel |e1(1 s)| = %g", fabs(gs.e1[N_STEPS]));
  CHECK(fabs(jacobi.e1[N_STEPS]) <= E1_TOL, "Jacobi |e1(1 s)| = %g", fabs(jacobi.e1[N_STEPS]));
  for (k = 0; k <= N_STEPS; k++)
    if (fabs(gs.phi[k] - jacobi.phi[k]) > gap_max) gap_max = fabs(gs.phi[k] - jacobi.phi[k]);
  gap_end = fabs(gs.phi[N_STEPS] - jacobi.phi[N_STEPS]);
  printf("orderings: |phi_gs - phi_jacobi| at 1 s = %.3g, max over the run = %.3g\n", gap_end, gap_max);
  CHECK(gap_end <= E1_TOL, "the orderings differ by %g rad at 1 s", gap_end);

  error_paths(&ctrl);

  library_close(plant.lib);
  library_close(ctrl.lib);
  printf("%s: %d check(s) failed\n", failures ? "FAIL" : "OK", failures);
  return failures ? 1 : 0;
}
