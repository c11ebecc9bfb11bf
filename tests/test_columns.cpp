// test_columns.cpp - every column of trajectory.csv (docs/OUTPUTS.md) against an
// independent relation, read back from the CSV text by its `name[unit]` header: a column
// written in another unit, or from another quantity, fails here.
//
// Two kinds of oracle, for both hydraulic models:
//   - at chosen states (evaluate_sample of a state y picked by the test) every column
//     against its formula written here from y: the coordinates and rates are y itself,
//     positions the kinematics of docs/MODEL.md §2, forces (23) or the chamber forces of
//     §14 (pressures times areas), flows the valve laws of §14 or the displaced flow A w,
//     the loads of a crane at rest its statics, the rope of a swinging cargo under a locked
//     crane m4 (g cos nu + l3 nu_dot^2), the energy T + V from the point velocities;
//   - over a simulated run, the columns no single state gives: each rate against the
//     central difference of its coordinate, the work against the integral of the
//     cylinders' power, the energies against the energy account, and the summary's
//     extremes against the measures taken during the integration.
// EveryColumnHasAnOracle checks that the two lists together name every column.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/io/writers.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/model/crane_pose.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/ode/sample.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// %.10g in the file: ten significant digits
constexpr double kCsvRel = 2e-9;
// the statics of the dynamics' multipliers against the statics written here: rounding
constexpr double kStaticsRel = 1e-9;

// ---------------------------------------------------------------------------------------
// the CSV text by header

using Csv = std::map<std::string, std::vector<double>>;

Csv parse_csv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> headers;
  {
    std::istringstream h(line);
    std::string cell;
    while (std::getline(h, cell, ',')) headers.push_back(cell);
  }
  Csv csv;
  for (const std::string& h : headers) csv[h];
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream r(line);
    while (std::getline(r, cell, ',')) cells.push_back(cell);
    if (line.back() == ',') cells.push_back("");
    EXPECT_EQ(cells.size(), headers.size()) << line;
    for (std::size_t c = 0; c < headers.size(); ++c)
      csv[headers[c]].push_back(c < cells.size() && !cells[c].empty() ? std::stod(cells[c]) : kNaN);
  }
  return csv;
}

// the CSV of these samples as trajectory.csv holds them
Csv csv_of(const std::vector<Sample>& samples) { return parse_csv(io::trajectory_csv(samples, 1)); }

// every header of trajectory.csv, name[unit] of docs/OUTPUTS.md
std::set<std::string> all_headers() {
  std::set<std::string> h;
  for (const Column& c : trajectory_columns()) h.insert(unit_header(c.name, c.unit));
  return h;
}

// one column's expected value at one state, with its tolerance [unit of the column]
struct Expect {
  std::string header;
  double value;  ///< NaN: an empty field
  double tol;
};

void check(const Csv& csv, std::size_t row, const std::vector<Expect>& expected, const std::string& state) {
  for (const Expect& e : expected) {
    SCOPED_TRACE(state + ": " + e.header);
    const auto it = csv.find(e.header);
    ASSERT_NE(it, csv.end()) << "no column " << e.header;
    const double v = it->second.at(row);
    if (std::isnan(e.value)) {
      EXPECT_TRUE(std::isnan(v)) << v;
    } else {
      EXPECT_NEAR(v, e.value, e.tol + kCsvRel * std::abs(e.value));
    }
  }
}

// a tolerance relative to the value, at least `floor`
double rel(double value, double r, double floor = 1e-12) { return std::max(floor, r * std::abs(value)); }

// ---------------------------------------------------------------------------------------
// the formulas, written from docs/MODEL.md independently of the code under test

struct V2 {
  double x, y;
};
V2 e_of(double phi) { return {std::cos(phi), std::sin(phi)}; }
double cross(V2 a, V2 b) { return a.x * b.y - a.y * b.x; }

struct State {
  double alpha, beta, u3, nu, alpha_dot, beta_dot, u3_dot, nu_dot, work;
};

// §2: the tip, the cargo and the centres of the sections and their velocities
struct Points {
  V2 r1, r2, r3, tip, cargo;
  V2 v2, v3, v4;
};
Points points_of(const Crane& c, const State& x) {
  const V2 a = e_of(x.alpha), b = e_of(x.beta);
  const V2 da{-a.y, a.x}, db{-b.y, b.x};  // d e / d phi
  Points p{};
  p.r1 = {0.5 * c.l1 * a.x, 0.5 * c.l1 * a.y};
  p.r2 = {c.l1 * a.x + 0.5 * c.l2 * b.x, c.l1 * a.y + 0.5 * c.l2 * b.y};
  p.r3 = {c.l1 * a.x + (0.5 * c.l2 + x.u3) * b.x, c.l1 * a.y + (0.5 * c.l2 + x.u3) * b.y};
  p.tip = {c.l1 * a.x + (c.l2 + x.u3) * b.x, c.l1 * a.y + (c.l2 + x.u3) * b.y};
  p.cargo = {p.tip.x + c.l3 * std::sin(x.nu), p.tip.y - c.l3 * std::cos(x.nu)};
  const V2 vE{c.l1 * x.alpha_dot * da.x, c.l1 * x.alpha_dot * da.y};
  p.v2 = {vE.x + 0.5 * c.l2 * x.beta_dot * db.x, vE.y + 0.5 * c.l2 * x.beta_dot * db.y};
  p.v3 = {vE.x + (0.5 * c.l2 + x.u3) * x.beta_dot * db.x + x.u3_dot * b.x,
          vE.y + (0.5 * c.l2 + x.u3) * x.beta_dot * db.y + x.u3_dot * b.y};
  const V2 vtip{vE.x + (c.l2 + x.u3) * x.beta_dot * db.x + x.u3_dot * b.x,
                vE.y + (c.l2 + x.u3) * x.beta_dot * db.y + x.u3_dot * b.y};
  p.v4 = {vtip.x + c.l3 * x.nu_dot * std::cos(x.nu), vtip.y + c.l3 * x.nu_dot * std::sin(x.nu)};
  return p;
}

// (5) + (6): T + V
double mechanical_energy(const Crane& c, const State& x) {
  const Points p = points_of(c, x);
  auto sq = [](V2 v) { return v.x * v.x + v.y * v.y; };
  const double T = 0.5 * c.J1 * x.alpha_dot * x.alpha_dot + 0.5 * (c.J2 + c.J3) * x.beta_dot * x.beta_dot +
                   0.5 * (c.m2 * sq(p.v2) + c.m3 * sq(p.v3) + c.m4 * sq(p.v4));
  const double V = c.g * (c.m1 * p.r1.y + c.m2 * p.r2.y + c.m3 * p.r3.y + c.m4 * p.cargo.y);
  return T + V;
}

// the cylinder lengths and rod speeds by the kinematics of §4
struct Rods {
  double u[3], u_dot[3];
};
Rods rods_of(const Crane& c, const State& x) {
  const Cylinder1Kinematics k1 = cylinder1_kinematics(c.linkage, x.alpha);
  const Cylinder2Kinematics k2 = cylinder2_kinematics(c.linkage, x.beta - x.alpha);
  return {{k1.U1, k2.U2, x.u3}, {k1.dU1_dalpha * x.alpha_dot, k2.dU2_dgamma * (x.beta_dot - x.alpha_dot), x.u3_dot}};
}

// the joint reactions of a crane at rest (cargo hanging still) by statics over the points
// of §2: the column holds the moving crane at O and through cylinder 1 at B; the coupler
// F-G, a two-force member, holds the second section at G against its weight about E
struct Reactions {
  V2 O, E;
};
Reactions statics_reactions(const Crane& c, const State& x, double f1) {
  const CranePose pose = crane_pose(c, x.alpha, x.beta, x.u3, x.nu);
  const Points p = points_of(c, x);
  const double g = c.g;
  const V2 ab{pose.B.x - pose.A.x, pose.B.y - pose.A.y};
  const double lab = std::hypot(ab.x, ab.y);
  Reactions r{};
  r.O = {-f1 * ab.x / lab, (c.m1 + c.m2 + c.m3 + c.m4) * g - f1 * ab.y / lab};
  const V2 fg{pose.G.x - pose.F.x, pose.G.y - pose.F.y};
  const double lfg = std::hypot(fg.x, fg.y);
  const V2 u{fg.x / lfg, fg.y / lfg};
  const V2 E = {pose.E.x, pose.E.y};
  auto arm = [&](V2 q) { return V2{q.x - E.x, q.y - E.y}; };
  const double weight_moment = cross(arm(p.r2), {0, -c.m2 * g}) + cross(arm(p.r3), {0, -c.m3 * g}) +
                               cross(arm(p.cargo), {0, -c.m4 * g});
  const double coupler = -weight_moment / cross(arm({pose.G.x, pose.G.y}), u);
  r.E = {-coupler * u.x, (c.m2 + c.m3 + c.m4) * g - coupler * u.y};
  return r;
}

std::vector<double> y_of(const State& x) {
  return {x.alpha, x.beta, x.u3, x.nu, x.alpha_dot, x.beta_dot, x.u3_dot, x.nu_dot, x.work};
}

// the columns every state gives by its coordinates, positions and rates
std::vector<Expect> kinematic_expectations(const Scenario& s, const State& x, double t) {
  const Crane& c = s.crane;
  const Points p = points_of(c, x);
  const Rods r = rods_of(c, x);
  return {
      {"time[s]", t, 0.0},
      {"alpha[rad]", x.alpha, 0.0},
      {"beta[rad]", x.beta, 0.0},
      {"u3[m]", x.u3, 0.0},
      {"nu[rad]", x.nu, 0.0},
      {"alpha_dot[rad/s]", x.alpha_dot, 0.0},
      {"beta_dot[rad/s]", x.beta_dot, 0.0},
      {"u3_dot[m/s]", x.u3_dot, 0.0},
      {"nu_dot[rad/s]", x.nu_dot, 0.0},
      {"u1[m]", r.u[0], 1e-12},
      {"u2[m]", r.u[1], 1e-12},
      {"u1_dot[m/s]", r.u_dot[0], 1e-12},
      {"u2_dot[m/s]", r.u_dot[1], 1e-12},
      {"cargo_x[m]", p.cargo.x, 1e-12},
      {"cargo_y[m]", p.cargo.y, 1e-12},
      {"tip_x[m]", p.tip.x, 1e-12},
      {"tip_y[m]", p.tip.y, 1e-12},
      {"work[J]", x.work, 0.0},
      {"energy[J]", mechanical_energy(c, x), rel(mechanical_energy(c, x), 1e-12)},
  };
}

// the columns a state of a crane at rest with every valve closed gives by statics
std::vector<Expect> statics_expectations(const Scenario& s, const State& x, const std::array<double, 3>& f) {
  const Crane& c = s.crane;
  const Reactions r = statics_reactions(c, x, f[0]);
  const double scale = (c.m1 + c.m2 + c.m3 + c.m4) * c.g;
  std::vector<Expect> e{
      {"reaction_O_x[N]", r.O.x, kStaticsRel * scale},
      {"reaction_O_y[N]", r.O.y, kStaticsRel * scale},
      {"reaction_E_x[N]", r.E.x, kStaticsRel * scale},
      {"reaction_E_y[N]", r.E.y, kStaticsRel * scale},
      {"rope_tension[N]", c.m4 * c.g, kStaticsRel * scale},
  };
  for (const char* h : {"alpha_ddot[rad/s^2]", "beta_ddot[rad/s^2]", "u3_ddot[m/s^2]", "nu_ddot[rad/s^2]"})
    e.push_back({h, 0.0, 1e-9});
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i + 1);
    e.push_back({"f" + n + "[N]", f[i], kStaticsRel * std::abs(f[i])});
    e.push_back({"opening" + n + "[1]", 0.0, 0.0});
    e.push_back({"flow" + n + "[m^3/s]", 0.0, 0.0});
    e.push_back({"relief" + n + "[m^3/s]", 0.0, 0.0});
    e.push_back({"QA" + n + "[m^3/s]", 0.0, 1e-15});
    e.push_back({"QB" + n + "[m^3/s]", 0.0, 1e-15});
  }
  return e;
}

// the tip-law columns are empty off the tip law
std::vector<Expect> no_tip_law_expectations() {
  return {{"tip_x_command[m]", kNaN, 0.0}, {"tip_y_command[m]", kNaN, 0.0}, {"tip_error[m]", kNaN, 0.0}};
}

void close_all(Scenario& s) {
  for (Cylinder& c : s.crane.cylinders) c.spool.points = {{0.0, 0.0}};
}

// the headers the state tests below check, of one model (for EveryColumnHasAnOracle)
std::set<std::string> headers_of(const std::vector<std::vector<Expect>>& lists) {
  std::set<std::string> h;
  for (const auto& l : lists)
    for (const Expect& e : l) h.insert(e.header);
  return h;
}

// ---------------------------------------------------------------------------------------
// the paper's model at chosen states

const State kRest{-0.3, -1.2, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 123.0};
// below every rod's free speed Q / A (the telescope's 0.057 m/s): every drive pushes
const State kMoving{-0.25, -1.1, 1.1, 0.15, 0.04, 0.12, 0.03, -0.3, 321.0};

// the paper's drive (23) written from docs/MODEL.md §6: F = Pn A sqrt(1 - A w / Q) along
// the commanded direction d, w = d U_dot; its working chamber at p = Pn sqrt(...) takes A w
struct PaperDrive {
  double force, pressure, flow, chamber_flow;
};
PaperDrive paper_drive(const Cylinder& cyl, const Hydraulics& h, double opening, double u_dot) {
  const double d = cyl.direction == Direction::extend ? 1.0 : -1.0;
  const double w = d * u_dot, q = cyl.qmax * opening;
  const double s = 1.0 - cyl.area * w / q;
  const double p = h.pn * std::sqrt(s);  // s well away from the smoothing band and the relief
  return {d * p * cyl.area, p, q, cyl.area * w};
}

std::vector<std::vector<Expect>> paper_state_checks(bool run) {
  std::vector<std::vector<Expect>> all;
  auto test_state = [&](const Scenario& s, double t, const State& x, std::vector<Expect> e, const char* name) {
    if (run) {
      const std::vector<double> y = y_of(x);
      check(csv_of({evaluate_sample(s, t, y.data())}), 0, e, name);
    }
    all.push_back(std::move(e));
  };

  // at rest, every valve closed: the statics; the drive's equivalents of the chambers
  {
    Scenario s;
    close_all(s);
    const std::array<double, 3> f = holding_forces(s, kRest.alpha, kRest.beta, kRest.u3);
    std::vector<Expect> e = kinematic_expectations(s, kRest, 0.0);
    for (const Expect& x : statics_expectations(s, kRest, f)) e.push_back(x);
    for (const Expect& x : no_tip_law_expectations()) e.push_back(x);
    // p_i = d_i f_i / A_i in the working chamber (A of an extending cylinder, B of a
    // retracting one), the other chamber 0
    const Crane& c = s.crane;
    const double p1 = f[0] / c.cylinders[0].area, p2 = -f[1] / c.cylinders[1].area, p3 = f[2] / c.cylinders[2].area;
    for (const Expect& x : std::vector<Expect>{{"p1[Pa]", p1, rel(p1, kStaticsRel)},
                                               {"p2[Pa]", p2, rel(p2, kStaticsRel)},
                                               {"p3[Pa]", p3, rel(p3, kStaticsRel)},
                                               {"pA1[Pa]", p1, rel(p1, kStaticsRel)},
                                               {"pB1[Pa]", 0.0, 0.0},
                                               {"pA2[Pa]", 0.0, 0.0},
                                               {"pB2[Pa]", p2, rel(p2, kStaticsRel)},
                                               {"pA3[Pa]", p3, rel(p3, kStaticsRel)},
                                               {"pB3[Pa]", 0.0, 0.0}})
      e.push_back(x);
    test_state(s, 0.0, kRest, e, "paper, at rest, valves closed");
  }
  // a swinging cargo under the locked crane: the pendulum's tension and acceleration
  {
    Scenario s;
    close_all(s);
    State x = kRest;
    x.nu = 0.3, x.nu_dot = 0.8;
    const Crane& c = s.crane;
    const double T = c.m4 * (c.g * std::cos(x.nu) + c.l3 * x.nu_dot * x.nu_dot);
    test_state(s, 0.0, x,
               {{"rope_tension[N]", T, rel(T, kStaticsRel)},
                {"nu_ddot[rad/s^2]", -c.g * std::sin(x.nu) / c.l3, 1e-9},
                {"alpha_ddot[rad/s^2]", 0.0, 1e-9},
                {"beta_ddot[rad/s^2]", 0.0, 1e-9},
                {"u3_ddot[m/s^2]", 0.0, 1e-9}},
               "paper, swinging cargo, crane locked");
  }
  // every valve fully open (t = 0.5 s of the paper's schedule) and moving: (23)
  {
    const Scenario s;
    const double t = 0.5;
    std::vector<Expect> e = kinematic_expectations(s, kMoving, t);
    for (const Expect& x : no_tip_law_expectations()) e.push_back(x);
    const Rods r = rods_of(s.crane, kMoving);
    for (int i = 0; i < 3; ++i) {
      const Cylinder& cyl = s.crane.cylinders[i];
      const PaperDrive d = paper_drive(cyl, s.crane.hydraulics, 1.0, r.u_dot[i]);
      const std::string n = std::to_string(i + 1);
      const bool a = cyl.direction == Direction::extend;
      const std::vector<Expect> more{
          {"f" + n + "[N]", d.force, rel(d.force, 1e-10)},
          {"p" + n + "[Pa]", d.pressure, rel(d.pressure, 1e-10)},
          {"opening" + n + "[1]", 1.0, 0.0},
          {"flow" + n + "[m^3/s]", d.flow, rel(d.flow, 1e-12)},
          {"pA" + n + "[Pa]", a ? d.pressure : 0.0, rel(d.pressure, 1e-10)},
          {"pB" + n + "[Pa]", a ? 0.0 : d.pressure, rel(d.pressure, 1e-10)},
          {"QA" + n + "[m^3/s]", a ? d.chamber_flow : 0.0, rel(d.chamber_flow, 1e-10)},
          {"QB" + n + "[m^3/s]", a ? 0.0 : d.chamber_flow, rel(d.chamber_flow, 1e-10)},
          {"relief" + n + "[m^3/s]", 0.0, 0.0},
      };
      e.insert(e.end(), more.begin(), more.end());
    }
    test_state(s, t, kMoving, e, "paper, valves open, moving");
  }
  // under the tip law: the commanded point of the path at t and the distance from it
  {
    Scenario s;
    s.control.law = ControlLaw::tip;
    s.control.path = {{0.0, 5.0, -1.0}, {2.0, 6.0, 0.0}};
    const double t = 0.5;
    const double cx = 5.25, cy = -0.75;  // a quarter of the way
    const Points p = points_of(s.crane, kMoving);
    const double err = std::hypot(p.tip.x - cx, p.tip.y - cy);
    test_state(s, t, kMoving,
               {{"tip_x_command[m]", cx, 1e-12}, {"tip_y_command[m]", cy, 1e-12}, {"tip_error[m]", err, 1e-12}},
               "paper, tip law");
  }
  return all;
}

TEST(Columns, PaperModelAtChosenStatesEveryColumnByItsFormula) { paper_state_checks(true); }

// ---------------------------------------------------------------------------------------
// the compressible model at chosen states

Scenario compressible() {
  Scenario s;
  s.crane.hydraulics.model = HydraulicsModel::compressible;
  return s;
}

std::vector<double> y_of(const State& x, const std::array<double, 6>& pressures) {
  std::vector<double> y = y_of(x);
  y.insert(y.end(), pressures.begin(), pressures.end());
  y.insert(y.end(), {0.0, 0.0, 0.0});  // spool states (no lag: the schedule's)
  return y;
}

std::vector<std::vector<Expect>> compressible_state_checks(bool run) {
  std::vector<std::vector<Expect>> all;
  auto test_state = [&](const Scenario& s, double t, const State& x, const std::array<double, 6>& p,
                        std::vector<Expect> e, const char* name) {
    if (run) {
      const std::vector<double> y = y_of(x, p);
      check(csv_of({evaluate_sample(s, t, y.data())}), 0, e, name);
    }
    all.push_back(std::move(e));
  };

  // at rest, every valve closed, the chambers at the pressures of docs/MODEL.md §15: the
  // loaded chamber balances the holding force, the other is at tank pressure
  {
    Scenario s = compressible();
    close_all(s);
    const Hydraulics& h = s.crane.hydraulics;
    const std::array<double, 3> f = holding_forces(s, kRest.alpha, kRest.beta, kRest.u3);
    std::array<double, 6> p{};
    std::vector<Expect> e = kinematic_expectations(s, kRest, 0.0);
    for (const Expect& x : statics_expectations(s, kRest, f)) e.push_back(x);
    for (const Expect& x : no_tip_law_expectations()) e.push_back(x);
    for (int i = 0; i < 3; ++i) {
      const Cylinder& cyl = s.crane.cylinders[i];
      const bool extend = cyl.direction == Direction::extend;
      const double aa = extend ? cyl.area : cyl.area / cyl.rod_area_ratio;
      const double ab = extend ? cyl.rod_area_ratio * cyl.area : cyl.area;
      double pa, pb;
      if (f[i] >= 0.0) {
        pb = h.tank_pressure, pa = (f[i] + h.tank_pressure * ab) / aa;
      } else {
        pa = h.tank_pressure, pb = (h.tank_pressure * aa - f[i]) / ab;
      }
      p[2 * i] = pa, p[2 * i + 1] = pb;
      const std::string n = std::to_string(i + 1);
      const double working = extend ? pa : pb;
      e.push_back({"pA" + n + "[Pa]", pa, 0.0});
      e.push_back({"pB" + n + "[Pa]", pb, 0.0});
      e.push_back({"p" + n + "[Pa]", working, 0.0});
    }
    test_state(s, 0.0, kRest, p, e, "compressible, at rest, valves closed");
  }
  // valves open part way, the chambers at chosen pressures, one chamber of each cylinder
  // above its relief setting (cylinder 1's cap side, the rod sides of 2 and 3): the laws
  // of §14 written here, every drop beyond the laminar band
  {
    Scenario s = compressible();
    s.crane.cylinders[0].spool.points = {{0.0, 0.6}};
    s.crane.cylinders[1].spool.points = {{0.0, 0.5}};
    s.crane.cylinders[2].spool.points = {{0.0, -0.4}};
    const Hydraulics& h = s.crane.hydraulics;
    const std::array<double, 6> p{26e6, 3e6, 1e6, 25.6e6, 0.5e6, 25.3e6};
    const double t = 0.5;
    std::vector<Expect> e = kinematic_expectations(s, kMoving, t);
    for (const Expect& x : no_tip_law_expectations()) e.push_back(x);
    const double dpn = h.pn - h.tank_pressure;
    const double relief_setting = kReliefFactor * h.pn;
    for (int i = 0; i < 3; ++i) {
      const Cylinder& cyl = s.crane.cylinders[i];
      const bool extend = cyl.direction == Direction::extend;
      const double aa = extend ? cyl.area : cyl.area / cyl.rod_area_ratio;
      const double ab = extend ? cyl.rod_area_ratio * cyl.area : cyl.area;
      const double opening = cyl.spool.points[0].opening;
      const double ext = (extend ? 1.0 : -1.0) * opening;  // towards extension
      auto q = [&](double dp) { return cyl.qmax * (dp > 0 ? 1.0 : -1.0) * std::sqrt(std::abs(dp) / dpn); };
      const double pa = p[2 * i], pb = p[2 * i + 1];
      const double qa = ext > 0 ? ext * q(h.pn - pa) : ext * q(pa - h.tank_pressure);
      const double qb = ext > 0 ? -ext * q(pb - h.tank_pressure) : -ext * q(h.pn - pb);
      // relief: Qmax / p_ov times the ramp R(p - p_set; p_lam), d - w / 2 past the band
      auto relief = [&](double pc) {
        const double d = pc - relief_setting;
        return d <= 0 ? 0.0 : cyl.qmax / h.relief_override * (d - 0.5 * h.laminar_pressure);
      };
      const double qr = relief(pa) + relief(pb);
      const double f = pa * aa - pb * ab;  // no friction, inside the stroke
      const std::string n = std::to_string(i + 1);
      const std::vector<Expect> more{
          {"pA" + n + "[Pa]", pa, 0.0},
          {"pB" + n + "[Pa]", pb, 0.0},
          {"p" + n + "[Pa]", extend ? pa : pb, 0.0},
          {"f" + n + "[N]", f, rel(f, 1e-13)},
          {"opening" + n + "[1]", opening, 0.0},
          {"QA" + n + "[m^3/s]", qa, rel(qa, 1e-12)},
          {"QB" + n + "[m^3/s]", qb, rel(qb, 1e-12)},
          {"flow" + n + "[m^3/s]", extend ? qa : qb, rel(qa, 1e-12)},
          {"relief" + n + "[m^3/s]", qr, rel(qr, 1e-12)},
      };
      e.insert(e.end(), more.begin(), more.end());
    }
    // the state's reliefs really are open, one of each cylinder
    for (int k : {0, 3, 5}) EXPECT_GT(p[k], relief_setting + h.laminar_pressure) << k;
    test_state(s, t, kMoving, p, e, "compressible, valves open, relief open");
  }
  return all;
}

TEST(Columns, CompressibleModelAtChosenStatesEveryColumnByItsFormula) { compressible_state_checks(true); }

// ---------------------------------------------------------------------------------------
// over a run: rates against the differences of their coordinates, the work against the
// cylinders' power, the energies against the account, the extremes against the measures

// d(of)/dt = rate by central differences of the CSV rows; of the rate's range
struct RateRelation {
  const char* of;
  const char* rate;
};
const std::vector<RateRelation>& rate_relations() {
  static const std::vector<RateRelation> r{
      {"alpha[rad]", "alpha_dot[rad/s]"},
      {"beta[rad]", "beta_dot[rad/s]"},
      {"u3[m]", "u3_dot[m/s]"},
      {"nu[rad]", "nu_dot[rad/s]"},
      {"alpha_dot[rad/s]", "alpha_ddot[rad/s^2]"},
      {"beta_dot[rad/s]", "beta_ddot[rad/s^2]"},
      {"u3_dot[m/s]", "u3_ddot[m/s^2]"},
      {"nu_dot[rad/s]", "nu_ddot[rad/s^2]"},
      {"u1[m]", "u1_dot[m/s]"},
      {"u2[m]", "u2_dot[m/s]"},
  };
  return r;
}
// the columns the run checks besides the rates
const std::vector<std::string>& run_headers() {
  static const std::vector<std::string> h{"work[J]", "energy[J]", "energy_supplied[J]", "energy_dissipated[J]"};
  return h;
}

// the paper's case (or its compressible twin) over its first second, 1 ms rows
struct Run {
  Scenario s;
  SimulationResult r;
  Csv csv;
};
Run run_of(Scenario s) {
  s.solver.t_end = 1.0;
  Run run{s, simulate(s), {}};
  EXPECT_EQ(run.r.status.reason, StopReason::completed) << run.r.status.message;
  run.csv = csv_of(run.r.samples);
  return run;
}

void check_run(const Run& run) {
  const Csv& csv = run.csv;
  const std::vector<double>& t = csv.at("time[s]");
  const std::size_t n = t.size();
  ASSERT_GT(n, 900u);
  // the rows outside the start's jump (the paper's p, f and accelerations jump at t = 0
  // and ramp up with the openings over 0.1 s)
  auto interior = [&](std::size_t k) { return t[k] > 0.15 && k + 1 < n; };

  // central differences over 1 ms rows: O(dt^2 q''') of the rate's range
  constexpr double kDifferenceRel = 2e-3;
  for (const RateRelation& rr : rate_relations()) {
    SCOPED_TRACE(std::string(rr.rate) + " = d " + rr.of + " / dt");
    const std::vector<double>& x = csv.at(rr.of);
    const std::vector<double>& v = csv.at(rr.rate);
    double range = 0.0;
    for (std::size_t k = 1; k < n; ++k)
      if (interior(k)) range = std::max(range, std::abs(v[k]));
    ASSERT_GT(range, 0.0);
    for (std::size_t k = 1; k < n; ++k) {
      if (!interior(k)) continue;
      const double fd = (x[k + 1] - x[k - 1]) / (t[k + 1] - t[k - 1]);
      ASSERT_NEAR(v[k], fd, kDifferenceRel * range) << "t = " << t[k];
    }
  }

  // the work: the integral of sum f_i U_i_dot (trapezoids from the first interior row);
  // the energy T + V gains it (no valve closes in the first second, no lock loss)
  const std::vector<double>& work = csv.at("work[J]");
  const std::vector<double>& energy = csv.at("energy[J]");
  auto power = [&](std::size_t k) {
    return csv.at("f1[N]")[k] * csv.at("u1_dot[m/s]")[k] + csv.at("f2[N]")[k] * csv.at("u2_dot[m/s]")[k] +
           csv.at("f3[N]")[k] * csv.at("u3_dot[m/s]")[k];
  };
  std::size_t k0 = 1;
  while (!interior(k0)) ++k0;
  double integral = 0.0, scale = 0.0;
  for (std::size_t k = k0 + 1; k + 1 < n; ++k) {
    integral += 0.5 * (power(k - 1) + power(k)) * (t[k] - t[k - 1]);
    scale = std::max(scale, std::abs(work[k] - work[k0]));
  }
  ASSERT_GT(scale, 1e3);  // kJ of work in the first second
  EXPECT_NEAR(work[n - 2] - work[k0], integral, 1e-3 * scale);
  for (std::size_t k = 0; k < n; ++k)
    ASSERT_NEAR(energy[k] - energy[0], work[k] - work[0], 1e-4 * scale) << "t = " << t[k];

  // the energies since t = 0 against the run's energy account
  std::array<EnergyFlows, 3> account = run.r.energy;
  const EnergyFlows sum = total(account);
  EXPECT_NEAR(csv.at("energy_supplied[J]").back(), sum.input(), rel(sum.input(), 1e-9));
  EXPECT_NEAR(csv.at("energy_dissipated[J]").back(), sum.dissipated(), rel(sum.dissipated(), 1e-9));
  EXPECT_EQ(csv.at("energy_supplied[J]").front(), 0.0);
  EXPECT_GT(sum.input(), 1e3);
  // supply minus heat is the work, and what the oil stores (0 in the paper's model)
  const double stored = sum.compression + sum.stop_spring;
  EXPECT_NEAR(csv.at("energy_supplied[J]").back() - csv.at("energy_dissipated[J]").back(), work.back() + stored,
              1e-6 * sum.input());

  // summary.json's extremes of the pressures against the measures, which the run takes
  // during the integration from CVODE's interpolant: equal to what 1 ms rows resolve of
  // the sharpest peak (the telescope's, 0.2 ms after its ramp ends)
  constexpr double kPeakRel = 2e-2;
  const nlohmann::json summary = io::summary_json(run.s, run.r);
  const Measures m = measure_run(run.s, run.r);
  const nlohmann::json& ext = summary.at("extremes");
  auto extreme = [&](const std::string& column, const char* side) { return ext.at(column).at(side).get<double>(); };
  for (int i = 1; i <= 3; ++i) {
    const std::string n = std::to_string(i);
    const std::vector<std::tuple<std::string, std::string, const char*>> pairs{
        {"pA" + n, "max_pA" + n, "max"}, {"pA" + n, "min_pA" + n, "min"},
        {"pB" + n, "max_pB" + n, "max"}, {"pB" + n, "min_pB" + n, "min"}};
    for (const auto& [column, measure, side] : pairs) {
      SCOPED_TRACE(column + " " + side + " against " + measure);
      const double v = m.value(measure);
      EXPECT_NEAR(extreme(column, side), v, kPeakRel * std::abs(v) + 1.0);
    }
    // peak_pressure is the largest |p_i|
    const double peak = std::max(std::abs(extreme("p" + n, "max")), std::abs(extreme("p" + n, "min")));
    EXPECT_NEAR(peak, m.value("peak_pressure" + n), kPeakRel * m.value("peak_pressure" + n)) << "p" << n;
  }
}

TEST(Columns, PaperModelOverARunRatesEnergiesAndExtremes) { check_run(run_of(Scenario{})); }

TEST(Columns, CompressibleModelOverARunRatesEnergiesAndExtremes) {
  check_run(run_of(io::load_scenario_file(std::string(JIBSIM_SOURCE_DIR) + "/scenarios/paper2020_compressible.toml")));
}

TEST(Columns, EveryColumnHasAnOracle) {
  // the oracles above name every column of trajectory.csv, for each model
  for (const auto& [model, lists] :
       {std::pair{"paper", paper_state_checks(false)}, std::pair{"compressible", compressible_state_checks(false)}}) {
    std::set<std::string> covered = headers_of(lists);
    for (const RateRelation& r : rate_relations()) covered.insert(r.rate);
    for (const std::string& h : run_headers()) covered.insert(h);
    for (const std::string& h : all_headers()) EXPECT_TRUE(covered.count(h)) << model << ": no oracle for " << h;
    for (const std::string& h : covered) EXPECT_TRUE(all_headers().count(h)) << model << ": no column " << h;
  }
}

}  // namespace
}  // namespace jibsim
