#pragma once
#include <cstdint>
#include <cstring>

#include "bsp/mps2-an386/target_test_data.hpp"
#include "firmware/substructure/ground_motion_buffer.hpp"
#include "tests/safety/fault_scenarios.hpp"
// The ScenarioSetup from the test baked in by `rths export-target` (target_test_data.hpp):
// the image's configuration bytes copied into the firmware's structs, and the ground motion
// into `ground`, a writable copy (a scenario changes one sample, the random batch scales it).
// The host's reference report (tests/target-safety/) compiles the same generated source, so
// both start from the same bits.
namespace rths::safety_test {

template <class T>
void copy_baked(T& destination, const unsigned char (&bytes)[sizeof(T)]) {
  std::memcpy(&destination, bytes, sizeof(T));
}

// False if the baked ground motion does not fit `ground` (kMaxGroundMotionSamples samples).
inline bool load_baked_setup(ScenarioSetup& setup, double (&ground)[kMaxGroundMotionSamples]) {
  copy_baked(setup.rig, target::kRigConfigurationBytes);
  copy_baked(setup.emulated, target::kEmulatedRigConfigurationBytes);
  copy_baked(setup.structure, target::kStructureConfigurationBytes);
  copy_baked(setup.coefficients, target::kCoefficientImageBytes);
  if (target::kGroundAccelerationSamples > kMaxGroundMotionSamples) return false;
  for (std::uint32_t k = 0; k < target::kGroundAccelerationSamples; ++k) ground[k] = target::kGroundAcceleration[k];
  setup.ground_acceleration = ground;
  setup.ground_samples = target::kGroundAccelerationSamples;
  return true;
}

}  // namespace rths::safety_test
