/* Test-only stand-in for Windows' bcryptprimitives.dll, which Wine 8 does not ship.
 *
 * Rust's std (since 1.78) imports ProcessPrng from bcryptprimitives.dll for its random numbers
 * (HashMap seeds), so the win64 FMU DLLs need it at load time; Windows 10 and later have it. The
 * Wine test of tests/c/closed_loop.c compiles this file with x86_64-w64-mingw32-gcc and puts the
 * result next to the client's .exe (the application folder comes first in the DLL search order).
 * It is never shipped: the DLLs in the .fmu archives stay as built.
 *
 * BOOL WINAPI ProcessPrng(PBYTE pbData, SIZE_T cbData): fills the buffer with random bytes and
 * always returns TRUE (documented as never failing); here it asks BCryptGenRandom, which Wine
 * implements, in chunks of at most ULONG_MAX bytes. */
#define WIN32_LEAN_AND_MEAN
#include <windows.h>
#include <bcrypt.h>
#include <stdlib.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len);

BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
  while (len > 0) {
    ULONG chunk = len > (SIZE_T)0xFFFFFFFFu ? 0xFFFFFFFFu : (ULONG)len;
    if (!BCRYPT_SUCCESS(BCryptGenRandom(NULL, data, chunk, BCRYPT_USE_SYSTEM_PREFERRED_RNG)))
      abort(); /* like the real one, never report failure: there is no way to recover */
    data += chunk;
    len -= chunk;
  }
  return TRUE;
}
