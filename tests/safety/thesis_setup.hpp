#pragma once
#include <memory>
#include <string>
#include <vector>

#include "bsp/host-emu/host_board.hpp"
#include "firmware/safety/anti_windup.hpp"
#include "firmware/tick/control_tick.hpp"
#include "host-tools/config/test_file.hpp"
#include "tests/safety/fault_scenarios.hpp"
// Host side of the safety tests: the thesis's worst case (w = 5 Hz, El Centro x 0.1, the
// thesis rig and its limits) as a ScenarioSetup, and a tick + rig + fault board to run it on.
namespace rths::safety_test {

inline std::string source_path(const std::string& relative) { return std::string(RTHS_SOURCE_DIR) + "/" + relative; }

struct HostSetup {
  host::TestSetup test;
  std::vector<double> ground;
  ScenarioSetup scenario{};
};

// The thesis's worst case with the four controllers the safety suite runs everything on: the
// lab's H-infinity design (the default: what the lab runs, and the thesis's worst case), the
// linear inverse compensation (feed-forward only: x_c does not depend on x_m), the H-infinity
// design with the adaptive amplitude and lead stage (issue 14: every fault's path to the DAC also
// through a reference that adapts), and the robust feedback with the split stage (a second pair
// for the band at the mode, kFlagAdaptiveModeBand) on a rig whose DAC the firmware noise-shapes
// (examples/rigs/thesis-rig-dac-shaped.json: every fault's path to a DAC that carries its rounding).
inline constexpr const char* kThesisTestFiles[] = {"examples/tests/thesis-worst-case-5hz.json",
                                                   "examples/tests/thesis-linear-inverse-5hz.json",
                                                   "examples/tests/thesis-adaptive-5hz.json",
                                                   "examples/tests/thesis-mode-band-5hz.json"};
inline constexpr const char* kThesisControllerNames[] = {"HInfinity", "LinearInverse", "Adaptive", "ModeBand"};
inline constexpr int kThesisTestFileCount = int(sizeof(kThesisTestFiles) / sizeof(kThesisTestFiles[0]));

// A test name for (test file, fault scenario): "HInfinity_LVDT_stuck".
inline std::string scenario_case_name(int file, int scenario) {
  std::string name = kFaultScenarios[scenario].name;
  for (char& c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) c = '_';
  return std::string(kThesisControllerNames[file]) + "_" + name;
}

inline std::unique_ptr<HostSetup> thesis_setup(const std::string& test_file = kThesisTestFiles[0]) {
  auto setup = std::make_unique<HostSetup>();
  setup->test = host::read_test_file(source_path(test_file));
  setup->ground = setup->test.ground_acceleration;
  setup->scenario.rig = setup->test.rig.firmware;
  setup->scenario.emulated = setup->test.rig.emulated;
  setup->scenario.structure = setup->test.structure;
  setup->scenario.coefficients = setup->test.coefficients;
  setup->scenario.ground_acceleration = setup->ground.data();
  setup->scenario.ground_samples = static_cast<std::uint32_t>(setup->ground.size());
  return setup;
}

// Whether the controller's command depends on the measured displacement (a feedback
// controller follows a wrong LVDT reading with the actuator): the firmware's own test.
inline bool has_displacement_feedback(const CoefficientImage& image) { return feeds_back_displacement(image); }

// The tick and its board. The board's 512 KiB ground-motion buffer is on the heap here.
// `Arithmetic`: the filter's and controller's (the build's floating point, or Q31 as the
// fixed-point image runs them).
template <class Arithmetic = BuildArithmetic>
struct Bench {
  explicit Bench(const RigConfiguration& rig)
      : board(emulated_rig, units_per_count(rig.displacement_sensor), units_per_count(rig.force_sensor)),
        ground_motion(std::make_unique<GroundMotionBuffer>()),
        tick(std::make_unique<ControlTick<FaultBoard, Arithmetic>>(board, *ground_motion)) {}
  // Configures the rig and the tick for `setup` and loads its ground motion; stops at the
  // first refusal.
  Status start(const ScenarioSetup& setup) {
    Status status = emulated_rig.configure(setup.emulated);
    if (status == Status::ok) status = tick->configure(setup.rig, setup.structure, setup.coefficients);
    if (status == Status::ok) status = tick->ground_motion().load(setup.ground_acceleration, setup.ground_samples);
    return status;
  }
  static double units_per_count(const ChannelCalibration& calibration) {
    return calibration.units_per_volt * kAdcFullScaleVolts / double(1 << (kAdcBits - 1));
  }
  EmulatedRig emulated_rig;
  FaultBoard board;
  std::unique_ptr<GroundMotionBuffer> ground_motion;
  std::unique_ptr<ControlTick<FaultBoard, Arithmetic>> tick;
};

}  // namespace rths::safety_test
