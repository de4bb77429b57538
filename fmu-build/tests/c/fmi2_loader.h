/* What the FMI 2.0 C masters in tests/c share: the loader of loader.h, an Fmu struct of the
 * typed entry points a program lists and a variadic logger. Official FMI 2.0 headers only; builds
 * natively, with zig for aarch64 and with x86_64-w64-mingw32-gcc.
 *
 * Include it first (loader.h sets _POSIX_C_SOURCE before any system header), after defining
 * FMU_FUNCTIONS(X) as the list X(Instantiate) X(DoStep) ... of the fmi2<name> functions the
 * program calls: they become the fields `fmi2<name>TYPE *<name>` of Fmu, and load_fmu resolves
 * every one of them.
 *
 * The functions are static inline so that a program that does not use one of them (its own
 * logger, say) compiles without an unused-function warning under -Werror. */
#ifndef WINGROCK_FMI2_LOADER_H
#define WINGROCK_FMI2_LOADER_H

#ifndef FMU_FUNCTIONS
#error "define FMU_FUNCTIONS(X) before including fmi2_loader.h"
#endif

#include "loader.h"

#include "fmi2Functions.h"

/* A genuinely variadic logger: the message is a printf format with its arguments. */
static inline void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                          fmi2String category, fmi2String message, ...) {
  LogState *log = (LogState *)env;
  va_list args;
  va_start(args, message);
  vsnprintf(log->last, sizeof log->last, message, args);
  va_end(args);
  log->messages++;
  if (status == fmi2Warning) log->warnings++;
  if (status == fmi2Error || status == fmi2Fatal) log->errors++;
  fprintf(stderr, "  [%s|%s|status %d] %s\n", instance ? instance : "?", category ? category : "?",
          (int)status, log->last);
}

/* The entry points the program uses (FMU_FUNCTIONS), typed with the standard's fmi2...TYPE. */
#define FMU_FIELD(name) fmi2##name##TYPE *name;
typedef struct {
  Library lib;
  const char *guid;
  const char *resources;
  FMU_FUNCTIONS(FMU_FIELD)
} Fmu;
#undef FMU_FIELD

/* Loads the library at `path` and every FMU_FUNCTIONS entry point; 0 (with a message) on failure. */
static inline int load_fmu(Fmu *f, const char *path, const char *guid, const char *resources) {
  int ok = 1;
  memset(f, 0, sizeof *f);
  f->guid = guid;
  f->resources = resources;
  f->lib = library_open(path);
  if (!f->lib) {
    fprintf(stderr, "cannot load %s: %s\n", path, library_error());
    return 0;
  }
#define FMU_LOAD(name) ok &= load_symbol(f->lib, "fmi2" #name, &f->name, sizeof f->name);
  FMU_FUNCTIONS(FMU_LOAD)
#undef FMU_LOAD
  return ok;
}

#endif /* WINGROCK_FMI2_LOADER_H */
