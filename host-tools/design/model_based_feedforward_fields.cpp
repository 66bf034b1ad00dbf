#include "host-tools/design/model_based_feedforward_fields.hpp"

#include <stdexcept>

#include "host-tools/design/model_based_feedforward.hpp"
#include "host-tools/design/transfer_function_fields.hpp"

namespace rths::host {

CoefficientImage model_based_feedforward_from_json(const JsonFields& f, const Polynomial* default_numerator,
                                                  const Polynomial* default_denominator, std::uint32_t sample_rate_hz,
                                                  const std::vector<std::string>& extra_fields, std::string& description) {
  std::vector<std::string> known = {"strategy", "model", "low_pass_order", "low_pass_hz"};
  known.insert(known.end(), extra_fields.begin(), extra_fields.end());
  f.only(known);
  FeedforwardParameters p;
  if (f.has("model") || default_numerator == nullptr) {
    parse_transfer_function(f.object("model"), p.model_numerator, p.model_denominator);
  } else {
    p.model_numerator = *default_numerator;
    p.model_denominator = *default_denominator;
  }
  p.low_pass_order = static_cast<int>(f.integer_in_or("low_pass_order", 0, 0, 2 * kMaxFilterSections));
  if (p.low_pass_order > 0) p.low_pass_hz = f.number_in("low_pass_hz", {0, sample_rate_hz / 2.0, "Hz (below Nyquist)", true, true});
  try {
    CoefficientImage image = make_model_based_feedforward_image(p, sample_rate_hz);
    description = "model-based feed-forward (inverse of the model, backward differences" +
                  (p.low_pass_order > 0 ? ", low-pass order " + std::to_string(p.low_pass_order) + " at " +
                                              std::to_string(p.low_pass_hz) + " Hz)"
                                        : std::string(")"));
    return image;
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    const auto colon = message.find(": ");
    std::string field = message.substr(0, colon);  // "model.numerator": a field below this one
    for (char& c : field) c = c == '.' ? '/' : c;
    std::string problem = colon == std::string::npos ? message : message.substr(colon + 2);
    if (!f.has("model") && field.rfind("model", 0) == 0)
      problem += " (the model is the file's plant: /plant/numerator and /plant/denominator)";
    f.fail(f.field_path("") + field, problem);
  }
}

}  // namespace rths::host
