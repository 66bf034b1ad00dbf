#pragma once
#include <cstdint>

#include "bsp/specimen/emulated_rig.hpp"
#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/signal/tracking_arithmetic.hpp"
#include "firmware/substructure/structure_configuration.hpp"
#include "firmware/tick/rig_configuration.hpp"
// The RTHS test compiled into the image: written by the host tool
// (`rths export-target TEST.json OUT.cpp`, host-tools/export_target/) from the same test file
// that `rths run` reads, so that the QEMU run and the host-emulation run start from the same
// bits. The configurations are the host's objects byte for byte (both ABIs lay these plain
// structs out alike; the generated file checks the sizes), the ground motion is hex-float
// literals. The definitions live in the generated source of the build directory.
namespace rths::target {

extern const unsigned char kRigConfigurationBytes[sizeof(RigConfiguration)];
extern const unsigned char kEmulatedRigConfigurationBytes[sizeof(EmulatedRigConfiguration)];
extern const unsigned char kStructureConfigurationBytes[sizeof(StructureConfiguration)];
extern const unsigned char kCoefficientImageBytes[sizeof(CoefficientImage)];

extern const double kGroundAcceleration[];  // on the tick grid, structure units
extern const std::uint32_t kGroundAccelerationSamples;
extern const std::uint32_t kTestTicks;  // ticks the run lasts
// The filter's and controller's arithmetic the test asks for: the image refuses to run a test
// made for another build (its host comparison would be of a different computation).
extern const ControllerArithmetic kControllerArithmetic;

// The lines `rths run` prints before "ticks:" (test name, structure, controller, ground motion),
// formatted by the host tool; the image prints them unchanged.
extern const char* const kSummaryHeaderLines[];
extern const int kSummaryHeaderLineCount;

}  // namespace rths::target
