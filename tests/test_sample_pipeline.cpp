// test_sample_pipeline.cpp - samples built by the SamplePipeline's threads against the
// same samples built one after another by make_sample: the same bits, in order, for
// any number of workers and any ring, down to a ring so short that the capturing
// thread builds most samples itself; a run's worth of captures and a pipeline reused.
#include <gtest/gtest.h>

#include <vector>

#include "jibsim/sim/simulator.hpp"
#include "ode/make_sample.hpp"
#include "sim/sample_pipeline.hpp"
#include "sample_bits.hpp"
#include "model/segments.hpp"

namespace jibsim {
namespace {

// what the pipeline is given for one sample: a state of the paper's run, the valves
// then, and energy integrals (made up, every other sample none)
struct Input {
  double t;
  ValveStates open;
  Openings opening;
  std::array<double, kStateSize> y;
  std::array<double, 3 * EnergyFlows::kTerms> energy;
  bool has_energy;
};

std::vector<Input> inputs_of_a_run(const Scenario& s) {
  const SimulationResult r = simulate(s, {.sample_loads = false, .energy_account = false});
  std::vector<Input> in;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const Sample& x = r.samples[k];
    Input i{x.t, segment_at(s, x.t).open, scheduled_openings(s, x.t),
            {x.alpha, x.beta, x.u3, x.nu, x.alpha_dot, x.beta_dot, x.u3_dot, x.nu_dot, x.work},
            {}, k % 2 == 1};
    for (std::size_t j = 0; j < i.energy.size(); ++j) i.energy[j] = 1e3 * x.t * double(j + 1);
    in.push_back(i);
  }
  return in;
}

using test::same_bits;

TEST(SamplePipeline, BuildsTheSamplesOfMakeSampleInOrderForAnyWorkersAndRing) {
  const Scenario s = paper_scenario();
  const std::vector<Input> in = inputs_of_a_run(s);
  ASSERT_EQ(in.size(), 10001u);
  // the serial reference, after two samples already in the vector
  std::vector<Sample> serial(2, Sample{});
  for (const Input& i : in)
    serial.push_back(make_sample(s, i.open, i.opening, i.t, i.y.data(), i.has_energy ? i.energy.data() : nullptr));
  SamplePipeline pipeline;  // reused for every case
  for (const int workers : {1, 2, 4})
    for (const std::size_t ring : {std::size_t{1}, std::size_t{16}, std::size_t{100}, SamplePipeline::kRing}) {
      std::vector<Sample> out(2, Sample{});
      pipeline.start(s, nullptr, nullptr, true, out, in.size(), workers, ring);
      for (const Input& i : in)
        pipeline.capture(i.t, i.open, i.opening, i.y.data(), kStateSize, i.has_energy ? i.energy.data() : nullptr);
      EXPECT_TRUE(pipeline.full());
      pipeline.finish();
      EXPECT_FALSE(pipeline.active());
      EXPECT_TRUE(same_bits(out, serial)) << workers << " workers, ring " << ring;
    }
}

TEST(SamplePipeline, FewerCapturesThanRoomLeaveOnlyThem) {
  const Scenario s = paper_scenario();
  std::vector<Input> in = inputs_of_a_run(s);
  in.resize(700);
  std::vector<Sample> serial;
  for (const Input& i : in) serial.push_back(make_sample(s, i.open, i.opening, i.t, i.y.data(), nullptr));
  std::vector<Sample> out;
  SamplePipeline pipeline;
  pipeline.start(s, nullptr, nullptr, true, out, 5000, 3);
  for (const Input& i : in) pipeline.capture(i.t, i.open, i.opening, i.y.data(), kStateSize, nullptr);
  EXPECT_FALSE(pipeline.full());
  pipeline.finish();
  EXPECT_TRUE(same_bits(out, serial));
}

}  // namespace
}  // namespace jibsim
