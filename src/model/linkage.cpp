// linkage.cpp - U1(alpha) of (11) and U2(gamma) of (13)-(22), corrected as in
// docs/MODEL.md §10, deviations 5-6, with first and second derivatives by the
// chain rule (docs/MODEL.md §4).
#include "jibsim/model/linkage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace jibsim {

Cylinder1Kinematics cylinder1_kinematics(const LinkageGeometry& g, double alpha) {
  // (11): triangle A-O-B with the angle theta2 + alpha - theta3 at O
  const double phi = g.theta2 + alpha - g.theta3;
  const double ab = g.AO * g.OB;
  const double U = std::sqrt(g.AO * g.AO + g.OB * g.OB - 2.0 * ab * std::cos(phi));
  // U U' = ab sin(phi);  U'^2 + U U'' = ab cos(phi)
  const double dU = ab * std::sin(phi) / U;
  const double d2U = (ab * std::cos(phi) - dU * dU) / U;
  return {U, dU, d2U};
}

Cylinder2Kinematics cylinder2_kinematics(const LinkageGeometry& g, double gamma) {
  Cylinder2Kinematics k{};
  const double psi = g.theta5 + gamma;  // (14): angle DEG = pi - psi
  const double sp = std::sin(psi), cp = std::cos(psi);

  // (13) with (14), docs/MODEL.md §10, deviation 5: DG^2 = EG^2 + DE^2 + 2 EG DE cos(psi)
  const double DG = std::sqrt(g.EG * g.EG + g.DE * g.DE + 2.0 * g.EG * g.DE * cp);
  const double dDG = -g.EG * g.DE * sp / DG;
  const double d2DG = (-g.EG * g.DE * cp - dDG * dDG) / DG;
  k.DG = DG;

  // (16)-(17) replaced by atan2 (item 6): tan(EDG) = EG sin(psi) / (DE + EG cos(psi)),
  // continuous through 90 degrees
  k.angle_EDG = std::atan2(g.EG * sp, g.DE + g.EG * cp);
  const double n = g.DE * g.EG * cp + g.EG * g.EG;
  const double dn = -g.DE * g.EG * sp;
  const double dEDG = n / (DG * DG);
  const double d2EDG = dn / (DG * DG) - 2.0 * n * dDG / (DG * DG * DG);

  // (18)-(19): angle FDG from the triangle D-F-G, c = cos(FDG) as a function of DG
  const double kk = (g.DF * g.DF - g.FG * g.FG) / (2.0 * g.DF);
  const double c = DG / (2.0 * g.DF) + kk / DG;
  const double dc_dDG = 1.0 / (2.0 * g.DF) - kk / (DG * DG);
  const double d2c_dDG2 = 2.0 * kk / (DG * DG * DG);
  const double dc = dc_dDG * dDG;
  const double d2c = d2c_dDG2 * dDG * dDG + dc_dDG * d2DG;
  k.closing_margin = 1.0 - std::abs(c);
  // at and past the closing limit the angle is clamped (and its slope taken as zero)
  // so that every field stays finite; the simulator stops there
  const double cc = std::clamp(c, -1.0, 1.0);
  const double one_minus_c2 = 1.0 - cc * cc;
  k.angle_FDG = std::acos(cc);
  const bool closes = k.closing_margin > 0.0;
  const double dFDG = closes ? -dc / std::sqrt(one_minus_c2) : 0.0;
  const double d2FDG =
      closes ? -(d2c * one_minus_c2 + cc * dc * dc) / (one_minus_c2 * std::sqrt(one_minus_c2)) : 0.0;

  // (20): angle EDF = EDG + FDG
  k.angle_EDF = k.angle_EDG + k.angle_FDG;
  const double dEDF = dEDG + dFDG;
  const double d2EDF = d2EDG + d2FDG;

  // (21)-(22): U2^2 = CD^2 + DF^2 + 2 CD DF cos(EDF - theta4)
  const double chi = k.angle_EDF - g.theta4;
  const double cd_df = g.CD * g.DF;
  const double U = std::sqrt(g.CD * g.CD + g.DF * g.DF + 2.0 * cd_df * std::cos(chi));
  const double dU = -cd_df * std::sin(chi) * dEDF / U;
  const double d2U =
      (-cd_df * (std::cos(chi) * dEDF * dEDF + std::sin(chi) * d2EDF) - dU * dU) / U;
  k.U2 = U;
  k.dU2_dgamma = dU;
  k.d2U2_dgamma2 = d2U;
  return k;
}

double find_toggle_gamma(const LinkageGeometry& g, double gamma_from, double gamma_to) {
  // scan for a sign change of dU2/dgamma while the linkage closes, then bisect
  constexpr double kScanStep = 1e-3;  // [rad], finer than any feature of U2
  double a = gamma_from;
  double fa = cylinder2_kinematics(g, a).dU2_dgamma;
  for (double b = a + kScanStep; b <= gamma_to; b += kScanStep) {
    const Cylinder2Kinematics kb = cylinder2_kinematics(g, b);
    if (kb.closing_margin <= 0.0) break;
    if ((fa < 0.0) != (kb.dU2_dgamma < 0.0)) {
      for (int it = 0; it < 80; ++it) {
        const double m = 0.5 * (a + b);
        const double fm = cylinder2_kinematics(g, m).dU2_dgamma;
        if ((fa < 0.0) == (fm < 0.0)) {
          a = m;
          fa = fm;
        } else {
          b = m;
        }
      }
      return 0.5 * (a + b);
    }
    a = b;
    fa = kb.dU2_dgamma;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace jibsim
