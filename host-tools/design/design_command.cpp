#include "host-tools/design/design_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <CLI/CLI.hpp>

#include "host-tools/command_line/build_identity.hpp"
#include "host-tools/command_line/out_directory.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "host-tools/design/controller_export.hpp"
#include "firmware/signal/mode_weighting.hpp"
#include "host-tools/design/design_file.hpp"

namespace rths::host {

// The reference path (issue 14): what P inverts, what it leaves, and the tracking T P it gives
// against the one-tick target.
void print_reference_path(const HInfinityDesign& d) {
  const ReferencePrefilter& r = d.reference_prefilter;
  std::printf("reference path: P inverts T (order %d) towards z^-%d; not inverted:", r.tracking.states(), r.delay_ticks);
  for (const auto& z : r.not_inverted) std::printf(" z = %.4f%+.4fi", z.real(), z.imag());
  std::printf("; phase-matching FIR");
  for (double h : r.fir) std::printf(" %.5f", h);
  std::printf("; P order %d (exact %d, truncation bound %.3g)\n", r.used.states(), r.exact.states(), r.reduction_error_bound);
  const double period = 1.0 / d.parameters.sample_rate_hz;
  std::printf("tracking x_m/x_d, without -> with P (delay beyond the %d-tick target):", r.delay_ticks);
  for (double hz : {1.0, 5.0, 10.0, 30.0, 70.0}) {
    const std::complex<double> z = std::polar(1.0, 2 * M_PI * hz * period);
    const auto t = siso_response(r.tracking, z), tp = t * siso_response(r.used, z), shift = std::pow(z, r.delay_ticks);
    std::printf(" %g Hz %.3f/%.3f ms -> %.4f/%.3f ms;", hz, std::abs(t), -1e3 * std::arg(t * shift) / (2 * M_PI * hz), std::abs(tp),
                -1e3 * std::arg(tp * shift) / (2 * M_PI * hz));
  }
  std::printf("\n");
}

void print_real_loop(const HInfinityDesign& d) {
  const RealLoopRequirements& q = d.parameters.requirements;
  std::printf("real loop (plant ZOH at %g Hz, %d extra latency ticks, image filter and controller): %s\n",
              d.parameters.sample_rate_hz, q.io_latency_ticks, real_loop_summary(d.real_loop).c_str());
  std::printf("real loop requirements: GM >= %.2f dB, PM >= %.2f deg, closed-loop damping >= %.4f: %s\n",
              q.minimum_gain_margin_db, q.minimum_phase_margin_deg, q.minimum_closed_loop_damping,
              d.violations.empty() ? "met" : "NOT MET");
}

namespace {

void write_text_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".partial";
  {
    std::ofstream stream(temporary);
    if (!stream) throw std::runtime_error(path + ": cannot create the export");
    stream << text;
    if (!stream) throw std::runtime_error(path + ": write failed");
  }
  std::filesystem::rename(temporary, path);
}

void print_robustness(const Robustness& r, const PlantSetSpecification& set) {
  std::printf("plant set: %zu plants (nominal first; %ld seeded draws, seed %llu); %zu unstable, %zu below the requirements\n",
              r.cases.size(), set.draws, static_cast<unsigned long long>(set.seed), r.unstable, r.failing);
  const std::size_t shown = std::min<std::size_t>(r.cases.size(), 40);
  for (std::size_t i = 0; i < shown; ++i) {
    const PlantCaseResult& c = r.cases[i];
    const RealLoopMargins& m = c.loop.margins;
    std::printf("  %-28s %s GM %6.2f dB  PM %6.2f deg  delay margin %6.3f ms  max|S| %5.2f  radius %.5f  lightest %.1f Hz/%.4f",
                c.plant.name.c_str(), c.loop.stable() ? "stable  " : "UNSTABLE", m.gain_margin_db, m.phase_margin_deg,
                m.delay_margin_s * 1e3, m.peak_sensitivity, c.loop.spectral_radius, c.loop.lightest_mode.frequency_hz,
                c.loop.lightest_mode.damping_ratio);
    if (set.structure) std::printf("  RTHS stable to %.2f Hz", c.limit.unstable_at_first ? 0.0 : c.limit.refined_hz);
    std::printf("\n");
  }
  if (shown < r.cases.size()) std::printf("  ... %zu more in the report\n", r.cases.size() - shown);
  const auto name = [&](std::size_t i) { return r.cases[i].plant.name.c_str(); };
  // An unstable plant is the worst on every margin; its margins mean nothing, so say so.
  const auto figure = [&](std::size_t i, double value, const char* format) {
    char text[64];
    if (!r.cases[i].loop.stable()) return std::string("UNSTABLE");
    std::snprintf(text, sizeof text, format, value);
    return std::string(text);
  };
  std::printf("worst case: GM %s (%s), PM %s (%s), delay margin %s (%s), closed-loop damping %.4f (%s), spectral radius %.6f (%s)\n",
              figure(r.worst_gain_margin, r.cases[r.worst_gain_margin].loop.margins.gain_margin_db, "%.2f dB").c_str(),
              name(r.worst_gain_margin),
              figure(r.worst_phase_margin, r.cases[r.worst_phase_margin].loop.margins.phase_margin_deg, "%.2f deg").c_str(),
              name(r.worst_phase_margin),
              figure(r.worst_delay_margin, r.cases[r.worst_delay_margin].loop.margins.delay_margin_s * 1e3, "%.3f ms").c_str(),
              name(r.worst_delay_margin), r.cases[r.worst_damping].loop.lightest_mode.damping_ratio, name(r.worst_damping),
              r.cases[r.worst_spectral_radius].loop.spectral_radius, name(r.worst_spectral_radius));
  if (set.structure) {
    const StabilityLimit& l = r.cases[r.worst_limit].limit;
    const StabilityLimit& n = r.cases[0].limit;
    std::printf("RTHS stability limit (thesis Table 1 partition, tick-exact): nominal %.2f Hz, worst %.2f Hz (%s)\n",
                n.unstable_at_first ? 0.0 : n.refined_hz, l.unstable_at_first ? 0.0 : l.refined_hz, name(r.worst_limit));
  }
}

struct DesignArguments {
  std::string design_path, out, image_path, report_path, export_stem;
  bool force = false;
  bool json = false;
};

int design(const DesignArguments& arguments);
void print_design(const HInfinityDesign& d, const std::string& design_path, const PlantSetSpecification& set,
                  const Robustness& robustness);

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
  design_app->add_option("--export", arguments->export_stem,
                         "also write the combined 2-input controller as STEM.json and STEM.m (Octave/MATLAB)")
      ->default_str("none");
  design_app->add_flag("--force", arguments->force, "write the image even when the real loop misses the file's requirements");
  design_app->add_flag("--json", arguments->json, "print the design's summary as JSON (for scripts) instead of text");
  return [arguments] { return design(*arguments); };
}

int design_command(const std::vector<std::string>& arguments) { return run_single_subcommand(add_design_subcommand, arguments); }

namespace {

int design(const DesignArguments& arguments) {
  const std::string& design_path = arguments.design_path;
  std::string image_path = arguments.image_path, report_path = arguments.report_path;
  const std::string& export_stem = arguments.export_stem;
  const bool force = arguments.force;
  const std::string stem = std::filesystem::path(design_path).stem().string();
  const std::string out = out_directory_for(arguments.out, design_path);
  if (image_path.empty()) image_path = out + "/" + stem + ".rthsc";
  if (report_path.empty()) report_path = out + "/" + stem + "-report.json";

  const HInfinityDesign d = design_h_infinity_from_file(design_path);
  const PlantSetSpecification set = read_plant_set(design_path);
  Robustness robustness;
  if (set.given) robustness = assess_robustness(d, set);
  // With --json, stdout carries one JSON document; the text goes nowhere (the report has it all).
  if (!arguments.json) print_design(d, design_path, set, robustness);
  if (!d.violations.empty()) {
    for (const std::string& v : d.violations) std::fprintf(stderr, "rths design: %s: %s\n", design_path.c_str(), v.c_str());
    if (!force) {
      std::fprintf(stderr, "rths design: %s: refused, no image written (the file's real_loop fields set the minimums; "
                           "--force writes the image anyway)\n", design_path.c_str());
      return 3;
    }
    std::fprintf(stderr, "rths design: --force: writing the image although the real loop does not meet the requirements\n");
  }
  nlohmann::json report = design_report(d);
  if (set.given) report["robustness"] = robustness_report(robustness, set);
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
  if (!export_stem.empty()) {
    write_text_atomically(export_stem + ".json",
                          controller_export_json(d.image, d.parameters.displacement_unit, design_path).dump(2) + "\n");
    write_text_atomically(export_stem + ".m", controller_export_octave(d.image, d.parameters.displacement_unit, design_path));
    if (!arguments.json) std::printf("controller export: %s.json, %s.m\n", export_stem.c_str(), export_stem.c_str());
  }
  if (arguments.json) {
    nlohmann::json summary{{"design", design_path},
                           {"rths_version", rths_version()},
                           {"rths_commit", rths_commit()},
                           {"gamma_min", d.ncf.gamma_min},
                           {"gamma_min_sign_route", d.sign_route_gamma_min},
                           {"gamma", d.ncf.gamma},
                           {"epsilon", 1.0 / d.ncf.gamma},
                           {"controller_order", d.image.controller_order},
                           {"filter_sections", d.image.filter_sections},
                           {"continuous_gain_margin_db", d.continuous_margins.gain_margin_db},
                           {"continuous_phase_margin_deg", d.continuous_margins.phase_margin_deg},
                           {"real_loop_requirements_met", d.violations.empty()},
                           {"image", image_path},
                           {"report", report_path}};
    if (!export_stem.empty()) summary["export"] = export_stem;
    std::cout << summary.dump(2) << "\n";
    return 0;
  }
  std::printf("image: %s (%d states, %d filter sections)\nreport: %s\n", image_path.c_str(), d.image.controller_order,
              d.image.filter_sections, report_path.c_str());
  return 0;
}

void print_design(const HInfinityDesign& d, const std::string& design_path, const PlantSetSpecification& set,
                  const Robustness& robustness) {
  std::printf("design: %s\n", design_path.c_str());
  char sign_route[48] = "sign route did not converge";
  if (std::isfinite(d.sign_route_gamma_min)) std::snprintf(sign_route, sizeof sign_route, "sign route %.4f", d.sign_route_gamma_min);
  std::printf("gamma_min = %.4f (%s), gamma = %.4f, epsilon = %.4f\n", d.ncf.gamma_min, sign_route, d.ncf.gamma,
              1.0 / d.ncf.gamma);
  std::printf("riccati relative residuals: X %.2e, Z %.2e\n", d.ncf.control.relative_residual, d.ncf.filter.relative_residual);
  std::printf("orders: shaped plant %d, K_inf %d, W %d, C %d (full %d)\n", d.shaped_plant.states(), d.ncf.controller.states(),
              d.precompensator.states(), d.controller_continuous.states(), d.full_order);
  if (!d.reduction.hankel_singular_values.empty()) std::printf("balanced truncation error bound: %.3e\n", d.reduction.error_bound);
  std::printf("tustin pre-warp: %.2f Hz\n", d.prewarp_hz);
  const Margins& m = d.continuous_margins;
  std::printf("shaped plant Gs K (continuous, the loop the synthesis sees): GM %.2f dB at %.2f Hz, PM %.2f deg at %.2f Hz, "
              "max|S| %.3f at %.2f Hz\n",
              m.gain_margin_db, m.phase_crossover_hz, m.phase_margin_deg, m.gain_crossover_hz, m.peak_sensitivity,
              m.peak_sensitivity_hz);
  print_real_loop(d);
  if (d.parameters.reference_path.enabled) print_reference_path(d);
  if (d.image.flags & kFlagAdaptiveTracking) {
    const TrackingAdaptation& a = d.image.adaptation;
    std::printf("adaptive stage (firmware/signal/adaptive_tracking.hpp): step 2^-%d per tick, running powers over 2^%d ticks, "
                "amplitude within 1 +- %.2f, lead within +- %.4g ticks; the feedback and its margins above are the linear "
                "design's (the set falls back to them)\n",
                a.gain_exponent, a.memory_exponent, a.amplitude_bound_percent / 100.0, a.lead_bound_sixteenths / 16.0);
    if (d.image.flags & kFlagAdaptiveModeBand)
      std::printf("  split: a second pair for the band at the structure's first mode (band-pass damping %.2f), fitted there "
                  "alone; the first pair from the plain fit\n",
                  kModeBandDamping);
  }
  const std::int8_t* states = d.image.state_exponent;
  const int order = d.image.controller_order;
  std::printf("Q31 scaling: inputs 2^%d 2^%d, output 2^%d, filter 2^%d, states 2^%d..2^%d (docs/target.md)\n",
              d.image.input_exponent[0], d.image.input_exponent[1], d.image.output_exponent, d.image.filter_exponent,
              order > 0 ? *std::min_element(states, states + order) : 0, order > 0 ? *std::max_element(states, states + order) : 0);
  if (set.given) print_robustness(robustness, set);
}

}  // namespace

}  // namespace rths::host
