/* What the C masters in tests/c share: the platform's shared-library loader behind one small
 * interface (dlopen/dlsym on POSIX, LoadLibrary/GetProcAddress on Windows), an Fmu struct of the
 * typed entry points a program lists, the CHECK macro and its failure count, and a variadic
 * logger. Official FMI 2.0 headers only; builds natively and with x86_64-w64-mingw32-gcc.
 *
 * Include it first (it sets _POSIX_C_SOURCE before any system header), after defining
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

#ifdef _WIN32
#define WIN32_LEAN_AND_MEAN
#include <windows.h>
#else
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#endif

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

/* Symbols are copied into the typed function-pointer slots with memcpy: no object-to-function
 * pointer cast. */
#ifdef _WIN32
typedef HMODULE Library;

static inline Library library_open(const char *path) { return LoadLibraryA(path); }

static inline void library_close(Library lib) { FreeLibrary(lib); }

static inline const char *library_error(void) {
  static char text[64];
  snprintf(text, sizeof text, "Windows error %lu", (unsigned long)GetLastError());
  return text;
}

static inline int library_symbol(Library lib, const char *name, void *slot, size_t size) {
  FARPROC sym = GetProcAddress(lib, name);
  if (!sym || size != sizeof sym) return 0;
  memcpy(slot, &sym, size);
  return 1;
}
#else
typedef void *Library;

static inline Library library_open(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }

static inline void library_close(Library lib) { dlclose(lib); }

static inline const char *library_error(void) {
  const char *e = dlerror();
  return e ? e : "unknown error";
}

static inline int library_symbol(Library lib, const char *name, void *slot, size_t size) {
  void *sym = dlsym(lib, name);
  if (!sym || size != sizeof sym) return 0;
  memcpy(slot, &sym, size);
  return 1;
}
#endif

static int failures = 0;

#define CHECK(cond, ...)                                             \
  do {                                                               \
    if (!(cond)) {                                                   \
      fprintf(stderr, "CHECK FAILED (%s:%d): ", __FILE__, __LINE__); \
      fprintf(stderr, __VA_ARGS__);                                  \
      fputc('\n', stderr);                                           \
      failures++;                                                    \
    }                                                                \
  } while (0)

/* What the logger saw for one instance (its componentEnvironment). */
typedef struct {
  int messages, warnings, errors;
  char last[512];
} LogState;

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

static inline int load_symbol(Library lib, const char *name, void *slot, size_t size) {
  if (!library_symbol(lib, name, slot, size)) {
    fprintf(stderr, "missing symbol %s: %s\n", name, library_error());
    return 0;
  }
  return 1;
}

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
