/* The platform part of the C masters in tests/c, for FMI 2.0 (fmi2_loader.h) and FMI 3.0
 * (closed_loop3.c) alike: the shared-library loader behind one small interface (dlopen/dlsym on
 * POSIX, LoadLibrary/GetProcAddress on Windows), the CHECK macro and its failure count, and what
 * a logger saw. Include it first: it sets _POSIX_C_SOURCE before any system header.
 *
 * The functions are static inline so that a program that does not use one of them compiles
 * without an unused-function warning under -Werror. */
#ifndef WINGROCK_LOADER_H
#define WINGROCK_LOADER_H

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

static inline int load_symbol(Library lib, const char *name, void *slot, size_t size) {
  if (!library_symbol(lib, name, slot, size)) {
    fprintf(stderr, "missing symbol %s: %s\n", name, library_error());
    return 0;
  }
  return 1;
}

#endif /* WINGROCK_LOADER_H */
