#pragma once
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "host-tools/analysis/rths_analysis.hpp"
#include "host-tools/design/h_infinity_design.hpp"
// Analysis files (examples/designs/*-analysis.json): the plant in the loop, the structure
// (explicit parts or the thesis's Table 1 recipe over a sweep of w), the strategies to compare
// and the loop's latency. Paths are relative to the file. Every field is checked before
// anything is computed; see docs/synthesis.md for the format.
namespace rths::host {

struct AnalysisStrategy {
  StrategyModel model;
  std::string description;
  std::optional<HInfinityDesign> design;  // when designed from a design file
};

struct AnalysisSetup {
  std::string file;
  std::string name;
  double sample_rate_hz = 1024;
  StateSpace plant;
  Polynomial plant_numerator, plant_denominator;
  std::string plant_source;  // the rig file when "plant" names one ("rig"), else empty
  double plant_proportional_gain = NAN;  // "proportional_gain" of such a plant, else NAN
  bool sweep = false;                 // thesis_table1 over sweep_hz, else one explicit structure
  double physical_damping = kThesisPhysicalDamping;
  std::vector<double> sweep_hz;
  PartitionedStructure explicit_structure{};
  int io_latency_ticks = 0;
  double transfer_plot_hz = 8;        // w of the thesis's Figure 9
  bool plots = true;
  std::vector<AnalysisStrategy> strategies;
  // "accuracy_test" (optional, issue 14): a test file whose ground-motion record and duration
  // drive the predicted RTHS error of every strategy at every w (rths_error_prediction.hpp),
  // printed beside the floor of the tick for the same record. The prediction is linear, so the
  // record's scale does not change the normalised error.
  std::string accuracy_test_file;                 // empty: no prediction
  std::vector<double> accuracy_ground_acceleration;  // on the tick grid
  std::size_t accuracy_ticks = 0;
  // "recipe": "mdof": the partition and the swept parameter ("frequency_scale" or
  // "specimen_stiffness_ratio", see scaled_partition) with its values.
  std::optional<MdofPartition> mdof;
  std::string sweep_parameter;
  std::vector<double> sweep_values;

  PartitionedStructure structure_at(double hz) const;
  MdofPartition mdof_at(double value) const;
};

AnalysisSetup read_analysis_file(const std::string& path);

}  // namespace rths::host
