// test_sundials_kernels.cpp - the compiled vector, dense matrix and LU operations
// (src/sim/sundials_kernels.hpp) give the same numbers to the bit as the SUNDIALS library's
// own serial and dense functions, on random data and on the coefficient cases the
// library treats apart (1, -1, a = b, a = -b).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <iterator>
#include <random>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_dense.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "sim/sundials_kernels.hpp"

namespace jibsim {
namespace {

// the vector sizes of the paper's model, its energy account and the compressible model
constexpr int kSizes[] = {9, 15, 18};

struct Sundials {
  SUNContext ctx = nullptr;
  Sundials() { SUNContext_Create(nullptr, &ctx); }
  ~Sundials() { SUNContext_Free(&ctx); }
};

// a serial vector with random entries of both signs and several magnitudes
N_Vector random_vector(SUNContext ctx, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-8, 8);
  N_Vector v = N_VNew_Serial(n, ctx);
  for (int i = 0; i < n; ++i) NV_Ith_S(v, i) = std::ldexp(u(rng), e(rng));
  return v;
}

bool same_bits(N_Vector a, N_Vector b) {
  return NV_LENGTH_S(a) == NV_LENGTH_S(b) &&
         std::memcmp(NV_DATA_S(a), NV_DATA_S(b), sizeof(double) * NV_LENGTH_S(a)) == 0;
}

TEST(SundialsKernels, VectorOperationsEqualTheLibrarysToTheBit) {
  Sundials s;
  std::mt19937 rng(7);
  const double coefficients[] = {1.0, -1.0, 0.5, -0.5, 0.0, 3.25e-3, -7.0, 1.0 / 3.0};
  for (const int n : kSizes) {
    N_Vector x = random_vector(s.ctx, n, rng), y = random_vector(s.ctx, n, rng);
    N_Vector w = random_vector(s.ctx, n, rng);
    N_Vector lib = N_VClone(x), own = N_VClone(x);
    use_compiled_vector_ops(own);
    ASSERT_NE(own->ops->nvlinearsum, lib->ops->nvlinearsum);
    for (const double a : coefficients)
      for (const double b : coefficients) {
        N_VLinearSum_Serial(a, x, b, y, lib);
        own->ops->nvlinearsum(a, x, b, y, own);
        EXPECT_TRUE(same_bits(lib, own)) << "linear sum a = " << a << ", b = " << b << ", n = " << n;
        // in place, as CVODE calls it: z = y and z = x
        N_Vector yl = N_VClone(y), yo = N_VClone(y);
        N_VScale_Serial(1.0, y, yl), N_VScale_Serial(1.0, y, yo);
        N_VLinearSum_Serial(a, x, b, yl, yl);
        own->ops->nvlinearsum(a, x, b, yo, yo);
        EXPECT_TRUE(same_bits(yl, yo)) << "in place, a = " << a << ", b = " << b;
        N_VDestroy(yl), N_VDestroy(yo);
      }
    {
      // Z_k = a_k x + Y_k: the library's generic operation without a fused one (its
      // serial vectors have none by default) against the compiled fused one, also in
      // place (Z = Y)
      ASSERT_EQ(lib->ops->nvscaleaddmulti, nullptr);
      ASSERT_NE(own->ops->nvscaleaddmulti, nullptr);
      constexpr int kVectors = 8;
      double a[kVectors];
      std::copy(std::begin(coefficients), std::end(coefficients), a);
      N_Vector Y[kVectors], Zl[kVectors], Zo[kVectors];
      for (int k = 0; k < kVectors; ++k) {
        Y[k] = random_vector(s.ctx, n, rng);
        Zl[k] = N_VClone(lib);
        Zo[k] = N_VClone(own);
      }
      N_Vector xo = N_VClone(own);
      N_VScale_Serial(1.0, x, xo);
      EXPECT_EQ(N_VScaleAddMulti(kVectors, a, x, Y, Zl), 0);
      EXPECT_EQ(N_VScaleAddMulti(kVectors, a, xo, Y, Zo), 0);
      for (int k = 0; k < kVectors; ++k) {
        EXPECT_TRUE(same_bits(Zl[k], Zo[k])) << "scale-add " << k << ", n = " << n;
        N_VScaleAddMulti_Serial(1, &a[k], x, &Y[k], &Zl[k]);  // the library's fused one
        EXPECT_TRUE(same_bits(Zl[k], Zo[k])) << "fused scale-add " << k;
      }
      // in place: Y_k overwritten
      N_Vector Yo[kVectors];
      for (int k = 0; k < kVectors; ++k) {
        Yo[k] = N_VClone(own);
        N_VScale_Serial(1.0, Y[k], Yo[k]);
      }
      N_VScaleAddMulti(kVectors, a, x, Y, Y);
      N_VScaleAddMulti(kVectors, a, xo, Yo, Yo);
      for (int k = 0; k < kVectors; ++k) EXPECT_TRUE(same_bits(Y[k], Yo[k])) << "in place " << k;
      for (int k = 0; k < kVectors; ++k) N_VDestroy(Y[k]), N_VDestroy(Yo[k]), N_VDestroy(Zl[k]), N_VDestroy(Zo[k]);
      N_VDestroy(xo);
    }
    for (const double c : coefficients) {
      N_VScale_Serial(c, x, lib), own->ops->nvscale(c, x, own);
      EXPECT_TRUE(same_bits(lib, own)) << "scale " << c;
      N_VAddConst_Serial(x, c, lib), own->ops->nvaddconst(x, c, own);
      EXPECT_TRUE(same_bits(lib, own)) << "add constant " << c;
      N_VConst_Serial(c, lib), own->ops->nvconst(c, own);
      EXPECT_TRUE(same_bits(lib, own)) << "constant " << c;
      N_VCompare_Serial(std::abs(c), x, lib), own->ops->nvcompare(std::abs(c), x, own);
      EXPECT_TRUE(same_bits(lib, own)) << "compare " << c;
    }
    N_VProd_Serial(x, y, lib), own->ops->nvprod(x, y, own);
    EXPECT_TRUE(same_bits(lib, own)) << "product";
    N_VDiv_Serial(x, y, lib), own->ops->nvdiv(x, y, own);
    EXPECT_TRUE(same_bits(lib, own)) << "quotient";
    N_VAbs_Serial(x, lib), own->ops->nvabs(x, own);
    EXPECT_TRUE(same_bits(lib, own)) << "absolute value";
    N_VInv_Serial(x, lib), own->ops->nvinv(x, own);
    EXPECT_TRUE(same_bits(lib, own)) << "inverse";
    EXPECT_EQ(N_VMaxNorm_Serial(x), own->ops->nvmaxnorm(x));
    EXPECT_EQ(N_VWrmsNorm_Serial(x, w), own->ops->nvwrmsnorm(x, w));
    EXPECT_EQ(N_VWSqrSumLocal_Serial(x, w), own->ops->nvwsqrsumlocal(x, w));
    // a clone inherits the table
    N_Vector clone = N_VClone(own);
    EXPECT_EQ(clone->ops->nvlinearsum, own->ops->nvlinearsum);
    for (N_Vector v : {x, y, w, lib, own, clone}) N_VDestroy(v);
  }
}

// a random n x n dense matrix, well conditioned or not
SUNMatrix random_matrix(SUNContext ctx, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-10, 10);
  SUNMatrix A = SUNDenseMatrix(n, n, ctx);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) SM_ELEMENT_D(A, i, j) = std::ldexp(u(rng), e(rng));
  return A;
}

bool same_bits(SUNMatrix A, SUNMatrix B) {
  return SM_LDATA_D(A) == SM_LDATA_D(B) &&
         std::memcmp(SM_DATA_D(A), SM_DATA_D(B), sizeof(double) * SM_LDATA_D(A)) == 0;
}

TEST(SundialsKernels, DenseMatrixOperationsEqualTheLibrarysToTheBit) {
  Sundials s;
  std::mt19937 rng(11);
  for (const int n : kSizes) {
    SUNMatrix A = random_matrix(s.ctx, n, rng);
    SUNMatrix lib = SUNMatClone(A), own = SUNMatClone(A);
    use_compiled_dense_matrix_ops(own);
    SUNMatCopy_Dense(A, lib), own->ops->copy(A, own);
    EXPECT_TRUE(same_bits(lib, own)) << "copy, n = " << n;
    SUNMatScaleAddI_Dense(-0.37, lib), own->ops->scaleaddi(-0.37, own);
    EXPECT_TRUE(same_bits(lib, own)) << "c A + I, n = " << n;
    SUNMatZero_Dense(lib), own->ops->zero(own);
    EXPECT_TRUE(same_bits(lib, own)) << "zero, n = " << n;
    for (SUNMatrix M : {A, lib, own}) SUNMatDestroy(M);
  }
}

TEST(SundialsKernels, LuFactorAndSolveEqualTheLibrarysToTheBit) {
  Sundials s;
  std::mt19937 rng(13);
  for (const int n : kSizes)
    for (int trial = 0; trial < 20; ++trial) {
      SUNMatrix lib = random_matrix(s.ctx, n, rng);
      // a few exact zeros, which the elimination skips
      SM_ELEMENT_D(lib, n - 1, 0) = 0.0;
      SM_ELEMENT_D(lib, 0, n - 1) = 0.0;
      SUNMatrix own = SUNMatClone(lib);
      SUNMatCopy_Dense(lib, own);
      std::vector<sunindextype> p_lib(n), p_own(n);
      const sunindextype f_lib = SUNDlsMat_denseGETRF(SM_COLS_D(lib), n, n, p_lib.data());
      const sunindextype f_own = lu_factor(SM_COLS_D(own), n, p_own.data());
      ASSERT_EQ(f_lib, f_own);
      EXPECT_EQ(p_lib, p_own);
      EXPECT_TRUE(same_bits(lib, own)) << "factors, n = " << n;
      N_Vector b = random_vector(s.ctx, n, rng), c = N_VClone(b);
      N_VScale_Serial(1.0, b, c);
      SUNDlsMat_denseGETRS(SM_COLS_D(lib), n, p_lib.data(), NV_DATA_S(b));
      lu_solve(SM_COLS_D(own), n, p_own.data(), NV_DATA_S(c));
      EXPECT_TRUE(same_bits(b, c)) << "solution, n = " << n;
      N_VDestroy(b), N_VDestroy(c);
      SUNMatDestroy(lib), SUNMatDestroy(own);
    }
  // a singular matrix: the flag names the zero pivot
  SUNMatrix Z = SUNDenseMatrix(3, 3, s.ctx);
  SUNMatZero_Dense(Z);
  SM_ELEMENT_D(Z, 0, 0) = 1.0;
  sunindextype p[3];
  EXPECT_EQ(lu_factor(SM_COLS_D(Z), 3, p), 2);
  SUNMatDestroy(Z);
}

// the solver with the compiled setup and solve solves a system (and keeps its flag)
TEST(SundialsKernels, DenseSolverSolvesThroughItsTable) {
  Sundials s;
  std::mt19937 rng(17);
  constexpr int n = 9;
  SUNMatrix A = random_matrix(s.ctx, n, rng), A0 = SUNMatClone(A);
  SUNMatCopy_Dense(A, A0);
  N_Vector x_true = random_vector(s.ctx, n, rng), b = N_VClone(x_true), x = N_VClone(x_true);
  SUNMatMatvec_Dense(A, x_true, b);
  SUNLinearSolver S = SUNLinSol_Dense(x, A, s.ctx);
  use_compiled_dense_solver(S);
  ASSERT_EQ(SUNLinSolSetup(S, A), SUNLS_SUCCESS);
  ASSERT_EQ(SUNLinSolSolve(S, A, x, b, 0.0), SUNLS_SUCCESS);
  // residual of the solution against the unfactored matrix, relative to |b|: a
  // backward-stable LU leaves rounding times the condition number, far below this
  constexpr double kTol = 1e-8;
  N_Vector r = N_VClone(b);
  SUNMatMatvec_Dense(A0, x, r);
  N_VLinearSum_Serial(1.0, r, -1.0, b, r);
  EXPECT_LT(N_VMaxNorm_Serial(r), kTol * N_VMaxNorm_Serial(b));
  SUNLinSolFree(S);
  for (N_Vector v : {x_true, b, x, r}) N_VDestroy(v);
  SUNMatDestroy(A), SUNMatDestroy(A0);
}

}  // namespace
}  // namespace jibsim
