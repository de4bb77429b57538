/* A minimal FMI 3.0 co-simulation master in C, the FMI 3.0 counterpart of closed_loop.c: loads
 * WingRockPlant and WingRockController (loader.h; official FMI 3.0 headers only), runs the same
 * closed loop for 1 s at 1 ms in Gauss-Seidel and Jacobi order, checks the result and that
 * fmi3DoStep neither asks for event handling nor ends the simulation, and checks that misuse
 * returns fmi3Error with a logged reason. Builds natively and with zig for aarch64 Linux.
 *
 * usage: closed_loop3 PLANT_LIB PLANT_TOKEN PLANT_RESOURCES CONTROLLER_LIB CONTROLLER_TOKEN CONTROLLER_RESOURCES
 * (TOKEN: the instantiationToken; RESOURCES: the resources folder's path, ending in '/').
 * Prints one "RESULT <ordering> t=... phi=... p=... u=... e1=..." line per run, as closed_loop.c
 * does; exit 0 when every check passed. */

#include "loader.h"

#include "fmi3Functions.h"

/* The entry points this master uses, typed with the standard's fmi3...TYPE. */
#define FMU3_FUNCTIONS(X)                                                                       \
  X(GetVersion) X(InstantiateCoSimulation) X(FreeInstance) X(EnterInitializationMode)         \
  X(ExitInitializationMode) X(Terminate) X(Reset) X(GetFloat64) X(SetFloat64) X(DoStep)

#define FMU3_FIELD(name) fmi3##name##TYPE *name;
typedef struct {
  Library lib;
  const char *token;
  const char *resources;
  FMU3_FUNCTIONS(FMU3_FIELD)
} Fmu3;
#undef FMU3_FIELD

/* Value references from modelDescription/fmi3/WingRock{Plant,Controller}.xml (the Rust test
 * checks them against the packaged FMUs); the scalars keep their FMI 2.0 ones. */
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
#define VR_UNKNOWN 999999u

#define STEP 1e-3
#define N_STEPS 1000
/* docs/model.md §4: position tolerance on e1. */
#define E1_TOL 0.01

/* FMI 3.0's logger: not variadic, the message is the text. */
static void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                    fmi3String message) {
  LogState *log = (LogState *)env;
  snprintf(log->last, sizeof log->last, "%s", message ? message : "");
  log->messages++;
  if (status == fmi3Warning) log->warnings++;
  if (status == fmi3Error || status == fmi3Fatal) log->errors++;
  fprintf(stderr, "  [%s|status %d] %s\n", category ? category : "?", (int)status, log->last);
}

/* Loads the library at `path` and every FMU3_FUNCTIONS entry point; 0 (with a message) on failure. */
static int load_fmu3(Fmu3 *f, const char *path, const char *token, const char *resources) {
  int ok = 1;
  memset(f, 0, sizeof *f);
  f->token = token;
  f->resources = resources;
  f->lib = library_open(path);
  if (!f->lib) {
    fprintf(stderr, "cannot load %s: %s\n", path, library_error());
    return 0;
  }
#define FMU3_LOAD(name) ok &= load_symbol(f->lib, "fmi3" #name, &f->name, sizeof f->name);
  FMU3_FUNCTIONS(FMU3_LOAD)
#undef FMU3_LOAD
  return ok;
}

static fmi3Instance instantiate(const Fmu3 *f, const char *name, const char *token, LogState *log) {
  return f->InstantiateCoSimulation(name, token, f->resources, fmi3False, fmi3False, fmi3False,
                                    fmi3False, NULL, 0, log, logger3, NULL);
}

/* fmi3DoStep, checking that a step of these FMUs completes without event or termination. */
static int do_step(const Fmu3 *f, fmi3Instance inst, double t) {
  fmi3Boolean event = fmi3True, terminate = fmi3True, early = fmi3True;
  fmi3Float64 last = -1.0;
  if (f->DoStep(inst, t, STEP, fmi3True, &event, &terminate, &early, &last) != fmi3OK) return 0;
  CHECK(!event && !terminate && !early, "fmi3DoStep at t = %g: event %d, terminate %d, early %d",
        t, (int)event, (int)terminate, (int)early);
  CHECK(last == t + STEP, "fmi3DoStep at t = %g: lastSuccessfulTime %.17g", t, last);
  return 1;
}

typedef struct {
  double phi[N_STEPS + 1], p[N_STEPS + 1], u[N_STEPS + 1], e1[N_STEPS + 1];
  double t_end;
} Run;

/* The large case at alpha = 25 deg (docs/model.md §3) for 1 s, as closed_loop.c runs it; 1 when
 * every call succeeded. */
static int closed_loop(const Fmu3 *plant, const Fmu3 *ctrl, int jacobi, Run *run) {
  LogState plant_log = {0}, ctrl_log = {0};
  const fmi3ValueReference p_params[] = {VR_PLANT_ALPHA, VR_PLANT_PHI0, VR_PLANT_P0};
  const fmi3Float64 p_values[] = {25.0, 1.8, 1.0};
  const fmi3ValueReference p_out[] = {VR_PLANT_PHI, VR_PLANT_P}, p_in[] = {VR_PLANT_U};
  const fmi3ValueReference c_in[] = {VR_CTRL_PHI, VR_CTRL_P}, c_out[] = {VR_CTRL_U, VR_CTRL_E1};
  fmi3Float64 y[2], cu[2], t = 0.0, stop = 0.0;
  int k, ok = 1;
  fmi3Instance pi = instantiate(plant, "plant", plant->token, &plant_log);
  fmi3Instance ci = instantiate(ctrl, "controller", ctrl->token, &ctrl_log);
  CHECK(pi && ci, "fmi3InstantiateCoSimulation returned NULL");
  if (!pi || !ci) return 0;
  /* The stop time is where this clock ends (see closed_loop.c). */
  for (k = 0; k < N_STEPS; k++) stop += STEP;
  ok &= plant->SetFloat64(pi, p_params, 3, p_values, 3) == fmi3OK;
  ok &= plant->EnterInitializationMode(pi, fmi3False, 0.0, 0.0, fmi3True, stop) == fmi3OK;
  ok &= ctrl->EnterInitializationMode(ci, fmi3False, 0.0, 0.0, fmi3True, stop) == fmi3OK;
  ok &= plant->ExitInitializationMode(pi) == fmi3OK && ctrl->ExitInitializationMode(ci) == fmi3OK;
  CHECK(ok, "initialization failed");
  for (k = 0; ok && k <= N_STEPS; k++) {
    ok &= plant->GetFloat64(pi, p_out, 2, y, 2) == fmi3OK;
    if (jacobi) { /* all outputs first, then all inputs */
      ok &= ctrl->GetFloat64(ci, c_out, 2, cu, 2) == fmi3OK;
      ok &= ctrl->SetFloat64(ci, c_in, 2, y, 2) == fmi3OK;
    } else { /* plant outputs -> controller inputs, then u at the same point */
      ok &= ctrl->SetFloat64(ci, c_in, 2, y, 2) == fmi3OK;
      ok &= ctrl->GetFloat64(ci, c_out, 2, cu, 2) == fmi3OK;
    }
    ok &= plant->SetFloat64(pi, p_in, 1, cu, 1) == fmi3OK;
    run->phi[k] = y[0], run->p[k] = y[1], run->u[k] = cu[0], run->e1[k] = cu[1];
    CHECK(isfinite(y[0]) && isfinite(y[1]) && isfinite(cu[0]) && isfinite(cu[1]),
          "non-finite value at t = %g", t);
    if (k == N_STEPS) break;
    ok &= do_step(ctrl, ci, t) && do_step(plant, pi, t);
    t += STEP; /* the master's clock: t_{k+1} = t_k + h */
  }
  CHECK(ok, "%s run stopped at step %d (t = %g)", jacobi ? "Jacobi" : "Gauss-Seidel", k, t);
  run->t_end = t;
  CHECK(plant_log.errors == 0 && ctrl_log.errors == 0, "errors were logged during the run");
  ok &= plant->Terminate(pi) == fmi3OK && ctrl->Terminate(ci) == fmi3OK;
  plant->FreeInstance(pi);
  ctrl->FreeInstance(ci);
  return ok;
}

/* Misuse must return fmi3Error (or NULL from fmi3InstantiateCoSimulation) and log a reason. */
static void error_paths(const Fmu3 *ctrl) {
  LogState log = {0};
  const fmi3ValueReference vr_u = VR_CTRL_U, vr_unknown = VR_UNKNOWN, vr_k2 = VR_CTRL_K2;
  fmi3Float64 value = 0.0, minus_one = -1.0, two[2] = {0.0, 0.0};
  fmi3Boolean event, terminate, early;
  fmi3Float64 last;
  fmi3Instance c;
  int before;

  CHECK(ctrl->GetFloat64(NULL, &vr_u, 1, &value, 1) == fmi3Error, "fmi3GetFloat64(NULL) is not fmi3Error");
  CHECK(ctrl->Terminate(NULL) == fmi3Error, "fmi3Terminate(NULL) is not fmi3Error");

  before = log.errors;
  c = instantiate(ctrl, "bad-token", "{00000000-0000-0000-0000-000000000000}", &log);
  CHECK(c == NULL && log.errors > before, "a wrong instantiationToken was accepted or not logged");
  if (c) ctrl->FreeInstance(c);

  c = instantiate(ctrl, "errors", ctrl->token, &log);
  CHECK(c != NULL, "fmi3InstantiateCoSimulation failed");
  if (!c) return;

#define EXPECT_ERROR(call, what)                                                          \
  do {                                                                                    \
    before = log.errors;                                                                  \
    CHECK((call) == fmi3Error, "%s: not fmi3Error", what);                                \
    CHECK(log.errors > before, "%s: no error logged", what);                              \
    CHECK(ctrl->Reset(c) == fmi3OK, "fmi3Reset after %s failed", what);                  \
  } while (0)
#define STEP_AT(t) ctrl->DoStep(c, (t), STEP, fmi3True, &event, &terminate, &early, &last)

  EXPECT_ERROR(STEP_AT(0.0), "fmi3DoStep before initialization");
  EXPECT_ERROR(ctrl->ExitInitializationMode(c), "fmi3ExitInitializationMode without Enter");

  /* In step mode (where the calls themselves are allowed): bad arguments and bad sequences. */
#define TO_STEP_MODE()                                                                          \
  CHECK(ctrl->EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) == fmi3OK &&       \
            ctrl->ExitInitializationMode(c) == fmi3OK,                                          \
        "initialization failed")
  TO_STEP_MODE();
  CHECK(ctrl->GetFloat64(c, &vr_u, 1, &value, 1) == fmi3OK && isfinite(value), "fmi3GetFloat64(u) failed");
  EXPECT_ERROR(ctrl->GetFloat64(c, &vr_unknown, 1, &value, 1), "fmi3GetFloat64 of an unknown VR");
  TO_STEP_MODE();
  EXPECT_ERROR(ctrl->GetFloat64(c, &vr_u, 1, two, 2), "fmi3GetFloat64 with nValues 2 for one scalar");
  TO_STEP_MODE();
  EXPECT_ERROR(ctrl->SetFloat64(c, &vr_k2, 1, &minus_one, 1), "retuning k2 to -1 (k2 > 0)");
  TO_STEP_MODE();
  EXPECT_ERROR(STEP_AT(0.5), "fmi3DoStep at t = 0.5 when the FMU is at 0");
  /* Still usable after all that. */
  TO_STEP_MODE();
  CHECK(STEP_AT(0.0) == fmi3OK, "fmi3DoStep after the error paths failed");
  CHECK(ctrl->Terminate(c) == fmi3OK, "fmi3Terminate failed");
  ctrl->FreeInstance(c);
  printf("error paths: %d errors logged, last: %s\n", log.errors, log.last);
}

static void report(const char *ordering, const Run *r) {
  printf("RESULT %s t=%.17g phi=%.17g p=%.17g u=%.17g e1=%.17g\n", ordering, r->t_end,
         r->phi[N_STEPS], r->p[N_STEPS], r->u[N_STEPS], r->e1[N_STEPS]);
}

int main(int argc, char **argv) {
  static Run gs, jacobi;
  Fmu3 plant, ctrl;
  if (argc != 7) {
    fprintf(stderr, "usage: %s PLANT_LIB PLANT_TOKEN PLANT_RESOURCES CONTROLLER_LIB CONTROLLER_TOKEN "
                    "CONTROLLER_RESOURCES\n", argv[0]);
    return 2;
  }
  if (!load_fmu3(&plant, argv[1], argv[2], argv[3]) || !load_fmu3(&ctrl, argv[4], argv[5], argv[6]))
    return 1;
  CHECK(strcmp(plant.GetVersion(), fmi3Version) == 0, "fmi3GetVersion: %s", plant.GetVersion());

  CHECK(closed_loop(&plant, &ctrl, 0, &gs), "Gauss-Seidel run failed");
  CHECK(closed_loop(&plant, &ctrl, 1, &jacobi), "Jacobi run failed");
  report("gauss-seidel", &gs);
  report("jacobi", &jacobi);
  CHECK(fabs(gs.e1[N_STEPS]) <= E1_TOL, "Gauss-Seidel |e1(1 s)| = %g", fabs(gs.e1[N_STEPS]));
  CHECK(fabs(jacobi.e1[N_STEPS]) <= E1_TOL, "Jacobi |e1(1 s)| = %g", fabs(jacobi.e1[N_STEPS]));

  error_paths(&ctrl);

  library_close(plant.lib);
  library_close(ctrl.lib);
  printf("%s: %d check(s) failed\n", failures ? "FAIL" : "OK", failures);
  return failures ? 1 : 0;
}
