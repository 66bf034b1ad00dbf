#pragma once
#include <string>
#include <vector>

#include "firmware/coefficients/coefficient_image.hpp"
#include "host-tools/analysis/analysis_file.hpp"
// The thesis's coefficient sets and a run of any controller class over an input sequence
// (output, then commit: as the tick calls them).
namespace rths::fixed_point_test {

// Every strategy of the thesis analysis file (inner loop, linear inverse, both feed-forward
// readings, H-infinity), each image as the host tool exports it.
inline std::vector<host::StrategyModel> thesis_strategies() {
  const host::AnalysisSetup setup = host::read_analysis_file(std::string(RTHS_SOURCE_DIR) + "/examples/designs/thesis-analysis.json");
  std::vector<host::StrategyModel> models;
  for (const host::AnalysisStrategy& s : setup.strategies) models.push_back(s.model);
  return models;
}

// The controller's command for the input sequences; `controller` is configured here.
template <class Controller>
std::vector<double> controller_response(Controller& controller, const CoefficientImage& image,
                                        const std::vector<double>& desired, const std::vector<double>& measured) {
  controller.configure(image);
  std::vector<double> command(desired.size());
  for (std::size_t k = 0; k < desired.size(); ++k) {
    command[k] = double(controller.output(desired[k], measured[k]));
    controller.commit(desired[k], measured[k]);
  }
  return command;
}

template <class Controller>
std::vector<double> controller_response(const CoefficientImage& image, const std::vector<double>& desired,
                                        const std::vector<double>& measured) {
  Controller controller;
  return controller_response(controller, image, desired, measured);
}

}  // namespace rths::fixed_point_test
