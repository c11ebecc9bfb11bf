// jibsim.hpp - the whole public API of jibsim in one include, for programs that
// embed the simulator (examples/cpp), layer by layer (docs/ARCHITECTURE.md):
//   scenario and crane parameters -> simulate -> samples and measures -> writers.
// Each header below is self-contained; include the single ones to compile less.
// The installed-package test checks that this list names every public header.
#pragma once

// errors and text helpers
#include "jibsim/util/error.hpp"
#include "jibsim/util/text.hpp"

// the model: parameters, kinematics, mechanics, drives, loads, the scenario and its keys
#include "jibsim/model/control_settings.hpp"
#include "jibsim/model/crane.hpp"
#include "jibsim/model/crane_pose.hpp"
#include "jibsim/model/dynamics.hpp"
#include "jibsim/model/hydraulics.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/model/load_sensing.hpp"
#include "jibsim/model/loads.hpp"
#include "jibsim/model/plausible_ranges.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/model/scenario_keys.hpp"
#include "jibsim/model/slewing.hpp"
#include "jibsim/model/stability.hpp"
#include "jibsim/model/target_move.hpp"

// the state and the outputs of one state
#include "jibsim/ode/sample.hpp"

// the named measures and the trajectory columns
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/measures.hpp"
#include "jibsim/measures/paper_table.hpp"

// the run: the Simulator, simulate, control
#include "jibsim/sim/control.hpp"
#include "jibsim/sim/control_laws.hpp"
#include "jibsim/sim/simulator.hpp"

// the studies built on runs
#include "jibsim/studies/calibrate.hpp"
#include "jibsim/studies/charts.hpp"
#include "jibsim/studies/optimize.hpp"
#include "jibsim/studies/study.hpp"
#include "jibsim/studies/sweep.hpp"

// files: scenario and problem files in, results out
#include "jibsim/io/calibrate_output.hpp"
#include "jibsim/io/optimize_output.hpp"
#include "jibsim/io/problem_toml.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/io/sweep_shard.hpp"
#include "jibsim/io/writers.hpp"

// the HTML report and its figures
#include "jibsim/report/chart_output.hpp"
#include "jibsim/report/chart_report.hpp"
#include "jibsim/report/external_program.hpp"
#include "jibsim/report/report.hpp"
#include "jibsim/report/report_data.hpp"
#include "jibsim/report/report_figures.hpp"
#include "jibsim/report/report_tables.hpp"
#include "jibsim/report/study_output.hpp"
