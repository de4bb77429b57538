/* One translation unit with the official FMI 2.0 declarations and ours: any prototype in
 * wingrock_fmi2.h that differs from fmi2Functions.h is a "conflicting types" error. */
#include "fmi2Functions.h"
#include "wingrock_fmi2.h"

/* The standard's function types accept a few of our entry points. */
static fmi2GetRealTYPE *const get_real = fmi2GetReal;
static fmi2DoStepTYPE *const do_step = fmi2DoStep;
static fmi2InstantiateTYPE *const instantiate = fmi2Instantiate;
static fmi2NewDiscreteStatesTYPE *const new_discrete_states = fmi2NewDiscreteStates;
static fmi2GetDerivativesTYPE *const get_derivatives = fmi2GetDerivatives;

int wingrock_header_check(void);
int wingrock_header_check(void) {
  return get_real != 0 && do_step != 0 && instantiate != 0 && new_discrete_states != 0 && get_derivatives != 0;
}
