// Controller exports (issue 13, host-tools/design/controller_export.hpp): `rths design --export`
// writes the image's two-input controller and filter as JSON and as an Octave/MATLAB file; both
// are read back here (the .m by a small parser of its `NAME = [...]` assignments) and their
// frequency responses compared with the image's and with the design's own C(z) and F(z).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "host-tools/analysis/rths_loop_model.hpp"
#include "host-tools/design/butterworth_filter.hpp"
#include "host-tools/design/design_command.hpp"
#include "host-tools/design/design_file.hpp"
#include "tests/synthesis/thesis_design.hpp"

namespace rths::host {
namespace {

using synthesis_test::kThesisDesign;

Eigen::MatrixXd matrix_of(const nlohmann::json& rows) {
  Eigen::MatrixXd m(rows.size(), rows.empty() ? 0 : rows[0].size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size(); ++j) m(i, j) = rows[i][j].get<double>();
  return m;
}

// `NAME = [a b; c d];` -> matrices, the way Octave would read them.
std::map<std::string, Eigen::MatrixXd> read_octave(const std::string& text) {
  std::map<std::string, Eigen::MatrixXd> result;
  const std::regex assignment(R"(([A-Za-z_]\w*) = \[([^\]]*)\];)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), assignment); it != std::sregex_iterator(); ++it) {
    std::vector<std::vector<double>> rows;
    std::stringstream body((*it)[2].str());
    std::string row;
    while (std::getline(body, row, ';')) {
      std::stringstream cells(row);
      std::vector<double> values;
      std::string cell;
      while (cells >> cell) values.push_back(std::stod(cell));
      rows.push_back(values);
    }
    Eigen::MatrixXd m(rows.size(), rows[0].size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      EXPECT_EQ(rows[i].size(), rows[0].size()) << (*it)[1];
      for (std::size_t j = 0; j < rows[i].size(); ++j) m(i, j) = rows[i][j];
    }
    result[(*it)[1].str()] = m;
  }
  return result;
}

TEST(ControllerExport, JsonAndOctaveReadBackToTheImagesFrequencyResponse) {
  const auto directory = std::filesystem::temp_directory_path();
  const std::string stem = (directory / "rths-export-thesis").string();
  testing::internal::CaptureStdout();
  const int status = design_command({kThesisDesign, "--image", stem + ".rthsc", "--report", stem + "-report.json", "--export", stem});
  testing::internal::GetCapturedStdout();
  ASSERT_EQ(status, 0);
  const HInfinityDesign d = design_h_infinity_from_file(kThesisDesign);

  std::ifstream json_stream(stem + ".json");
  const nlohmann::json j = nlohmann::json::parse(json_stream);
  EXPECT_EQ(j["sample_rate_hz"].get<double>(), 1024);
  EXPECT_EQ(j["units"]["displacement"].get<std::string>(), "in");
  StateSpace controller{matrix_of(j["a"]), matrix_of(j["b"]), matrix_of(j["c"]), matrix_of(j["d"])};
  ASSERT_EQ(controller.states(), d.image.controller_order);
  ASSERT_EQ(controller.inputs(), 2);
  std::vector<BiquadCoefficients> sections;
  for (const auto& s : j["filter_sections"])
    sections.push_back({s["b0"].get<double>(), s["b1"].get<double>(), s["b2"].get<double>(), s["a1"].get<double>(),
                        s["a2"].get<double>()});
  ASSERT_EQ(static_cast<int>(sections.size()), d.image.filter_sections);
  const StateSpace filter = biquad_cascade_system(sections.data(), static_cast<int>(sections.size()));

  std::ifstream octave_stream(stem + ".m");
  std::stringstream octave_text;
  octave_text << octave_stream.rdbuf();
  const auto octave = read_octave(octave_text.str());
  for (const char* name : {"A", "B", "C", "D", "filter_sos"}) ASSERT_TRUE(octave.count(name)) << name;
  EXPECT_NE(octave_text.str().find("Ts = 0.0009765625;"), std::string::npos);
  // The .m holds the same doubles as the JSON (17 significant digits read back exactly).
  EXPECT_EQ(octave.at("A"), controller.a);
  EXPECT_EQ(octave.at("B"), controller.b);
  EXPECT_EQ(octave.at("C"), controller.c);
  EXPECT_EQ(octave.at("D"), controller.d);
  ASSERT_EQ(octave.at("filter_sos").rows(), d.image.filter_sections);
  for (int s = 0; s < d.image.filter_sections; ++s) {
    EXPECT_EQ(octave.at("filter_sos")(s, 0), sections[s].b0);
    EXPECT_EQ(octave.at("filter_sos")(s, 3), 1.0);
    EXPECT_EQ(octave.at("filter_sos")(s, 5), sections[s].a2);
  }

  const StateSpace image_c = image_controller(d.image), image_f = image_filter(d.image);
  const StateSpace design_c = error_feedback_form(d.controller_discrete);
  for (double hz : log_grid(0.05, 510, 60)) {
    const std::complex<double> z = std::polar(1.0, 2 * M_PI * hz / 1024);
    for (int input = 0; input < 2; ++input) {
      const auto exported = siso_response(controller, z, 0, input);
      EXPECT_LT(std::abs(exported - siso_response(image_c, z, 0, input)), 1e-12 * std::abs(exported)) << hz;
      EXPECT_LT(std::abs(exported - siso_response(design_c, z, 0, input)), 1e-9 * std::abs(exported)) << hz;
    }
    const auto f = siso_response(filter, z);
    EXPECT_LT(std::abs(f - siso_response(image_f, z)), 1e-12 * std::abs(f) + 1e-15) << hz;
    EXPECT_LT(std::abs(f - siso_response(d.filter.discrete, z)), 1e-9 * std::abs(f) + 1e-15) << hz;
  }
}

}  // namespace
}  // namespace rths::host
