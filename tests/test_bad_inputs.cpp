// test_bad_inputs.cpp - the catalogue of bad inputs, faults and interruptions,
// run through the real tool (JIBSIM_BINARY) as a user meets them.
//
// Every bad scenario, override or output directory must end with exit code 3, one line
// "jibsim: error: SOURCE: KEY = VALUE: PROBLEM" on stderr naming the file (or --set), the
// key and the value, and no file of any kind in the output directory. A run that ends
// early (a solver failure, the toggle position) ends with exit code 4 and writes both
// files, the summary saying why, when and that the trajectory is partial. SIGINT and
// SIGTERM end a run with 130 / 143 and no files. docs/VERIFICATION.md, "The catalogue of bad
// input", lists the same cases.
// Unit-level checks of the parser live in test_scenario_toml.cpp and are not repeated.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "jibsim/util/error.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "jibsim/model/scenario.hpp"
#include "support.hpp"

namespace fs = std::filesystem;

namespace {

// a run of the tool may take this long before a test calls it hung [s]
constexpr int kRunTimeoutSeconds = 120;

using jibsim::test::Outcome;
using jibsim::test::read_text;
using jibsim::test::write_text;

// names of every entry of a directory ("" when it does not exist)
std::vector<std::string> entries_of(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : " ") + n;
  return out;
}

// a fresh temporary directory per test and a way to run the tool without a shell
class Tool : public jibsim::test::DirectoryTest {
 protected:
  Tool() : DirectoryTest("jibsim_bad_") {}
  void SetUp() override {
    DirectoryTest::SetUp();
    out_ = dir_ / "out";
  }

  // runs `jibsim ARGS...` without a shell (unlike DirectoryTest::jibsim, which it
  // hides); `in_child` runs in the child just before exec (limits,
  // signal dispositions); `after_start` runs in the parent while the child runs
  Outcome jibsim(const std::vector<std::string>& args,
                 const std::function<void()>& in_child = {},
                 const std::function<void(pid_t)>& after_start = {}) {
    const fs::path out = dir_ / "stdout.txt";
    const fs::path err = dir_ / "stderr.txt";
    const pid_t pid = fork();
    if (pid < 0) return {};
    if (pid == 0) {
      // child: stdout and stderr to files, then the tool
      const int fo = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int fe = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fo < 0 || fe < 0) std::_Exit(126);
      dup2(fo, 1);
      dup2(fe, 2);
      if (in_child) in_child();
      std::vector<char*> argv{const_cast<char*>(JIBSIM_BINARY)};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(JIBSIM_BINARY, argv.data());
      std::_Exit(127);
    }
    if (after_start) after_start(pid);

    // wait, but never for ever: a hang is a failure too
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kRunTimeoutSeconds);
    while (waitpid(pid, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        ADD_FAILURE() << "jibsim hung for " << kRunTimeoutSeconds << " s";
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return jibsim::test::outcome_of(status, out, err);
  }

  // `jibsim run SCENARIO -o OUT` for a scenario text written to DIR/NAME
  Outcome run_file(const std::string& name, const std::string& text,
                   std::vector<std::string> extra = {}) {
    const fs::path file = dir_ / name;
    write_text(file, text);
    std::vector<std::string> args{"run", file.string(), "-o", out_.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return jibsim(args);
  }

  // the checks every refused input must pass
  void expect_refused(const Outcome& r, const std::vector<std::string>& fragments) {
    EXPECT_EQ(r.code, 3) << "stderr: " << r.err << "stdout: " << r.out;
    EXPECT_EQ(r.signal, 0);
    EXPECT_EQ(r.err.rfind("jibsim: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    for (const std::string& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << "no '" << f << "' in: " << r.err;
    EXPECT_TRUE(entries_of(out_).empty()) << "left in the output directory: " << joined(entries_of(out_));
  }

  fs::path out_;
};

// ---------------------------------------------------------------------------------------
// the catalogue of bad scenario files: text -> exit 3 and a message with these fragments

struct BadFile {
  const char* id;                      // test name
  std::string text;                    // the scenario file
  std::vector<std::string> fragments;  // key, value and problem the message must name
};

// the toggle position of the paper's linkage, beta - alpha [rad] (docs/VERIFICATION.md,
// "The toggle position")
double paper_toggle_gamma() {
  return jibsim::find_toggle_gamma(jibsim::Scenario{}.crane.linkage, 0.0, 2.0);
}

// "[initial]\nbeta = ...\n" with every digit kept
std::string fmt_beta(double beta) {
  std::ostringstream os;
  os.precision(17);
  os << "[initial]\nbeta = " << beta << "\n";
  return os.str();
}

std::vector<BadFile> bad_files() {
  const std::string v = "format_version = 1\n";
  return {
      // syntax errors, with line and column
      {"SyntaxErrorValue", v + "[crane]\nl1 = 4.0\nm1 = = 350\n",
       {"(syntax)", "TOML syntax error at line 4, column 6"}},
      {"SyntaxErrorUnterminatedString", v + "name = \"abc\n",
       {"(syntax)", "line 2, column 12"}},
      {"SyntaxErrorUnclosedTable", v + "[crane\nl1 = 4.0\n", {"(syntax)", "line 2"}},
      {"SyntaxErrorInvalidUtf8", v + "name = \"\xff\xfe\"\n",
       {"(syntax)", "line 2, column 8", "invalid utf-8"}},
      {"SyntaxErrorDuplicateTable", v + "[crane]\nl1 = 4.0\n[crane]\nl2 = 2.0\n",
       {"(syntax)", "line 4"}},
      // unknown keys and tables
      {"UnknownKey", v + "[crane]\nmass1 = 350.0\n", {"crane.mass1 = 350.0", "unknown key"}},
      {"UnknownTable", v + "[cylinder4]\narea = 0.01\n", {"cylinder4", "unknown table"}},
      {"UnknownTopLevelKey", v + "title = \"crane\"\n", {"title", "unknown key"}},
      {"UnsupportedFormatVersion", "format_version = 2\n", {"format_version = 2", "unsupported"}},
      // wrong types
      {"WrongTypeStringForNumber", v + "[crane]\nm1 = \"heavy\"\n",
       {"crane.m1 = 'heavy'", "expected a number"}},
      {"WrongTypeBoolForNumber", v + "[initial]\nnu = true\n",
       {"initial.nu = true", "expected a number"}},
      {"WrongTypeFloatForInteger", v + "[solver]\nmax_steps = 1.5\n",
       {"solver.max_steps = 1.5", "expected an integer"}},
      {"WrongTypeDirection", v + "[cylinder2]\ndirection = \"up\"\n",
       {"cylinder2.direction = 'up'", "expected \"extend\" or \"retract\""}},
      {"WrongTypeSpool", v + "[cylinder1]\nspool = 1.0\n",
       {"cylinder1.spool = 1.0", "expected an array of [time, opening] pairs"}},
      {"WrongTypeSpoolTriple", v + "[cylinder1]\nspool = [[0.0, 0.0, 1.0]]\n",
       {"cylinder1.spool", "[time, opening] pairs"}},
      {"WrongTypeTableAsValue", v + "crane = 5\n", {"crane = 5", "expected a table [crane]"}},
      // non-finite values
      {"NotANumber", v + "[initial]\nnu = nan\n", {"initial.nu = nan", "expected a finite number"}},
      {"Infinity", v + "[crane]\ng = inf\n", {"crane.g = inf", "expected a finite number"}},
      {"NegativeInfinityInSpool", v + "[cylinder3]\nspool = [[0.0, 0.0], [-inf, 1.0]]\n",
       {"cylinder3.spool", "expected a finite number"}},
      // out of range
      {"RtolTooLarge", v + "[solver]\nrtol = 0.5\n", {"solver.rtol = 0.5", "must be in [1e-12, 0.01] -"}},
      {"RtolTooSmall", v + "[solver]\nrtol = 1e-20\n", {"solver.rtol = 1e-20", "must be in [1e-12, 0.01] -"}},
      {"AtolZero", v + "[solver]\natol = 0.0\n", {"solver.atol = 0", "must be in [1e-14, 0.01] SI"}},
      {"RopeAboveTheTip", v + "[initial]\nnu = 2.0\n", {"initial.nu = 2", "must be in [-1.570796, 1.570796] rad (the rope hangs below the tip)"}},
      {"SpoolOpeningTooLarge", v + "[cylinder1]\nspool = [[0.0, 0.0], [0.1, 1.5]]\n",
       {"cylinder1.spool[1].opening = 1.5", "must be in [-1, 1] -"}},
      {"SpoolNegativeTime", v + "[cylinder1]\nspool = [[-1.0, 0.0]]\n",
       {"cylinder1.spool[0].t = -1", "must be in [0, 1e5] s"}},
      {"SpoolEmpty", v + "[cylinder1]\nspool = []\n", {"cylinder1.spool", "at least one"}},
      {"MaxStepsZero", v + "[solver]\nmax_steps = 0\n", {"solver.max_steps = 0", "must be in [1, 1e6] -"}},
      {"MovingWhileHeld", v + "[cylinder1]\nspool = [[0.0, 0.0]]\n[initial]\nalpha_dot = 0.1\n",
       {"initial.alpha_dot = 0.1", "valve is closed at t = 0"}},
      // masses, lengths, areas, inertias <= 0
      {"MassZero", v + "[crane]\nm4 = 0.0\n", {"crane.m4 = 0", "must be in [1, 1e5] kg"}},
      {"MassNegative", v + "[crane]\nm1 = -350.0\n", {"crane.m1 = -350", "must be in [10, 1e5] kg"}},
      {"LengthZero", v + "[crane]\nl3 = 0.0\n", {"crane.l3 = 0", "must be in [0.1, 50] m"}},
      {"LinkageLengthNegative", v + "[linkage]\nDE = -0.255\n", {"linkage.DE = -0.255", "must be in [0.01, 10] m"}},
      {"AreaZero", v + "[cylinder3]\narea = 0.0\n", {"cylinder3.area = 0", "must be in [1e-4, 0.05] m^2"}},
      {"InertiaZero", v + "[crane]\nJ1 = 0.0\n", {"crane.J1 = 0", "must be in [0.001, 1e8] kg m^2"}},
      {"DensityNegative", v + "[hydraulics]\nrho = -850.0\n", {"hydraulics.rho = -850", "must be in [500, 2000] kg/m^3"}},
      // the compressible model's friction and air
      {"StribeckPeakBelowCoulomb", v + "[cylinder1]\ncoulomb_friction = 2000.0\nstatic_friction = 500.0\n",
       {"cylinder1.static_friction = 500", "at least cylinder1.coulomb_friction = 2000 N"}},
      {"AirFractionFoam", v + "[hydraulics]\nair_fraction = 0.5\n", {"hydraulics.air_fraction = 0.5", "must be in [0, 0.2] -"}},
      // the load-sensing supply (docs/MODEL.md Part V)
      {"LoadSensingWithoutCompressible", v + "[hydraulics]\nsupply = \"load_sensing\"\n",
       {"hydraulics.supply = load_sensing", "needs hydraulics.model = \"compressible\""}},
      {"LoadSensingReliefBelowMargin",
       v + "[hydraulics]\nmodel = \"compressible\"\nsupply = \"load_sensing\"\npump_max_pressure = 2.0e6\n",
       {"hydraulics.pump_max_pressure = 2000000", "must be above hydraulics.ls_margin + hydraulics.tank_pressure"}},
      {"LoadSensingCutoffAtRelief",
       v + "[hydraulics]\nmodel = \"compressible\"\nsupply = \"load_sensing\"\npump_cutoff_pressure = 25.0e6\n",
       {"hydraulics.pump_cutoff_pressure = 25000000", "must be below hydraulics.pump_max_pressure = 25000000 Pa"}},
      {"LoadSensingCutoffBelowStandby",
       v + "[hydraulics]\nmodel = \"compressible\"\nsupply = \"load_sensing\"\npump_cutoff_pressure = 2.0e6\n",
       {"hydraulics.pump_cutoff_pressure = 2000000", "must be above the pump's standby pressure over tank"}},
      {"LoadSensingDefaultCutoffBelowStandby",
       v + "[hydraulics]\nmodel = \"compressible\"\nsupply = \"load_sensing\"\npump_max_pressure = 3.0e6\n",
       {"hydraulics.pump_cutoff_pressure = 1000000", "(0: pump_max_pressure - 2000000 Pa)"}},
      {"LoadSensingUnknownCompensation",
       v + "[hydraulics]\nmodel = \"compressible\"\nsupply = \"load_sensing\"\ncompensation = \"middle\"\n",
       {"hydraulics.compensation = 'middle'", "must be \"pre\" or \"post\""}},
      {"LoadSensingUnknownSupply", v + "[hydraulics]\nsupply = \"variable\"\n",
       {"hydraulics.supply = 'variable'", "must be \"constant_pressure\" or \"load_sensing\""}},
      {"LoadSensingNegativePumpFlow",
       v + "[hydraulics]\nmodel = \"compressible\"\nsupply = \"load_sensing\"\npump_max_flow = -1.0e-3\n",
       {"hydraulics.pump_max_flow = -0.001", "must be in [1e-5, 0.01] m^3/s"}},
      {"LoadSensingCompensatorAboveMargin",
       v + "[hydraulics]\nmodel = \"compressible\"\nsupply = \"load_sensing\"\n[cylinder2]\ncompensator_margin = 2.0e6\n",
       {"cylinder2.compensator_margin = 2000000", "must be below hydraulics.ls_margin - pump_regulation_pressure"}},
      // a counterbalance valve (docs/MODEL.md §19a)
      {"CounterbalanceWithThePapersDrive", v + "[cylinder1]\ncounterbalance = true\n",
       {"cylinder1.counterbalance = true", "needs hydraulics.model = \"compressible\""}},
      {"CounterbalanceSettingZero",
       v + "[hydraulics]\nmodel = \"compressible\"\n[cylinder1]\ncounterbalance = true\ncb_setting = 0.0\n",
       {"cylinder1.cb_setting = 0", "must be in [1e6, 1e8] Pa"}},
      {"CounterbalancePilotRatioNegative",
       v + "[hydraulics]\nmodel = \"compressible\"\n[cylinder2]\ncounterbalance = true\ncb_pilot_ratio = -3.0\n",
       {"cylinder2.cb_pilot_ratio = -3", "must be in [1, 20] -"}},
      {"CounterbalanceUnknownChamber",
       v + "[hydraulics]\nmodel = \"compressible\"\n[cylinder1]\ncounterbalance = true\ncb_chamber = \"c\"\n",
       {"cylinder1.cb_chamber = 'c'", "must be \"a\" or \"b\""}},
      {"CounterbalanceOpeningWithinTheRounding",
       v + "[hydraulics]\nmodel = \"compressible\"\n[cylinder1]\ncounterbalance = true\ncb_opening_pressure = 5.0e5\n",
       {"cylinder1.cb_opening_pressure = 500000", "must be above ten times hydraulics.laminar_pressure"}},
      // a spool's flow curve (docs/MODEL.md (23d))
      {"FlowCurveFractionsNotIncreasing", v + "[cylinder2]\nflow_curve = [[0.3, 0.4], [0.6, 0.2]]\n",
       {"cylinder2.flow_curve[1] = [0.6, 0.2]", "fractions must increase with the opening"}},
      {"FlowCurveInsideTheOverlap", v + "[cylinder1]\ndeadband = 0.1\nflow_curve = [[0.05, 0.2]]\n",
       {"cylinder1.flow_curve[0] = [0.05, 0.2]", "past the overlap (deadband = 0.1)"}},
      {"FlowCurveBelowQmaxAtFullOpening", v + "[cylinder3]\nflow_curve = [[0.5, 0.3], [1.0, 0.9]]\n",
       {"cylinder3.flow_curve[1] = [1, 0.9]", "the fraction there is 1"}},
      {"FlowCurveNotPoints", v + "[cylinder3]\nflow_curve = [0.5, 0.3]\n",
       {"cylinder3.flow_curve", "expected an array of [opening, fraction] points"}},
      {"SlewFlowCurveOpeningsNotIncreasing", v + "[slewing]\nflow_curve = [[0.5, 0.3], [0.4, 0.5]]\n",
       {"slewing.flow_curve[1] = [0.4, 0.5]", "openings must increase"}},
      {"LoadSensingPaperValveLaw",
       v + "[hydraulics]\nmodel = \"compressible\"\nsupply = \"load_sensing\"\nvalve_law = \"paper\"\n",
       {"hydraulics.valve_law = paper", "must be \"orifice\" with hydraulics.supply = \"load_sensing\""}},
      // geometry at the initial pose
      {"LinkageCannotClose", v + "[linkage]\nDF = 0.01\nFG = 0.01\n",
       {"initial.beta = -1.2", "four-bar linkage E-D-F-G cannot close"}},
      {"AtTheTogglePosition",
       v + fmt_beta(-0.3 + paper_toggle_gamma()),
       {"initial.beta", "toggle position"}},
      {"NoLeverArmCylinder1", v + "[initial]\nalpha = -0.994\nbeta = -1.894\n",
       {"initial.alpha = -0.994", "no lever arm"}},
      // spool schedules not increasing in time
      {"SpoolTimesEqual", v + "[cylinder2]\nspool = [[0.0, 0.0], [0.1, 0.5], [0.1, 1.0]]\n",
       {"cylinder2.spool[2] = [0.1, 1]", "strictly increasing"}},
      {"SpoolTimesDecreasing", v + "[cylinder2]\nspool = [[0.0, 0.0], [0.2, 1.0], [0.1, 0.5]]\n",
       {"cylinder2.spool[2] = [0.1, 0.5]", "strictly increasing"}},
      // output spacing and size
      {"OutputDtZero", v + "[solver]\noutput_dt = 0.0\n", {"solver.output_dt = 0", "must be in [1e-6, 1e5] s"}},
      {"OutputDtNegative", v + "[solver]\noutput_dt = -0.001\n", {"solver.output_dt = -0.001", "must be in [1e-6, 1e5] s"}},
      {"OutputDtAboveTEnd", v + "[solver]\nt_end = 1.0\noutput_dt = 2.0\n",
       {"solver.output_dt = 2", "must not exceed solver.t_end = 1 s"}},
      {"TEndZero", v + "[solver]\nt_end = 0.0\n", {"solver.t_end = 0", "must be in [0.001, 1e5] s"}},
      {"TEndTooLong", v + "[solver]\nt_end = 1e9\n",
       {"solver.t_end = 1000000000", "must be in [0.001, 1e5] s"}},
      {"OutputDtTooSmall", v + "[solver]\noutput_dt = 1e-12\n",
       {"solver.output_dt = 1e-12", "must be in [1e-6, 1e5] s"}},
      {"OutputDtDenormal", v + "[solver]\noutput_dt = 5e-324\n",
       {"solver.output_dt = 5e-324", "must be in [1e-6, 1e5] s"}},
      {"RowsAboveTheLimit", v + "[solver]\nt_end = 1e5\n",
       {"solver.output_dt = 0.001", "gives 100000001 trajectory rows", "above solver.max_samples = 20000000"}},
      {"MaxSamplesLowered", v + "[solver]\nmax_samples = 100\n",
       {"solver.output_dt = 0.001", "gives 10001 trajectory rows", "solver.max_samples = 100"}},
      // the slewing crane
      {"SlewingInertiaNegative", v + "[slewing]\nj0 = -1.0\n", {"slewing.j0 = -1", "must be in [0, 1e7] kg m^2"}},
      {"SlewingDisplacementZero", v + "[slewing]\ndisplacement = 0.0\n",
       {"slewing.displacement = 0", "must be in [1e-6, 0.1] m^3/rad"}},
      {"SlewingDirectionUnknown", v + "[slewing]\ndirection = \"extend\"\n",
       {"slewing.direction = 'extend'", "expected \"positive\" or \"negative\""}},
      {"SlewingSwingAboveTheTip", v + "[slewing]\n[initial]\npsi = 1.5707963267948966\n",
       {"initial.psi = 1.5707963267948966", "the rope must hang below the tip (|psi| < pi/2)"}},
      {"SlewingStopsCrossed", v + "[slewing]\nphi_min = 1.0\nphi_max = 1.0\n",
       {"slewing.phi_min = 1", "must be below slewing.phi_max = 1 rad"}},
      {"SlewingStartBeyondAStop", v + "[slewing]\nphi_max = 1.0\n[initial]\nphi = 1.5\n",
       {"initial.phi = 1.5", "lies outside the slew's end stops"}},
      {"SlewingFirstSectionInertiaTooSmall", v + "[crane]\nJ1 = 1000.0\n[slewing]\n",
       {"crane.J1 = 1000", "is below m1 (l1/2)^2 = 1400 kg m^2"}},
      {"SlewingUnknownKey", v + "[slewing]\nj1 = 100.0\n",
       {"slewing.j1 = 100.0", "unknown key (known in [slewing]: j0, offset, column_mass, displacement"}},
      {"SlewingMovingWhileLocked", v + "[slewing]\n[initial]\nphi_dot = 0.1\n",
       {"initial.phi_dot = 0.1", "the slew valve is closed at t = 0"}},
      {"SlewingCoordinateWithoutTheTable", v + "[initial]\npsi = 0.1\n",
       {"initial.psi = 0.1", "give a [slewing] table, or 0"}},
      {"SlewingCompressibleChamberVolumeZero",
       v + "[hydraulics]\nmodel = \"compressible\"\n[slewing]\ndead_volume_a = 0.0\n",
       {"slewing.dead_volume_a = 0", "must be in [1e-5, 1] m^3"}},
      {"SlewingCompressibleStaticBelowCoulomb",
       v + "[hydraulics]\nmodel = \"compressible\"\n[slewing]\ncoulomb_friction = 500.0\nstatic_friction = 100.0\n",
       {"slewing.static_friction = 100", "at least slewing.coulomb_friction = 500 N m"}},
      {"SlewingLoadSensingCompensatorMargin",
       v + "[hydraulics]\nmodel = \"compressible\"\nsupply = \"load_sensing\"\n[slewing]\ncompensator_margin = 2.0e6\n",
       {"slewing.compensator_margin = 2000000", "must be below hydraulics.ls_margin - pump_regulation_pressure"}},
      {"SlewTargetOnThePlanarCrane", v + "[control]\nlaw = \"joint\"\ntarget = [-0.3, -1.2, 1.0, 0.5]\n",
       {"control.target = [-0.3, -1.2, 1, 0.5]", "a slew angle (the 4th entry) needs a slewing crane"}},
      {"SlewTargetBeyondAStop", v + "[control]\nlaw = \"joint\"\ntarget = [-0.3, -1.2, 1.0, 4.0]\n[slewing]\n",
       {"control.target = [-0.3, -1.2, 1, 4]", "lies outside the end stops"}},
      {"SlewingColumnMassNegative", v + "[slewing]\ncolumn_mass = -1.0\n",
       {"slewing.column_mass = -1", "must be in [0, 1e5] kg"}},
      // the vehicle (stability against overturning)
      {"VehicleWithoutSlewing", v + "[vehicle]\nmass = 6000.0\n",
       {": vehicle: ", "a [vehicle] table needs a [slewing] table"}},
      {"VehicleTwoSupports", v + "[slewing]\n[vehicle]\nsupports = [[-1.0, -2.0], [3.0, 0.0]]\n",
       {"vehicle.supports = [[-1, -2], [3, 0]]", "needs at least 3 supports, has 2"}},
      {"VehicleNineSupports",
       v + "[slewing]\n[vehicle]\nsupports = [[3.0, 0.0], [2.298, 1.928], [0.521, 2.954], [-1.5, 2.598], "
           "[-2.819, 1.026], [-2.819, -1.026], [-1.5, -2.598], [0.521, -2.954], [2.298, -1.928]]\n",
       {"vehicle.supports = [[3, 0], [2.298, 1.928], [0.521, 2.954]", "has 9 supports, at most 8 are allowed"}},
      {"VehicleSupportsOnALine", v + "[slewing]\n[vehicle]\nsupports = [[-1.0, 0.0], [1.0, 0.0], [3.0, 0.0]]\n",
       {"vehicle.supports = [[-1, 0], [1, 0], [3, 0]]", "the supports lie on a line"}},
      {"VehicleSupportsClockwise",
       v + "[slewing]\n[vehicle]\nsupports = [[-0.3, 2.0], [3.0, 0.9], [3.0, -0.9], [-0.3, -2.0]]\n",
       {"vehicle.supports = [[-0.3, 2], [3, 0.9], [3, -0.9], [-0.3, -2]]", "counterclockwise"}},
      {"VehicleSupportsNotPoints", v + "[slewing]\n[vehicle]\nsupports = [1.0, 2.0]\n",
       {"vehicle.supports = [ 1.0, 2.0 ]", "expected an array of [x, y] points"}},
      {"VehicleCgOutsideThePolygon", v + "[slewing]\n[vehicle]\ncg = [5.0, 0.0, -1.0]\n",
       {"vehicle.cg = [5, 0, -1]", "lies outside the support polygon"}},
      {"VehicleCgNotThreeNumbers", v + "[slewing]\n[vehicle]\ncg = [0.5, 0.0]\n",
       {"vehicle.cg = [ 0.5, 0.0 ]", "expected an array of three numbers"}},
      {"VehicleMassZero", v + "[slewing]\n[vehicle]\nmass = 0.0\n", {"vehicle.mass = 0", "must be in [100, 1e6] kg"}},
      {"VehicleMassNegative", v + "[slewing]\n[vehicle]\nmass = -5000.0\n",
       {"vehicle.mass = -5000", "must be in [100, 1e6] kg"}},
      {"VehicleStabilityFactorBelowOne", v + "[slewing]\n[vehicle]\nstability_factor = 0.9\n",
       {"vehicle.stability_factor = 0.9", "must be in [1, 10] -"}},
      {"VehicleGroundAtO", v + "[slewing]\n[vehicle]\nground = 0.0\n",
       {"vehicle.ground = 0", "must be < 0: the ground plane lies below the pivot O"}},
      {"VehicleGroundAboveO", v + "[slewing]\n[vehicle]\nground = 0.5\n",
       {"vehicle.ground = 0.5", "must be in [-50, 0] m"}},
      {"VehicleUnknownKey", v + "[slewing]\n[vehicle]\nmass_kg = 6000.0\n",
       {"vehicle.mass_kg = 6000.0", "unknown key (known in [vehicle]: mass, cg, supports, ground, stability_factor)"}},
  };
}

// test names and failure messages show the case's id, not its bytes
void PrintTo(const BadFile& c, std::ostream* os) { *os << c.id; }

class BadScenarioFile : public Tool, public ::testing::WithParamInterface<BadFile> {};
}  // namespace

TEST_P(BadScenarioFile, IsRefusedWithExitThreeAndNoOutput) {
  const BadFile& c = GetParam();
  const Outcome r = run_file("case.toml", c.text);
  std::vector<std::string> fragments = c.fragments;
  fragments.push_back((dir_ / "case.toml").string() + ": ");  // the file comes first
  expect_refused(r, fragments);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadScenarioFile, ::testing::ValuesIn(bad_files()),
                         [](const ::testing::TestParamInfo<BadFile>& info) { return std::string(info.param.id); });

// ---------------------------------------------------------------------------------------
// bad --set overrides: named as --set, the key and the value

TEST_F(Tool, BadOverridesAreRefused) {
  const struct {
    std::vector<std::string> sets;
    std::vector<std::string> fragments;
  } cases[] = {
      {{"crane.m9=1"}, {"--set: crane.m9 = 1", "unknown key"}},
      {{"crane.m1"}, {"--set: crane.m1", "expected key=value"}},
      {{"=1"}, {"--set", "unknown key"}},
      {{"crane.m1=abc"}, {"--set: crane.m1 = abc", "expected a number"}},
      {{"crane.m1=1e400"}, {"--set: crane.m1 = 1e400", "expected a number"}},
      {{"crane.m1=-inf"}, {"--set: crane.m1 = -inf", "expected a finite number"}},
      {{"crane=5"}, {"--set: crane = 5", "unknown key"}},
      {{"solver.max_steps=5.5"}, {"--set: solver.max_steps = 5.5", "expected an integer"}},
      {{"cylinder1.spool=[[0.0, 0.0], [0.0, 1.0]]"}, {"--set: cylinder1.spool[1]", "strictly increasing"}},
      {{"name=\xff\xfe"}, {"--set: name = \\xFF\\xFE", "not valid UTF-8"}},
      {{"solver.t_end=1", "solver.output_dt=5"}, {"--set: solver.output_dt = 5", "must not exceed"}},
      {{"slewing.j0=100", "vehicle.mass=0"}, {"--set: vehicle.mass = 0", "must be in [100, 1e6] kg"}},
      {{"slewing.j0=100", "vehicle.supports=[[-1.0, -1.0], [-1.0, 1.0], [2.0, 0.0]]"},
       {"--set: vehicle.supports = [[-1, -1], [-1, 1], [2, 0]]", "counterclockwise"}},
      {{"vehicle.mass=6000"}, {": vehicle: ", "a [vehicle] table needs a [slewing] table"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.sets.front());
    std::vector<std::string> args{"run", "-o", out_.string()};
    for (const std::string& s : c.sets) args.insert(args.end(), {"--set", s});
    expect_refused(jibsim(args), c.fragments);
  }
}

// ---------------------------------------------------------------------------------------
// files that are no scenario at all

TEST_F(Tool, EmptyFileIsRefused) {
  expect_refused(run_file("empty.toml", ""), {"empty.toml: file is empty"});
}

TEST_F(Tool, BinaryFilesAreRefused) {
  // with NUL bytes: refused before parsing
  std::string bytes;
  std::mt19937 rng(6);
  for (int k = 0; k < 4096; ++k) bytes += static_cast<char>(rng() & 0xFF);
  bytes[100] = '\0';
  expect_refused(run_file("random.bin", bytes), {"random.bin: binary file (contains NUL bytes)"});

  // without NUL bytes: the parser refuses it at the first byte that is not UTF-8 text
  const std::string no_nul = "\x7f" "ELF\x02\x01\x01\xff\xfe\x03";
  expect_refused(run_file("elf.bin", no_nul), {"elf.bin: (syntax): TOML syntax error at line 1"});
}

TEST_F(Tool, HundredMegabyteFileIsRefusedWithoutReadingIt) {
  // a sparse 100 MB file: refused by its size, so quickly and in bounded memory
  const fs::path big = dir_ / "big.toml";
  {
    const int fd = ::open(big.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::ftruncate(fd, 100L * 1024 * 1024), 0);
    ::close(fd);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Outcome r = jibsim({"run", big.string(), "-o", out_.string()});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  expect_refused(r, {"big.toml: file too large (104857600 bytes; a scenario is at most 1048576 bytes)"});
  EXPECT_LT(seconds, 5.0) << "the size check must come before reading";
}

TEST_F(Tool, NonRegularFilesAreRefusedWithoutBlocking) {
  // a FIFO nobody writes to would block a reader for ever
  const fs::path fifo = dir_ / "pipe.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0) << std::strerror(errno);
  expect_refused(jibsim({"run", fifo.string(), "-o", out_.string()}), {"pipe.toml: not a regular file"});
  expect_refused(jibsim({"run", "/dev/zero", "-o", out_.string()}), {"/dev/zero: not a regular file"});
  expect_refused(jibsim({"run", dir_.string(), "-o", out_.string()}), {"not a regular file"});
}

// ---------------------------------------------------------------------------------------
// the initial pose past the toggle position (docs/VERIFICATION.md, "The toggle position")

TEST_F(Tool, InitialPosePastTheToggleIsRefused) {
  // past the toggle, dU2/d(beta - alpha) >= 0: cylinder 2's linkage works the other way
  // round and the commanded retraction drives the jib back into the toggle
  const double gamma = 1.2;  // the toggle of the paper's linkage is at 1.0224 rad
  const jibsim::Scenario paper;
  ASSERT_GT(paper_toggle_gamma(), 1.0);
  ASSERT_LT(paper_toggle_gamma(), gamma);
  ASSERT_GT(jibsim::cylinder2_kinematics(paper.crane.linkage, gamma).dU2_dgamma, 0.0);

  // validate() refuses it before a run starts (without that check the run would start
  // and end at the toggle with exit code 4), and so does the tool
  jibsim::Scenario s = paper;
  s.initial.beta = 0.9;  // -0.3 + 1.2, written so that the file holds "0.9"
  ASSERT_NEAR(s.initial.beta - s.initial.alpha, gamma, 1e-12);
  EXPECT_THROW(jibsim::validate(s, "probe"), jibsim::InputError);
  const Outcome r = run_file("past.toml", fmt_beta(s.initial.beta));
  expect_refused(r, {"past.toml: initial.beta = 0.9", "past cylinder 2's toggle position"});
}

TEST_F(Tool, MaxSamplesAboveTheLimitIsRefused) {
  // a raised solver.max_samples lets t_end / output_dt ask for more rows than memory holds:
  // 1e18 samples would end as "internal error: vector::reserve" (exit 1); validate()
  // caps max_samples, and the tool refuses the run
  jibsim::Scenario s;
  s.solver.max_samples = 9'000'000'000'000'000'000;
  s.solver.t_end = 1e15;
  EXPECT_THROW(jibsim::validate(s, "probe"), jibsim::InputError);
  const Outcome r = jibsim({"run", "-o", out_.string(), "--set", "solver.max_samples=9000000000000000000",
                            "--set", "solver.t_end=1e5"});
  expect_refused(r, {"--set: solver.max_samples = 9e+18", "must be in [1, 2e7] -"});
}

// ---------------------------------------------------------------------------------------
// output directories that cannot take the files

// a tmpfs mounted at DIR for the test (root only); unmounted when it goes
class Tmpfs {
 public:
  Tmpfs(const fs::path& dir, const std::string& options, unsigned long flags) : dir_(dir) {
    fs::create_directories(dir);
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", flags, options.c_str()) == 0;
    error_ = mounted_ ? "" : std::strerror(errno);
  }
  ~Tmpfs() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }

 private:
  fs::path dir_;
  bool mounted_ = false;
  std::string error_;
};

TEST_F(Tool, ReadOnlyOutputDirectoryIsRefused) {
  // root ignores permission bits, so a read-only file system is the reliable way
  const Tmpfs ro(dir_ / "ro", "size=64k", MS_RDONLY);
  if (!ro.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root): " << ro.error();
  out_ = dir_ / "ro";
  const Outcome r = jibsim({"run", "--set", "solver.t_end=0.1", "-o", out_.string()});
  expect_refused(r, {(dir_ / "ro").string(), "output", "not writable"});

  // a directory to be created inside it
  out_ = dir_ / "ro" / "sub";
  expect_refused(jibsim({"run", "--set", "solver.t_end=0.1", "-o", out_.string()}),
                 {"sub: output: cannot create the output directory"});
}

TEST_F(Tool, FullOutputDirectoryLeavesNoFiles) {
  // a 64 KiB file system: the trajectory of 0.5 s (about 150 KB) does not fit
  const Tmpfs full(dir_ / "full", "size=64k", 0);
  if (!full.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root): " << full.error();
  out_ = dir_ / "full";
  const Outcome r = jibsim({"run", "--set", "solver.t_end=0.5", "-o", out_.string()});
  expect_refused(r, {"trajectory.csv: output: write failed: No space left on device"});
}

TEST_F(Tool, FileSizeLimitLeavesNoFiles) {
  // RLIMIT_FSIZE makes write(2) fail with EFBIG like a full disk, without root; SIGXFSZ
  // is ignored so that the write fails instead of killing the process
  const Outcome r = jibsim({"run", "--set", "solver.t_end=0.5", "-o", out_.string()}, [] {
    signal(SIGXFSZ, SIG_IGN);
    const struct rlimit limit {64 * 1024, 64 * 1024};
    setrlimit(RLIMIT_FSIZE, &limit);
  });
  expect_refused(r, {"trajectory.csv: output: write failed: File too large"});
}

TEST_F(Tool, FailedRunKeepsTheOldOutputs) {
  // a refused run leaves the outputs of the previous run as they were
  ASSERT_EQ(jibsim({"run", "--set", "solver.t_end=0.1", "-o", out_.string()}).code, 0);
  const std::string csv = read_text(out_ / "trajectory.csv");
  const std::string json = read_text(out_ / "summary.json");
  const Outcome r = jibsim({"run", "--set", "crane.m1=-1", "-o", out_.string()});
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(read_text(out_ / "trajectory.csv"), csv);
  EXPECT_EQ(read_text(out_ / "summary.json"), json);
  EXPECT_EQ(joined(entries_of(out_)), "summary.json trajectory.csv");
}

// ---------------------------------------------------------------------------------------
// interruption: SIGTERM (SIGINT is in test_cli.cpp)

TEST_F(Tool, TerminatedRunExits143AndWritesNothing) {
  // a long free swing, terminated once it runs
  const fs::path out = out_;
  const Outcome r = jibsim(
      {"run", "-o", out.string(), "--set", "solver.t_end=20000", "--set", "solver.output_dt=0.1",
       "--set", "initial.nu=0.3", "--set", "cylinder1.spool=[[0.0, 0.0]]", "--set",
       "cylinder2.spool=[[0.0, 0.0]]", "--set", "cylinder3.spool=[[0.0, 0.0]]"},
      {}, [&out](pid_t pid) {
        // the output directory appears once the handlers are installed and the scenario read
        for (int k = 0; k < 2000 && !fs::exists(out); ++k)
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        kill(pid, SIGTERM);
      });
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal;
  EXPECT_EQ(r.code, 143) << r.err;
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  EXPECT_TRUE(entries_of(out_).empty()) << joined(entries_of(out_));
}

// ---------------------------------------------------------------------------------------
// solver faults: exit 4, the flag and the time in summary.json, a partial trajectory

struct SolverFault {
  const char* id;
  std::vector<std::string> sets;  // --set overrides that provoke it
  std::string flag;               // CVODE's flag name
  // false when the failure is a non-finite right-hand side at the start: then the first
  // row holds empty cells (the CSV's form of a non-finite value) for the accelerations
  bool finite_rows = true;
};

void PrintTo(const SolverFault& c, std::ostream* os) { *os << c.id; }

class SolverFaults : public Tool, public ::testing::WithParamInterface<SolverFault> {};

TEST_P(SolverFaults, EndWithExitFourAndAPartialTrajectory) {
  const SolverFault& c = GetParam();
  std::vector<std::string> args{"run", "-o", out_.string()};
  for (const std::string& s : c.sets) args.insert(args.end(), {"--set", s});
  const Outcome r = jibsim(args);
  ASSERT_EQ(r.code, 4) << r.err << r.out;
  EXPECT_NE(r.err.find("run ended early"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find(c.flag), std::string::npos) << r.out;

  // the status: reason, flag, time, partial
  const nlohmann::json j = nlohmann::json::parse(read_text(out_ / "summary.json"));
  const nlohmann::json& st = j.at("status");
  EXPECT_EQ(st.at("reason"), "solver_failure");
  EXPECT_EQ(st.at("cvode_flag"), c.flag);
  EXPECT_EQ(st.at("partial"), true);
  ASSERT_TRUE(st.at("t").is_number());
  const double t_fail = st.at("t").get<double>();
  EXPECT_GE(t_fail, 0.0);
  EXPECT_LT(t_fail, j.at("scenario").at("solver").at("t_end").get<double>());
  EXPECT_NE(st.at("message").get<std::string>().find("CVODE failed at t ="), std::string::npos);

  // the trajectory up to the failure: every row complete, finite, in time order, none after
  const std::string csv = read_text(out_ / "trajectory.csv");
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("time[s],", 0), 0u);
  const auto columns = std::count(line.begin(), line.end(), ',') + 1;
  long rows = 0;
  double t_prev = -1.0;
  while (std::getline(lines, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, columns);
    if (c.finite_rows) {
      // every field but those of the tip law's columns, empty in an open-loop run
      std::istringstream fields(line);
      std::string field;
      for (const jibsim::Column& col : jibsim::trajectory_columns()) {
        std::getline(fields, field, ',');
        EXPECT_EQ(field.empty(), col.tip_law_only) << col.name << " in row " << rows;
      }
    }
    EXPECT_EQ(line.find("nan"), std::string::npos);
    const double t = std::stod(line.substr(0, line.find(',')));
    EXPECT_GT(t, t_prev);
    EXPECT_LE(t, t_fail);
    t_prev = t;
  }
  EXPECT_GE(rows, 1);
  EXPECT_EQ(st.at("samples").get<long>(), rows);
  EXPECT_EQ(joined(entries_of(out_)), "summary.json trajectory.csv");
}

// values that make CVODE give up: too little work allowed between two outputs (the
// absurd magnitudes that made it fail in its other ways are refused by the plausible
// ranges: AbsurdMagnitudesAreRefusedBeforeTheSolver)
const SolverFault kSolverFaults[] = {
    {"TooMuchWork", {"solver.max_steps=5"}, "CV_TOO_MUCH_WORK"},
    {"TooMuchWorkAfterHalfASecond",
     {"solver.max_steps=20", "cylinder1.spool=[[0.0, 0.0], [0.5, 0.0], [0.6, 1.0]]",
      "cylinder2.spool=[[0.0, 0.0], [0.5, 0.0], [0.6, 1.0]]",
      "cylinder3.spool=[[0.0, 0.0], [0.5, 0.0], [0.6, 1.0]]"},
     "CV_TOO_MUCH_WORK"},
};

INSTANTIATE_TEST_SUITE_P(Catalogue, SolverFaults, ::testing::ValuesIn(kSolverFaults),
                         [](const ::testing::TestParamInfo<SolverFault>& info) { return std::string(info.param.id); });

TEST_F(Tool, AbsurdMagnitudesAreRefusedBeforeTheSolver) {
  // each of these once ended in its own CVODE failure (CV_ERR_FAILURE, CV_CONV_FAILURE,
  // CV_FIRST_RHSFUNC_ERR, CV_REPTD_RHSFUNC_ERR, CV_ILL_INPUT); now exit 3, nothing written
  for (const auto& [set, key] : {std::pair{"cylinder1.area=1e-300", "cylinder1.area"},
                                 {"solver.atol=1e-320", "solver.atol"},
                                 {"initial.nu_dot=1e200", "initial.nu_dot"},
                                 {"hydraulics.pn=1e300", "hydraulics.pn"},
                                 {"crane.g=1e300", "crane.g"}}) {
    SCOPED_TRACE(set);
    const Outcome r = jibsim({"run", "-o", out_.string(), "--set", set});
    expect_refused(r, {std::string("--set: ") + key + " = ", ": must be in ["});
  }
}

TEST_F(Tool, TrajectoryAfterHalfASecondIsKept) {
  // the failure at t = 0.5 s keeps the 501 rows before it
  std::vector<std::string> args{"run", "-o", out_.string()};
  for (const std::string& s : kSolverFaults[1].sets) args.insert(args.end(), {"--set", s});
  ASSERT_EQ(jibsim(args).code, 4);
  const nlohmann::json j = nlohmann::json::parse(read_text(out_ / "summary.json"));
  EXPECT_EQ(j.at("status").at("samples"), 501);
  EXPECT_NEAR(j.at("status").at("t").get<double>(), 0.5, 1e-6);
}

TEST_F(Tool, EarlyEndAtTheToggleIsPartialAndACompletedRunIsNot) {
  // the toggle reached during the run: exit 4, reason toggle, partial
  Outcome r = jibsim({"run", "-o", out_.string(), "--set", "initial.alpha=1.0", "--set", "initial.beta=1.9"});
  ASSERT_EQ(r.code, 4) << r.err;
  nlohmann::json st = nlohmann::json::parse(read_text(out_ / "summary.json")).at("status");
  EXPECT_EQ(st.at("reason"), "toggle");
  EXPECT_EQ(st.at("partial"), true);
  EXPECT_EQ(st.at("cvode_flag"), "");

  // a completed run is not partial
  r = jibsim({"run", "-o", out_.string(), "--set", "solver.t_end=0.1"});
  ASSERT_EQ(r.code, 0) << r.err;
  st = nlohmann::json::parse(read_text(out_ / "summary.json")).at("status");
  EXPECT_EQ(st.at("reason"), "completed");
  EXPECT_EQ(st.at("partial"), false);
}
