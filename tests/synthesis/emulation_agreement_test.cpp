// The analysis's discrete loop model against the firmware's own tick run in lockstep with the
// emulated rig (bsp/host-emu): the same history tick by tick, and the same verdict on either
// side of a predicted stability limit. This is what makes the analysis "tick-exact".
#include <gtest/gtest.h>

#include "bsp/host-emu/lockstep_emulation.hpp"
#include "host-tools/analysis/analysis_command.hpp"
#include "host-tools/config/rig_file.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/design/design_file.hpp"
#include "host-tools/design/linear_inverse_compensation.hpp"

namespace rths::host {
namespace {

const std::string kRig = std::string(RTHS_SOURCE_DIR) + "/examples/rigs/thesis-rig.json";
const StateSpace& thesis_plant() {
  static const StateSpace plant = realise({4.529e9}, {1, 577, 2.68e5, 6.28e7, 4.93e9});
  return plant;
}

// A ground-acceleration pulse (half sine, 20 ms) then free vibration.
std::vector<double> pulse(std::uint32_t ticks, double amplitude) {
  std::vector<double> a(ticks, 0.0);
  for (int k = 0; k < 20; ++k) a[k] = amplitude * std::sin(M_PI * k / 20.0);
  return a;
}

EmulationResult emulate(const PartitionedStructure& s, const CoefficientImage& image, const std::vector<double>& ground) {
  const Rig rig = read_rig_file(kRig);
  EmulationInputs inputs{};
  inputs.rig = rig.firmware;
  inputs.emulated_rig = rig.emulated;
  inputs.emulated_rig.sensors.displacement_noise_rms = 0;
  inputs.emulated_rig.sensors.force_noise_rms = 0;
  inputs.emulated_rig.specimen.mass = s.physical_mass;
  inputs.emulated_rig.specimen.damping = s.physical_damping;
  inputs.emulated_rig.specimen.stiffness = s.physical_stiffness;
  inputs.structure = one_dof_structure(s, Integrator::chen_ricles, kThesisTickRateHz);
  inputs.coefficients = image;
  inputs.ground_acceleration = ground.data();
  inputs.ground_samples = static_cast<std::uint32_t>(ground.size());
  inputs.ticks = static_cast<std::uint32_t>(ground.size());
  inputs.keep_history = true;
  return run_lockstep_emulation(inputs);
}

// d(k+1) from the linear model, for comparison with the tick's desired_displacement(k).
std::vector<double> simulate_model(const PartitionedStructure& s, const CoefficientImage& image, const std::vector<double>& ground) {
  const StateSpace loop = discrete_rths_loop(s, thesis_plant(), image, 1.0 / 1024, 0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(loop.states());
  std::vector<double> next_displacement;
  for (double ag : ground) {
    x = loop.a * x + loop.b.col(0) * ag;
    next_displacement.push_back((loop.c.row(0) * x)(0));
  }
  return next_displacement;
}

double peak(const std::vector<double>& v, std::size_t from, std::size_t to) {
  double p = 0;
  for (std::size_t i = from; i < to && i < v.size(); ++i) p = std::max(p, std::abs(v[i]));
  return p;
}

// Same history: the model and the tick agree to the converters' quantisation (16-bit DAC over
// +-10 V at 0.2 in/V: 6e-5 in a step), far below the response.
TEST(EmulationAgreement, LinearModelReproducesTheTickHistory) {
  const PartitionedStructure s = thesis_table1(5.0);
  const std::vector<double> ground = pulse(2048, 20.0);
  for (const CoefficientImage& image :
       {make_linear_inverse_image(15, 1024), design_from_file(std::string(RTHS_SOURCE_DIR) + "/examples/designs/thesis-hinf.json")}) {
    const EmulationResult emulation = emulate(s, image, ground);
    ASSERT_EQ(emulation.status, Status::ok);
    const std::vector<double> model = simulate_model(s, image, ground);
    const double scale = peak(model, 0, model.size());
    ASSERT_GT(scale, 1e-3);
    double worst = 0;
    for (std::size_t k = 0; k < emulation.history.size(); ++k)
      worst = std::max(worst, std::abs(double(emulation.history[k].desired_displacement) - model[k]));
    EXPECT_LT(worst, 0.01 * scale) << "strategy " << image.strategy;
  }
}

// Either side of the analysis's limit: a stable prediction decays in the emulation, an unstable
// one grows (or trips the rig's safety supervisor).
void expect_verdicts_match(const CoefficientImage& image, double stable_hz, double unstable_hz) {
  for (double hz : {stable_hz, unstable_hz}) {
    const PartitionedStructure s = thesis_table1(hz);
    const bool predicted_stable = spectral_radius(discrete_rths_loop(s, thesis_plant(), image, 1.0 / 1024, 0).a) < 1;
    EXPECT_EQ(predicted_stable, hz == stable_hz) << hz << " Hz: the analysis itself moved";
    const std::vector<double> ground = pulse(8 * 1024, 5.0);
    const EmulationResult emulation = emulate(s, image, ground);
    ASSERT_EQ(emulation.status, Status::ok);
    std::vector<double> desired;
    for (const TickRecord& r : emulation.history) desired.push_back(r.desired_displacement);
    const double early = peak(desired, 0, 1024), late = peak(desired, desired.size() - 1024, desired.size());
    const bool tripped = emulation.summary.final_safety_state != SafetyState::running;
    const bool emulation_stable = !tripped && late < 0.5 * early;
    EXPECT_EQ(emulation_stable, predicted_stable) << hz << " Hz: early peak " << early << ", late peak " << late
                                                  << (tripped ? ", tripped" : "");
  }
}

TEST(EmulationAgreement, InverseCompensationLimitIsWhereTheEmulationTurnsUnstable) {
  AnalysisSetup setup = read_analysis_file(std::string(RTHS_SOURCE_DIR) + "/examples/designs/thesis-analysis.json");
  const CoefficientImage image = make_linear_inverse_image(15, 1024);
  const StabilityLimit limit = stability_limit({1.0, 45.0}, {true, false}, [&](double hz) {
    return spectral_radius(discrete_rths_loop(thesis_table1(hz), thesis_plant(), image, 1.0 / 1024, 0).a) < 1;
  });
  expect_verdicts_match(image, limit.refined_hz - 0.8, limit.refined_hz + 0.8);
}

TEST(EmulationAgreement, HInfinityLimitIsWhereTheEmulationTurnsUnstable) {
  const CoefficientImage image = design_from_file(std::string(RTHS_SOURCE_DIR) + "/examples/designs/thesis-hinf.json");
  const StabilityLimit limit = stability_limit({1.0, 49.0}, {true, false}, [&](double hz) {
    return spectral_radius(discrete_rths_loop(thesis_table1(hz), thesis_plant(), image, 1.0 / 1024, 0).a) < 1;
  });
  ASSERT_FALSE(std::isnan(limit.refined_hz));
  expect_verdicts_match(image, limit.refined_hz - 1.5, limit.refined_hz + 1.5);
}

}  // namespace
}  // namespace rths::host
