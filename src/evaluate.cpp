// evaluate.cpp - the right-hand side of the crane's equations of motion.
#include "evaluate.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "jibsim/hydraulics.hpp"

namespace jibsim {

Mat4 relative_to_absolute() {
  Mat4 T = Mat4::Identity();
  T(kBeta, 0) = 1.0;  // beta = alpha + gamma
  return T;
}

namespace {

// the mass matrix in z with the held coordinates replaced by identity rows and
// columns, so that one fixed-size factorisation serves every valve pattern
Mat4 masked(const Mat4& Mz, const std::array<bool, 3>& open) {
  Mat4 A = Mz;
  for (int k = 0; k < 3; ++k) {
    if (open[k]) continue;
    A.row(k).setZero();
    A.col(k).setZero();
    A(k, k) = 1.0;
  }
  return A;
}

}  // namespace

void evaluate(const Scenario& s, const std::array<bool, 3>& open, double t, const double* y,
              Evaluation& e) {
  const Crane& c = s.crane;
  e.q = Vec4(y[0], y[1], y[2], y[3]);
  e.q_dot = Vec4(y[4], y[5], y[6], y[7]);
  mechanics_terms(c, e.q, e.q_dot, e.terms);

  // cylinder lengths and lever arms: U1(alpha), U2(gamma), U3 = u3
  const double gamma = e.q[kBeta] - e.q[kAlpha];
  const double gamma_dot = e.q_dot[kBeta] - e.q_dot[kAlpha];
  e.k1 = cylinder1_kinematics(c.linkage, e.q[kAlpha]);
  e.k2 = cylinder2_kinematics(c.linkage, gamma);
  e.lever = {e.k1.dU1_dalpha, e.k2.dU2_dgamma, 1.0};
  e.u = {e.k1.U1, e.k2.U2, e.q[kU3]};
  const double z_dot[3] = {e.q_dot[kAlpha], gamma_dot, e.q_dot[kU3]};

  // forces of the open cylinders, (23), as generalized forces in z by virtual work
  Vec4 Qz = Vec4::Zero();
  for (int i = 0; i < 3; ++i) {
    e.u_dot[i] = e.lever[i] * z_dot[i];
    e.opening[i] = c.cylinders[i].spool.opening(t);
    if (open[i]) {
      const CylinderForce f = open_cylinder_force(c.cylinders[i], c.hydraulics, e.opening[i], e.u_dot[i]);
      e.force[i] = f.force;
      e.dforce_dspeed[i] = f.dforce_dspeed;
      e.flow[i] = f.flow;
      Qz[i] = f.force * e.lever[i];
    } else {
      e.force[i] = 0.0;
      e.dforce_dspeed[i] = 0.0;
      e.flow[i] = 0.0;
    }
  }

  // (4) in z: T^T M T z_ddot = T^T (Q - h - G) + multipliers on the held coordinates
  const Mat4 T = relative_to_absolute();
  const Mat4 Mz = T.transpose() * e.terms.M * T;
  Vec4 rhs = Qz - T.transpose() * (e.terms.h + e.terms.G);
  Vec4 rhs_free = rhs;
  for (int k = 0; k < 3; ++k)
    if (!open[k]) rhs_free[k] = 0.0;
  const Vec4 z_ddot = masked(Mz, open).ldlt().solve(rhs_free);
  e.q_ddot = T * z_ddot;

  // holding forces from the multipliers: lambda_k = (Mz z_ddot - rhs)_k = F_k dU_k/dz_k
  const Vec4 residual = Mz * z_ddot - rhs;
  e.power = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (!open[k]) e.force[k] = residual[k] / e.lever[k];
    e.power += e.force[k] * e.u_dot[k];
  }
}

Vec4 lock_velocities(const Scenario& s, const std::array<bool, 3>& open, const Vec4& q,
                     const Vec4& q_dot) {
  MechanicsTerms t;
  mechanics_terms(s.crane, q, q_dot, t);
  const Mat4 T = relative_to_absolute();
  const Mat4 Mz = T.transpose() * t.M * T;
  const Vec4 z_dot = T.inverse() * q_dot;
  // momentum of the free coordinates is kept; the held ones stop
  Vec4 p = Mz * z_dot;
  for (int k = 0; k < 3; ++k)
    if (!open[k]) p[k] = 0.0;
  return T * masked(Mz, open).ldlt().solve(p);
}

}  // namespace jibsim
