#include "host-tools/arithmetic/arithmetic_command.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "host-tools/arithmetic/arithmetic_comparison.hpp"
#include "host-tools/command_line/exit_status.hpp"
#include "host-tools/command_line/out_directory.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "host-tools/design/design_file.hpp"

namespace rths::host {
namespace {

// The thresholds of tests/fixed-point (docs/target.md, "Fixed-point build").
constexpr double kQ31MinimumSnrDb = 100.0;
constexpr double kFloatMinimumSnrDb = 75.0;

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

nlohmann::json print_and_report(const char* part, const char* arithmetic, const ArithmeticComparison& c, double threshold) {
  std::printf("%s, %s: step SNR %.1f dB\n", part, arithmetic, c.step_snr_db);
  nlohmann::json frequencies = nlohmann::json::array();
  for (const FrequencyComparison& f : c.frequencies) {
    std::printf("  %6.1f Hz  SNR %6.1f dB  gain error %+.2e dB  phase error %+.2e deg\n", f.frequency_hz, f.snr_db,
                f.gain_error_db, f.phase_error_degrees);
    frequencies.push_back({{"frequency_hz", f.frequency_hz},
                           {"snr_db", f.snr_db},
                           {"gain_error_db", f.gain_error_db},
                           {"phase_error_degrees", f.phase_error_degrees}});
  }
  const bool meets = c.worst_snr_db() >= threshold;
  std::printf("  worst SNR %.1f dB (threshold %.0f dB): %s\n", c.worst_snr_db(), threshold, meets ? "meets it" : "BELOW");
  return {{"part", part},
          {"arithmetic", arithmetic},
          {"step_snr_db", c.step_snr_db},
          {"worst_snr_db", c.worst_snr_db()},
          {"threshold_db", threshold},
          {"meets_threshold", meets},
          {"frequencies", frequencies}};
}

struct ArithmeticArguments {
  std::string source, out, report_path;
};

int compare_arithmetic(const ArithmeticArguments& arguments);

}  // namespace

SubcommandAction add_arithmetic_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<ArithmeticArguments>();
  CLI::App* arithmetic_app =
      rths.add_subcommand("arithmetic", "the set's controller and filter in Q31 and float vs double (SNR); exit 3 when Q31 is below the threshold");
  arithmetic_app->add_option("SET", arguments->source, "a design file (DESIGN.json, designed on the spot) or a coefficient image")
      ->required();
  add_out_option(*arithmetic_app, arguments->out, "arithmetic.json, the comparison");
  arithmetic_app->add_option("--report", arguments->report_path, "the comparison's JSON, elsewhere than in --out")
      ->default_str("DIR/arithmetic.json");
  return [arguments] { return compare_arithmetic(*arguments); };
}

int arithmetic_command(const std::vector<std::string>& arguments) {
  return run_single_subcommand(add_arithmetic_subcommand, arguments);
}

namespace {

int compare_arithmetic(const ArithmeticArguments& arguments) {
  const std::string& source = arguments.source;
  const std::string out = out_directory_for(arguments.out, arguments.source);
  const std::string report_path = arguments.report_path.empty() ? out + "/arithmetic.json" : arguments.report_path;
  // A design file is designed on the spot; anything else is read as an image file.
  const CoefficientImage image = ends_with(source, ".json") ? design_from_file(source) : read_coefficient_image(source);
  if (!(image.flags & kFlagFixedPointScaled))
    throw std::runtime_error(source + ": the set has no Q31 scaling (export it again with `rths design`)");

  std::printf("coefficient set: %s (%s, %d states, %d filter sections)\n", source.c_str(),
              strategy_name(static_cast<TrackingStrategy>(image.strategy)), image.controller_order, image.filter_sections);
  nlohmann::json report = nlohmann::json::array();
  bool q31_meets = true;
  const auto compare_part = [&](ComparedPart part, const char* name) {
    const ArithmeticComparison q31 = compare_with_double(image, part, ComparedArithmetic::q31);
    const ArithmeticComparison single = compare_with_double(image, part, ComparedArithmetic::single_precision);
    report.push_back(print_and_report(name, "q31", q31, kQ31MinimumSnrDb));
    report.push_back(print_and_report(name, "float", single, kFloatMinimumSnrDb));
    q31_meets = q31_meets && q31.worst_snr_db() >= kQ31MinimumSnrDb;
  };
  compare_part(ComparedPart::controller, "controller");
  if (image.filter_sections > 0) compare_part(ComparedPart::feedback_filter, "feedback filter");

  {
    if (arguments.report_path.empty()) std::filesystem::create_directories(out);
    std::ofstream stream(report_path);
    if (!stream) throw std::runtime_error(report_path + ": cannot create the report");
    stream << report.dump(2) << "\n";
    if (!stream) throw std::runtime_error(report_path + ": write failed");
    std::printf("report: %s\n", report_path.c_str());
  }
  std::printf("Q31 image: %s\n", q31_meets ? "the set meets the thresholds" : "the set is BELOW the threshold: not for the Q31 image as it is");
  return q31_meets ? kExitOk : kExitBelowThreshold;
}

}  // namespace
}  // namespace rths::host
