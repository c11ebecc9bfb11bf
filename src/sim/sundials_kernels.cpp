// sundials_kernels.cpp - CVODE's vector, dense matrix and dense LU arithmetic, compiled
// with the project (see sundials_kernels.hpp for why). Every loop does the library's
// floating-point operations in the library's order, special cases included (a linear
// sum with equal coefficients scales the sum, as the library does), so that results
// are the same to the bit.
#include "sim/sundials_kernels.hpp"

#include "jibsim/ode/sample.hpp"

#include <cmath>
#include <utility>

#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace jibsim {

namespace {

// ---------------------------------------------------------------------------------------
// serial vectors: element-wise operations

sunrealtype* data(N_Vector v) { return NV_DATA_S(v); }
sunindextype length(N_Vector v) { return NV_LENGTH_S(v); }

// z_i = a x_i + b y_i for i < n, each entry read before it is written (z may be x or y)
void axpby(sunindextype n, sunrealtype a, const sunrealtype* xd, sunrealtype b, const sunrealtype* yd,
           sunrealtype* zd) {
  for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}

// z = a x + b y; the library scales the sum (or difference) when |a| = |b| != 1, which
// rounds differently from a x + b y
void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  const sunindextype n = length(x);
  const sunrealtype *xd = data(x), *yd = data(y);
  sunrealtype* zd = data(z);
  const bool unit = a == 1.0 || a == -1.0 || b == 1.0 || b == -1.0;
  if (!unit && a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (!unit && a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    axpby(n, a, xd, b, yd, zd);
  }
}

// Z_k = a_k x + Y_k for k < n, one vector after the other: what the library's generic
// N_VScaleAddMulti does without a fused operation (linear_sum with b = 1 each, whose
// unit case this is), in one call instead of n through the library's unoptimised dispatch
int scale_add_multi(int n, sunrealtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  for (int k = 0; k < n; ++k) axpby(length(x), a[k], data(x), 1.0, data(Y[k]), data(Z[k]));
  return 0;
}

void constant(sunrealtype c, N_Vector z) {
  sunrealtype* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = c;
}

void product(N_Vector x, N_Vector y, N_Vector z) {
  const sunrealtype *xd = data(x), *yd = data(y);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}

void divide(N_Vector x, N_Vector y, N_Vector z) {
  const sunrealtype *xd = data(x), *yd = data(y);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = xd[i] / yd[i];
}

void scale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunrealtype* xd = data(x);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = c * xd[i];
}

void absolute(N_Vector x, N_Vector z) {
  const sunrealtype* xd = data(x);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = std::abs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
  const sunrealtype* xd = data(x);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_constant(N_Vector x, sunrealtype b, N_Vector z) {
  const sunrealtype* xd = data(x);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = xd[i] + b;
}

// z_i = 1 where |x_i| >= c, else 0
void compare(sunrealtype c, N_Vector x, N_Vector z) {
  const sunrealtype* xd = data(x);
  sunrealtype* zd = data(z);
  for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
}

// ---------------------------------------------------------------------------------------
// serial vectors: norms, summed in index order

sunrealtype max_norm(N_Vector x) {
  const sunrealtype* xd = data(x);
  sunrealtype m = 0.0;
  for (sunindextype i = 0, n = length(x); i < n; ++i)
    if (std::abs(xd[i]) > m) m = std::abs(xd[i]);
  return m;
}

sunrealtype weighted_square_sum(N_Vector x, N_Vector w) {
  const sunrealtype *xd = data(x), *wd = data(w);
  sunrealtype sum = 0.0;
  for (sunindextype i = 0, n = length(x); i < n; ++i) {
    const sunrealtype p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

sunrealtype weighted_rms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(weighted_square_sum(x, w) / static_cast<sunrealtype>(length(x)));
}

// the slewing crane's norm: the sum over all its entries, over the planar model's
// `planar` (9, 18 or 19)
template <int planar>
sunrealtype weighted_rms_norm_per_planar_entry(N_Vector x, N_Vector w) {
  return std::sqrt(weighted_square_sum(x, w) / static_cast<sunrealtype>(planar));
}

// ---------------------------------------------------------------------------------------
// dense matrices (column-major, SM_COLS_D: one pointer per column)

int matrix_zero(SUNMatrix A) {
  sunrealtype* d = SM_DATA_D(A);
  for (sunindextype i = 0, n = SM_LDATA_D(A); i < n; ++i) d[i] = 0.0;
  return SUNMAT_SUCCESS;
}

// B = A, for matrices of the same shape
int matrix_copy(SUNMatrix A, SUNMatrix B) {
  if (SM_ROWS_D(A) != SM_ROWS_D(B) || SM_COLUMNS_D(A) != SM_COLUMNS_D(B)) return SUNMAT_ILL_INPUT;
  const sunrealtype* a = SM_DATA_D(A);
  sunrealtype* b = SM_DATA_D(B);
  for (sunindextype i = 0, n = SM_LDATA_D(A); i < n; ++i) b[i] = a[i];
  return SUNMAT_SUCCESS;
}

// A = c A + I
int matrix_scale_add_identity(sunrealtype c, SUNMatrix A) {
  const sunindextype rows = SM_ROWS_D(A), columns = SM_COLUMNS_D(A);
  for (sunindextype j = 0; j < columns; ++j) {
    sunrealtype* col = SM_COLUMN_D(A, j);
    for (sunindextype i = 0; i < rows; ++i) col[i] *= c;
    if (j < rows) col[j] += 1.0;
  }
  return SUNMAT_SUCCESS;
}

// ---------------------------------------------------------------------------------------
// the dense linear solver: the solver's pivots and last flag kept where SUNLinSol_Dense
// keeps them (its content), so that its other operations and its destructor still apply

SUNLinearSolverContent_Dense content(SUNLinearSolver S) {
  return static_cast<SUNLinearSolverContent_Dense>(S->content);
}

int solver_setup(SUNLinearSolver S, SUNMatrix A) {
  if (!A || SM_ROWS_D(A) != SM_COLUMNS_D(A)) {
    content(S)->last_flag = SUNLS_ILL_INPUT;
    return SUNLS_ILL_INPUT;
  }
  content(S)->last_flag = lu_factor(SM_COLS_D(A), SM_ROWS_D(A), content(S)->pivots);
  return content(S)->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

int solver_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype) {
  if (!A || !x || !b) {
    content(S)->last_flag = SUNLS_MEM_NULL;
    return SUNLS_MEM_NULL;
  }
  N_VScale(1.0, b, x);
  lu_solve(SM_COLS_D(A), SM_ROWS_D(A), content(S)->pivots, N_VGetArrayPointer(x));
  content(S)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

}  // namespace

sunindextype lu_factor(sunrealtype** cols, sunindextype n, sunindextype* pivots) {
  for (sunindextype k = 0; k < n; ++k) {
    sunrealtype* col_k = cols[k];
    // the pivot: the first row of largest magnitude at or below the diagonal
    sunindextype l = k;
    for (sunindextype i = k + 1; i < n; ++i)
      if (std::abs(col_k[i]) > std::abs(col_k[l])) l = i;
    pivots[k] = l;
    if (col_k[l] == 0.0) return k + 1;
    // rows k and l exchanged in every column
    if (l != k)
      for (sunindextype j = 0; j < n; ++j) std::swap(cols[j][l], cols[j][k]);
    // the multipliers below the diagonal, then the update of the columns to the right
    const sunrealtype mult = 1.0 / col_k[k];
    for (sunindextype i = k + 1; i < n; ++i) col_k[i] *= mult;
    for (sunindextype j = k + 1; j < n; ++j) {
      sunrealtype* col_j = cols[j];
      const sunrealtype a_kj = col_j[k];
      if (a_kj == 0.0) continue;
      for (sunindextype i = k + 1; i < n; ++i) col_j[i] -= a_kj * col_k[i];
    }
  }
  return 0;
}

void lu_solve(sunrealtype** cols, sunindextype n, const sunindextype* pivots, sunrealtype* b) {
  // the rows of b in the pivots' order
  for (sunindextype k = 0; k < n; ++k)
    if (pivots[k] != k) std::swap(b[k], b[pivots[k]]);
  // L y = b (unit diagonal), forwards
  for (sunindextype k = 0; k + 1 < n; ++k) {
    const sunrealtype* col_k = cols[k];
    const sunrealtype bk = b[k];
    for (sunindextype i = k + 1; i < n; ++i) b[i] -= col_k[i] * bk;
  }
  // U x = y, backwards
  for (sunindextype k = n - 1; k > 0; --k) {
    const sunrealtype* col_k = cols[k];
    b[k] /= col_k[k];
    const sunrealtype bk = b[k];
    for (sunindextype i = 0; i < k; ++i) b[i] -= col_k[i] * bk;
  }
  if (n > 0) b[0] /= cols[0][0];
}

void use_compiled_vector_ops(N_Vector v) {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linear_sum;
  o->nvscaleaddmulti = scale_add_multi;
  o->nvconst = constant;
  o->nvprod = product;
  o->nvdiv = divide;
  o->nvscale = scale;
  o->nvabs = absolute;
  o->nvinv = inverse;
  o->nvaddconst = add_constant;
  o->nvcompare = compare;
  o->nvmaxnorm = max_norm;
  o->nvwrmsnorm = weighted_rms_norm;
  o->nvwsqrsumlocal = weighted_square_sum;
}

void use_norm_per_planar_entry(N_Vector v) { v->ops->nvwrmsnorm = weighted_rms_norm_per_planar_entry<kStateSize>; }

void use_norm_per_compressible_entry(N_Vector v) {
  v->ops->nvwrmsnorm = weighted_rms_norm_per_planar_entry<kCompressibleStateSize>;
}

void use_norm_per_load_sensing_entry(N_Vector v) {
  v->ops->nvwrmsnorm = weighted_rms_norm_per_planar_entry<kLoadSensingStateSize>;
}

void use_compiled_dense_matrix_ops(SUNMatrix A) {
  A->ops->zero = matrix_zero;
  A->ops->copy = matrix_copy;
  A->ops->scaleaddi = matrix_scale_add_identity;
}

void use_compiled_dense_solver(SUNLinearSolver S) {
  S->ops->setup = solver_setup;
  S->ops->solve = solver_solve;
}

}  // namespace jibsim
