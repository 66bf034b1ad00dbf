#include "host-tools/design/controller_export.hpp"

#include <cstdio>
#include <sstream>

namespace rths::host {
namespace {

const char* kInputs[2] = {"x_d(k+1): desired displacement of the next step", "y_f(k): measured displacement after the filter F"};
const char* kOutput = "x_c(k): actuator command (displacement)";

std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

}  // namespace

nlohmann::json controller_export_json(const CoefficientImage& image, const std::string& unit, const std::string& source) {
  const int n = image.controller_order;
  nlohmann::json a = nlohmann::json::array(), b = nlohmann::json::array(), c = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < n; ++j) row.push_back(image.a[i][j]);
    a.push_back(row);
    b.push_back({image.b[i][0], image.b[i][1]});
    c.push_back(image.c[i]);
  }
  nlohmann::json sections = nlohmann::json::array();
  for (int s = 0; s < image.filter_sections; ++s) {
    const BiquadCoefficients& q = image.feedback_filter[s];
    sections.push_back({{"b0", q.b0}, {"b1", q.b1}, {"b2", q.b2}, {"a1", q.a1}, {"a2", q.a2}});
  }
  return {{"source", source},
          {"form", "s(k+1) = A s(k) + B u(k), x_c(k) = C s(k) + D u(k), u(k) = [x_d(k+1); y_f(k)]; "
                   "filter sections in cascade, y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2"},
          {"sample_rate_hz", image.sample_rate_hz},
          {"period_s", 1.0 / image.sample_rate_hz},
          {"units", {{"displacement", unit}, {"time", "s"}}},
          {"strategy", image.strategy},
          {"controller_order", n},
          {"inputs", {kInputs[0], kInputs[1]}},
          {"output", kOutput},
          {"a", a},
          {"b", b},
          {"c", nlohmann::json::array({c})},
          {"d", nlohmann::json::array({nlohmann::json::array({image.d[0], image.d[1]})})},
          {"filter_sections", sections}};
}

std::string controller_export_octave(const CoefficientImage& image, const std::string& unit, const std::string& source) {
  const int n = image.controller_order;
  std::ostringstream m;
  m << "% rths controller export from " << source << "\n"
    << "% s(k+1) = A s(k) + B u(k), x_c(k) = C s(k) + D u(k), u(k) = [x_d(k+1); y_f(k)]\n"
    << "% inputs: " << kInputs[0] << "; " << kInputs[1] << "\n% output: " << kOutput << "\n"
    << "% displacements in " << unit << ", time in s. Controller: ss(A, B, C, D, Ts);\n"
    << "% filter F(z): filter_sos rows [b0 b1 b2 1 a1 a2] in cascade (sos2tf(filter_sos)).\n";
  m << "Ts = " << number(1.0 / image.sample_rate_hz) << ";\n";
  m << "sample_rate_hz = " << image.sample_rate_hz << ";\n";
  const auto matrix = [&](const char* name, int rows, int cols, const auto& at) {
    m << name << " = [";
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) m << (j ? " " : "") << number(at(i, j));
      if (i + 1 < rows) m << ";\n     ";
    }
    m << "];\n";
  };
  if (n == 0) {
    m << "A = zeros(0, 0);\nB = zeros(0, 2);\nC = zeros(1, 0);\n";
  } else {
    matrix("A", n, n, [&](int i, int j) { return image.a[i][j]; });
    matrix("B", n, 2, [&](int i, int j) { return image.b[i][j]; });
    matrix("C", 1, n, [&](int, int j) { return image.c[j]; });
  }
  matrix("D", 1, 2, [&](int, int j) { return image.d[j]; });
  if (image.filter_sections == 0) {
    m << "filter_sos = [1 0 0 1 0 0];\n";
  } else {
    matrix("filter_sos", image.filter_sections, 6, [&](int s, int j) {
      const BiquadCoefficients& q = image.feedback_filter[s];
      const double row[6] = {q.b0, q.b1, q.b2, 1.0, q.a1, q.a2};
      return row[j];
    });
  }
  return m.str();
}

}  // namespace rths::host
