#pragma once
// CVODE's reductions over the state (GMRES's Gram-Schmidt dot products, the weighted RMS norms
// of its error and convergence tests) replaced on a serial N_Vector by Eigen's vectorised ones.
// Debian's SUNDIALS adds each product to one running sum, a chain of dependent additions as long
// as the state, which was 10-15 % of a run on the paper's scene (docs/performance.md, session 9);
// Eigen keeps several partial sums in SIMD registers. Sums differ from SUNDIALS's by round-off.
// Every vector cloned from v (all of CVODE's and SPGMR's) inherits the operations.
#include <sundials/sundials_nvector.h>

namespace thicken {

void use_vectorised_reductions(N_Vector v);

}  // namespace thicken
