#pragma once
// The thesis's design file, and its design made once per test program, for every synthesis test
// that starts from the thesis (one definition, so the files can share a unity build).
#include <string>

#include "host-tools/design/design_file.hpp"

namespace rths::host::synthesis_test {

inline const std::string kThesisDesign = std::string(RTHS_SOURCE_DIR) + "/examples/designs/thesis-hinf.json";

// Synthesised on first use and kept: the Riccati solutions are the costly part of these tests.
inline const HInfinityDesign& thesis_design() {
  static const HInfinityDesign design = design_h_infinity_from_file(kThesisDesign);
  return design;
}

}  // namespace rths::host::synthesis_test
