#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "host-tools/config/json_fields.hpp"
#include "host-tools/design/h_infinity_design.hpp"
#include "host-tools/design/plant_set.hpp"
// Design files (examples/designs/*.json): the H-infinity loop-shaping design's inputs, every
// choice a named field with a documented default (docs/synthesis.md). The library entry points
// other parts use:
//   design_from_file(path)        -> the coefficient image (nothing written)
//   design_h_infinity_from_file() -> the whole design (for reports and analysis)
namespace rths::host {

HInfinityDesignParameters parse_design(const JsonFields& fields);
HInfinityDesignParameters read_design_file(const std::string& path);

// Throws ConfigError naming the file and field for any bad input or infeasible design.
HInfinityDesign design_h_infinity_from_file(const std::string& path);
CoefficientImage design_from_file(const std::string& path);
// The file's "plant_set" (plant_set.hpp); `given` false when it has none.
PlantSetSpecification read_plant_set(const std::string& path);

// The robustness part of the report: every plant's real-loop figures and the worst of each.
nlohmann::json robustness_report(const Robustness& robustness, const PlantSetSpecification& set);

// The JSON report: parameters, Riccati residuals, gamma, realisations, margins, poles, responses.
nlohmann::json design_report(const HInfinityDesign& design);

}  // namespace rths::host
