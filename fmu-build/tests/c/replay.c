/* Replays one FMI-LS-REF reference case of an FMI 2.0 Co-Simulation FMU in fmusim's convention:
 * at each communication point t_k record the outputs, then set the inputs of t_k (the stimuli
 * interpolated linearly at t_k, clamped to the ends), then step to t_k+1. Official FMI 2.0
 * headers only.
 *
 * usage: replay LIB GUID RESOURCES STOP STEP IN_CSV|- ARG...
 *   ARG: in:VR (the value reference of the stimuli's next column), out:VR (an output to record),
 *        set:VR=VALUE (a Real start value, set before initialization).
 * Prints "time,<out>..." rows (%.17g), one per communication point; exit 0 when every call
 * returned fmi2OK. */

#define FMU_FUNCTIONS(X)                                                                  \
  X(Instantiate) X(FreeInstance) X(SetupExperiment) X(EnterInitializationMode)           \
  X(ExitInitializationMode) X(Terminate) X(GetReal) X(SetReal) X(DoStep)
#include "fmi2_loader.h"

#define MAX_VARS 16
#define MAX_ROWS 200000

/* A stimulus table: `rows` rows of time then `cols` values. */
typedef struct {
  int rows, cols;
  double *data;
} Table;

/* The command line's value references and start values. */
typedef struct {
  fmi2ValueReference in[MAX_VARS], out[MAX_VARS], set[MAX_VARS];
  fmi2Real set_values[MAX_VARS];
  size_t n_in, n_out, n_set;
} Vars;

/* Reads a Cross-Check CSV (a header line, then numbers) into `t`; 0 on failure. */
static int read_csv(const char *path, Table *t) {
  char line[4096];
  FILE *f = fopen(path, "r");
  t->rows = 0;
  t->cols = -1;
  t->data = malloc(sizeof(double) * MAX_ROWS * (MAX_VARS + 1));
  if (!f || !t->data || !fgets(line, sizeof line, f)) return 0;
  while (fgets(line, sizeof line, f) && t->rows < MAX_ROWS) {
    char *p = line, *end;
    int c = 0;
    for (;; c++) {
      double v = strtod(p, &end);
      if (end == p) break;
      t->data[t->rows * (MAX_VARS + 1) + c] = v;
      p = *end == ',' ? end + 1 : end;
    }
    if (t->cols >= 0 && c != t->cols + 1) return 0;
    t->cols = c - 1;
    t->rows++;
  }
  fclose(f);
  return t->rows > 0 && t->cols <= MAX_VARS;
}

/* Column `c` of `t` interpolated linearly at `time`, clamped to the ends. */
static double at(const Table *t, int c, double time) {
  const int w = MAX_VARS + 1;
  int i = 0;
  while (i < t->rows && t->data[i * w] <= time) i++;
  if (i == 0) return t->data[c + 1];
  if (i == t->rows) return t->data[(i - 1) * w + c + 1];
  {
    const double *a = &t->data[(i - 1) * w], *b = &t->data[i * w];
    return a[c + 1] + (b[c + 1] - a[c + 1]) * (time - a[0]) / (b[0] - a[0]);
  }
}

/* Parses the ARG list into `v`; 0 on a malformed argument. */
static int parse_vars(int argc, char **argv, Vars *v) {
  int i;
  memset(v, 0, sizeof *v);
  for (i = 0; i < argc; i++) {
    unsigned vr;
    double value;
    if (v->n_in < MAX_VARS && sscanf(argv[i], "in:%u", &vr) == 1) v->in[v->n_in++] = vr;
    else if (v->n_out < MAX_VARS && sscanf(argv[i], "out:%u", &vr) == 1) v->out[v->n_out++] = vr;
    else if (v->n_set < MAX_VARS && sscanf(argv[i], "set:%u=%lf", &vr, &value) == 2) {
      v->set[v->n_set] = vr;
      v->set_values[v->n_set++] = value;
    } else return 0;
  }
  return 1;
}

/* Prints one row: `t`, then the outputs. */
static void print_row(double t, const fmi2Real *y, size_t n) {
  size_t j;
  printf("%.17g", t);
  for (j = 0; j < n; j++) printf(",%.17g", y[j]);
  printf("\n");
}

/* The loop: record, set the inputs of t_k, step; 1 when every call returned fmi2OK. */
static int run(const Fmu *f, fmi2Component c, const Vars *v, const Table *in, double stop, double step) {
  const long n = (long)(stop / step + 0.5);
  fmi2Real y[MAX_VARS], u[MAX_VARS], t = 0.0;
  long k;
  size_t j;
  for (k = 0; k <= n; k++) {
    if (f->GetReal(c, v->out, v->n_out, y) != fmi2OK) return 0;
    print_row(t, y, v->n_out);
    if (k == n) break;
    for (j = 0; j < v->n_in; j++) u[j] = at(in, (int)j, t);
    if (v->n_in && f->SetReal(c, v->in, v->n_in, u) != fmi2OK) return 0;
    if (f->DoStep(c, t, step, fmi2True) != fmi2OK) return 0;
    t += step;
  }
  return 1;
}

int main(int argc, char **argv) {
  LogState log = {0};
  const fmi2CallbackFunctions cb = {logger, calloc, free, NULL, &log};
  Fmu fmu;
  Vars v;
  Table in = {0, 0, NULL};
  fmi2Component c;
  int ok;
  if (argc < 7 || !parse_vars(argc - 7, argv + 7, &v)) {
    fprintf(stderr, "usage: replay LIB GUID RESOURCES STOP STEP IN_CSV|- [in:VR] [out:VR] [set:VR=VALUE]...\n");
    return 2;
  }
  if (strcmp(argv[6], "-") != 0 && (!read_csv(argv[6], &in) || in.cols != (int)v.n_in)) {
    fprintf(stderr, "cannot read %s with %u input column(s)\n", argv[6], (unsigned)v.n_in);
    return 2;
  }
  if (!load_fmu(&fmu, argv[1], argv[2], argv[3])) return 1;
  c = fmu.Instantiate("replay", fmi2CoSimulation, fmu.guid, fmu.resources, &cb, fmi2False, fmi2False);
  if (!c) return 1;
  ok = fmu.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK;
  ok = ok && (!v.n_set || fmu.SetReal(c, v.set, v.n_set, v.set_values) == fmi2OK);
  ok = ok && fmu.EnterInitializationMode(c) == fmi2OK && fmu.ExitInitializationMode(c) == fmi2OK;
  ok = ok && run(&fmu, c, &v, &in, strtod(argv[4], NULL), strtod(argv[5], NULL));
  ok = ok && fmu.Terminate(c) == fmi2OK;
  CHECK(ok, "a call did not return fmi2OK (last message: %s)", log.last);
  fmu.FreeInstance(c);
  free(in.data);
  return failures ? 1 : 0;
}
