#include "host-tools/design/design_command.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "host-tools/command_line/build_identity.hpp"
#include "host-tools/command_line/out_directory.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "host-tools/design/design_file.hpp"

namespace rths::host {

namespace {

struct DesignArguments {
  std::string design_path, out, image_path, report_path;
  bool json = false;
};

int design(const DesignArguments& arguments);

}  // namespace

SubcommandAction add_design_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<DesignArguments>();
  CLI::App* design_app = rths.add_subcommand("design", "H-infinity loop-shaping controller -> coefficient image (examples/designs/)");
  design_app->add_option("DESIGN.json", arguments->design_path, "the design file")->required();
  add_out_option(*design_app, arguments->out, "the coefficient image and the design report");
  design_app->add_option("--image", arguments->image_path, "the coefficient image, elsewhere than in --out")
      ->default_str("DIR/<DESIGN's stem>.rthsc");
  design_app->add_option("--report", arguments->report_path, "the JSON design report, elsewhere than in --out")
      ->default_str("DIR/<DESIGN's stem>-report.json");
  design_app->add_flag("--json", arguments->json, "print the design's summary as JSON (for scripts) instead of text");
  return [arguments] { return design(*arguments); };
}

int design_command(const std::vector<std::string>& arguments) { return run_single_subcommand(add_design_subcommand, arguments); }

namespace {

int design(const DesignArguments& arguments) {
  const std::string& design_path = arguments.design_path;
  std::string image_path = arguments.image_path, report_path = arguments.report_path;
  const std::string stem = std::filesystem::path(design_path).stem().string();
  const std::string out = out_directory_for(arguments.out, design_path);
  if (image_path.empty()) image_path = out + "/" + stem + ".rthsc";
  if (report_path.empty()) report_path = out + "/" + stem + "-report.json";

  const HInfinityDesign d = design_h_infinity_from_file(design_path);
  nlohmann::json report = design_report(d);
  report["rths_version"] = rths_version();
  report["rths_commit"] = rths_commit();
  if (arguments.image_path.empty() || arguments.report_path.empty()) std::filesystem::create_directories(out);
  // Write the report first beside, then the image; the image write is atomic (rename).
  {
    const std::string temporary = report_path + ".partial";
    std::ofstream stream(temporary);
    if (!stream) throw std::runtime_error(report_path + ": cannot create the report");
    stream << report.dump(2) << "\n";
    if (!stream) throw std::runtime_error(report_path + ": write failed");
    stream.close();
    write_coefficient_image(image_path, d.image);
    std::filesystem::rename(temporary, report_path);
  }
  if (arguments.json) {
    std::cout << nlohmann::json{{"design", design_path},
                                {"rths_version", rths_version()},
                                {"rths_commit", rths_commit()},
                                {"gamma_min", d.ncf.gamma_min},
                                {"gamma_min_sign_route", d.sign_route_gamma_min},
                                {"gamma", d.ncf.gamma},
                                {"epsilon", 1.0 / d.ncf.gamma},
                                {"controller_order", d.image.controller_order},
                                {"filter_sections", d.image.filter_sections},
                                {"discrete_gain_margin_db", d.discrete_margins.gain_margin_db},
                                {"discrete_phase_margin_deg", d.discrete_margins.phase_margin_deg},
                                {"continuous_gain_margin_db", d.continuous_margins.gain_margin_db},
                                {"continuous_phase_margin_deg", d.continuous_margins.phase_margin_deg},
                                {"image", image_path},
                                {"report", report_path}}
                     .dump(2)
              << "\n";
    return 0;
  }
  std::printf("design: %s\n", design_path.c_str());
  std::printf("gamma_min = %.4f (sign route %.4f), gamma = %.4f, epsilon = %.4f\n", d.ncf.gamma_min, d.sign_route_gamma_min,
              d.ncf.gamma, 1.0 / d.ncf.gamma);
  std::printf("riccati relative residuals: X %.2e, Z %.2e\n", d.ncf.control.relative_residual, d.ncf.filter.relative_residual);
  std::printf("orders: shaped plant %d, K_inf %d, W %d, C %d (full %d)\n", d.shaped_plant.states(), d.ncf.controller.states(),
              d.precompensator.states(), d.controller_continuous.states(), d.full_order);
  if (!d.reduction.hankel_singular_values.empty()) std::printf("balanced truncation error bound: %.3e\n", d.reduction.error_bound);
  std::printf("tustin pre-warp: %.2f Hz\n", d.prewarp_hz);
  const auto print_margins = [](const char* name, const Margins& m) {
    std::printf("%s: gain margin %.2f dB at %.2f Hz, phase margin %.2f deg at %.2f Hz, max|S| %.3f at %.2f Hz\n", name,
                m.gain_margin_db, m.phase_crossover_hz, m.phase_margin_deg, m.gain_crossover_hz, m.peak_sensitivity,
                m.peak_sensitivity_hz);
  };
  print_margins("margins (continuous)", d.continuous_margins);
  print_margins("margins (discrete, ZOH plant)", d.discrete_margins);
  std::printf("second closed-loop mode: %.2f Hz, damping ratio %.3f\n", d.second_mode.frequency_hz, d.second_mode.damping_ratio);
  const std::int8_t* states = d.image.state_exponent;
  const int order = d.image.controller_order;
  std::printf("Q31 scaling: inputs 2^%d 2^%d, output 2^%d, filter 2^%d, states 2^%d..2^%d (docs/target.md)\n",
              d.image.input_exponent[0], d.image.input_exponent[1], d.image.output_exponent, d.image.filter_exponent,
              order > 0 ? *std::min_element(states, states + order) : 0, order > 0 ? *std::max_element(states, states + order) : 0);
  std::printf("image: %s (%d states, %d filter sections)\nreport: %s\n", image_path.c_str(), d.image.controller_order,
              d.image.filter_sections, report_path.c_str());
  return 0;
}

}  // namespace
}  // namespace rths::host
