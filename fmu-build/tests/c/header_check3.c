/* One translation unit with the official FMI 3.0 declarations and ours: any prototype in
 * wingrock_fmi3.h that differs from fmi3Functions.h is a "conflicting types" error. */
#include "fmi3Functions.h"
#include "wingrock_fmi3.h"

/* The standard's function types accept a few of our entry points. */
static fmi3GetFloat64TYPE *const get_float64 = fmi3GetFloat64;
static fmi3DoStepTYPE *const do_step = fmi3DoStep;
static fmi3InstantiateCoSimulationTYPE *const instantiate = fmi3InstantiateCoSimulation;
static fmi3UpdateDiscreteStatesTYPE *const update_discrete_states = fmi3UpdateDiscreteStates;
static fmi3GetAdjointDerivativeTYPE *const get_adjoint_derivative = fmi3GetAdjointDerivative;

int wingrock_header_check3(void);
int wingrock_header_check3(void) {
  return get_float64 != 0 && do_step != 0 && instantiate != 0 && update_discrete_states != 0 &&
         get_adjoint_derivative != 0;
}
