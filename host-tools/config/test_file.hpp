#pragma once
#include <optional>
#include <string>
#include <vector>

#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/signal/tracking_arithmetic.hpp"
#include "firmware/substructure/structure_configuration.hpp"
#include "host-tools/config/mdof_partition.hpp"
#include "host-tools/config/rig_file.hpp"
#include "host-tools/config/thesis_table1.hpp"
// A test file (examples/tests/*.json): one RTHS test. The structure and its partition, the
// controller image, the ground motion and its scale, the rig, the duration. Everything is read
// and checked before anything runs; paths are relative to the test file.
namespace rths::host {

struct TestSetup {
  std::string file;
  std::string name;
  PartitionedStructure partition;  // 1-DOF view of the structure (reference and parts); for an
                                   // MDOF partition: its first mode, the numerical part's
                                   // diagonal at the actuated DOF and the specimen
  std::optional<MdofPartition> mdof;  // "recipe": "mdof"
  StructureConfiguration structure;
  CoefficientImage coefficients;
  ControllerArithmetic controller_arithmetic = ControllerArithmetic::floating_point;
  std::string controller_description;
  Rig rig;
  std::string ground_motion_file;
  double ground_motion_scale;            // factor on the record (in g)
  std::vector<double> ground_acceleration;  // on the tick grid, structure units
  std::uint32_t ticks;
  std::uint32_t rate_hz() const { return rig.firmware.tick_rate_hz; }
};

// The longest test a file may ask for: an hour (the history of a run is kept in memory, some
// 100 bytes a tick).
inline constexpr std::uint32_t kMostTestSeconds = 3600;

TestSetup read_test_file(const std::string& path);

// The ground-motion samples a run of the test reads: up to tick `ticks` (the last tick's
// Newmark step looks one sample ahead), the rest of the record never reaches the tick. What the
// tick's buffer holds and the target image carries; parse_test refuses a test that needs more
// than the buffer's kMaxGroundMotionSamples.
std::uint32_t ground_samples_used(const TestSetup& setup);

// The firmware's structure for a 1-DOF partition: the numerical part integrated by the tick,
// the physical part's damping and stiffness as the integrator's estimates, one actuator.
// The numerical mass must be positive (parse_test says so for a file).
StructureConfiguration one_dof_structure(const PartitionedStructure& structure, Integrator integrator,
                                         std::uint32_t rate_hz);

// The same from JSON already in memory (sweeps build their cases this way); `path` names the
// source in errors and anchors relative paths.
TestSetup parse_test(const nlohmann::json& json, const std::string& path);

}  // namespace rths::host
