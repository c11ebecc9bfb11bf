// sundials_kernels.hpp (internal) - the arithmetic CVODE spends its own time in (the
// serial vectors' element-wise operations and norms, the dense matrix's copy, zero and
// c A + I, the dense LU factorisation and solve), compiled with the project and put in
// the place of the library's through the objects' operation tables.
//
// Why: the SUNDIALS libraries Debian installs are built without optimisation (their
// loops keep every variable on the stack), and these few loops are a large part of a
// run's instructions (docs/PERFORMANCE.md, "The targets").
// Each operation does the same floating-point operations in the same order as the
// library's serial/dense one, so a run gives the same numbers to the bit
// (tests/test_sundials_kernels.cpp compares them with the library's own functions).
//
// Thread safety: the functions change only the tables of the objects passed in.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

namespace jibsim {

/// Puts the compiled element-wise operations and norms in `v`'s table (a serial
/// N_Vector); vectors cloned from `v` afterwards (CVODE's own, cloned at CVodeInit and
/// CVodeQuadInit) inherit them.
void use_compiled_vector_ops(N_Vector v);

/// The slewing crane's state vector `v` (kSlewingStateSize entries, after
/// use_compiled_vector_ops): its WRMS norm divides the weighted square sum by the planar
/// model's kStateSize entries instead of its length. The same as tolerances scaled by
/// sqrt(9/13), without their rounding: the tolerances mean for the planar entries what
/// they mean in the planar run (docs/MODEL.md §26).
void use_norm_per_planar_entry(N_Vector v);

/// The same for the slewing crane on the compressible model (kSlewingCompressibleStateSize
/// entries): the weighted square sum over the planar compressible model's
/// kCompressibleStateSize entries.
void use_norm_per_compressible_entry(N_Vector v);

/// The same for the slewing crane on the load-sensing supply (kSlewingLoadSensingStateSize
/// entries): over the planar load-sensing model's kLoadSensingStateSize entries.
void use_norm_per_load_sensing_entry(N_Vector v);

/// Puts the compiled zero, copy and c A + I in the table of `A` (a dense SUNMatrix).
void use_compiled_dense_matrix_ops(SUNMatrix A);

/// Puts the compiled LU factorisation (partial pivoting) and solve in the table of `S`
/// (a SUNLinSol_Dense solver).
void use_compiled_dense_solver(SUNLinearSolver S);

/// The LU factorisation with partial pivoting of the n x n column-major matrix whose
/// columns are `cols`, in place, the pivot rows in `pivots`: 0, or k + 1 when the k-th
/// pivot is zero (as SUNDlsMat_denseGETRF).
sunindextype lu_factor(sunrealtype** cols, sunindextype n, sunindextype* pivots);

/// Solves A x = b with the factors of `lu_factor`, b overwritten by x (as
/// SUNDlsMat_denseGETRS).
void lu_solve(sunrealtype** cols, sunindextype n, const sunindextype* pivots, sunrealtype* b);

}  // namespace jibsim
