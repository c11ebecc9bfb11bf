// slewing_probe.cpp - prints the library's slewing mechanics at given states, for the
// symbolic check tests/sympy/slewing_lagrangian.py (built with the tests, not installed).
//
// stdin: a first line of 13 numbers, the crane and column
//     l1 l2 l3 m1 m2 m3 m4 J1 J2 J3 g j0 offset
// then one state a line, 18 numbers: q (alpha beta u3 nu phi psi), q_dot, q_ddot.
// stdout: one JSON object a state with M (rows), h, G, T, V, the bearing loads, the
// world points and the rope angle. Exit 2, naming the line, on a line it cannot read.
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "jibsim/model/slewing.hpp"

namespace {

bool read_numbers(const std::string& line, double* out, int n) {
  std::istringstream in(line);
  for (int i = 0; i < n; ++i)
    if (!(in >> out[i])) return false;
  std::string rest;
  return !(in >> rest);
}

nlohmann::json vec(const jibsim::Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

int main() {
  using namespace jibsim;
  std::string line;
  double p[13];
  if (!std::getline(std::cin, line) || !read_numbers(line, p, 13)) {
    std::fprintf(stderr, "slewing_probe: line 1: expected 13 numbers (l1 l2 l3 m1 m2 m3 m4 J1 J2 J3 g j0 offset)\n");
    return 2;
  }
  Crane c;
  c.l1 = p[0], c.l2 = p[1], c.l3 = p[2], c.m1 = p[3], c.m2 = p[4], c.m3 = p[5], c.m4 = p[6];
  c.J1 = p[7], c.J2 = p[8], c.J3 = p[9], c.g = p[10];
  Slewing s;
  s.enabled = true;
  s.j0 = p[11];
  s.offset = p[12];

  for (int number = 2; std::getline(std::cin, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    double x[18];
    if (!read_numbers(line, x, 18)) {
      std::fprintf(stderr, "slewing_probe: line %d: expected 18 numbers (q, q_dot, q_ddot)\n", number);
      return 2;
    }
    const Vec6 q = Eigen::Map<const Vec6>(x), qd = Eigen::Map<const Vec6>(x + 6), qdd = Eigen::Map<const Vec6>(x + 12);
    SlewingTerms t;
    slewing_terms(c, s, q, qd, t);
    const BearingLoads b = bearing_loads(c, s, q, qd, qdd);
    const WorldPoints w = world_points(c, s, q);
    nlohmann::json out;
    for (int i = 0; i < 6; ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (int j = 0; j < 6; ++j) row.push_back(t.M(i, j));
      out["M"].push_back(row);
      out["h"].push_back(t.h[i]);
      out["G"].push_back(t.G[i]);
    }
    out["T"] = slewing_kinetic_energy(c, s, q, qd);
    out["V"] = slewing_potential_energy(c, s, q);
    out["bearing"] = {{"axial_force", b.axial_force},       {"radial_force", b.radial_force},
                      {"lateral_force", b.lateral_force},   {"tilting_moment", b.tilting_moment},
                      {"lateral_moment", b.lateral_moment}, {"slewing_torque", b.slewing_torque}};
    out["points"] = {{"c1", vec(w.c1)}, {"knuckle", vec(w.knuckle)}, {"c2", vec(w.c2)},
                     {"c3", vec(w.c3)}, {"tip", vec(w.tip)},         {"cargo", vec(w.cargo)}};
    out["rope_angle"] = rope_angle(q[kNu], q[kPsi]);
    std::cout << out.dump() << "\n";
  }
  return 0;
}
