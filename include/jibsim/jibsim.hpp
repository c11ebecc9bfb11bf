// jibsim.hpp - the whole public API of jibsim in one include, for programs that
// embed the simulator (examples/cpp):
//   scenario and crane parameters -> simulate -> samples and measures -> writers.
// Each header below is self-contained; include the single ones to compile less.
// The installed-package test checks that this list names every public header.
#pragma once

// the model: parameters, kinematics, mechanics, drives, loads
#include "jibsim/crane.hpp"
#include "jibsim/crane_pose.hpp"
#include "jibsim/dynamics.hpp"
#include "jibsim/hydraulics.hpp"
#include "jibsim/linkage.hpp"
#include "jibsim/loads.hpp"

// a case and its run
#include "jibsim/error.hpp"
#include "jibsim/plausible_ranges.hpp"
#include "jibsim/scenario.hpp"
#include "jibsim/simulate.hpp"
#include "jibsim/simulator.hpp"
#include "jibsim/control.hpp"
#include "jibsim/control_laws.hpp"
#include "jibsim/control_settings.hpp"
#include "jibsim/measures.hpp"
#include "jibsim/metrics.hpp"

// the studies built on runs
#include "jibsim/calibrate.hpp"
#include "jibsim/charts.hpp"
#include "jibsim/optimize.hpp"
#include "jibsim/study.hpp"
#include "jibsim/sweep.hpp"
#include "jibsim/target_move.hpp"

// files: scenario and problem files in, results out
#include "jibsim/io/calibrate_output.hpp"
#include "jibsim/io/optimize_output.hpp"
#include "jibsim/io/problem_toml.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/io/study_output.hpp"
#include "jibsim/io/text.hpp"
#include "jibsim/io/writers.hpp"
