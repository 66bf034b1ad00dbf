#include "host-tools/run/stability_verdict.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rths::host {
namespace {

double window_peak(const std::vector<double>& values, std::size_t begin, std::size_t end) {
  double peak = 0;
  for (std::size_t i = begin; i < std::min(end, values.size()); ++i) peak = std::max(peak, std::fabs(values[i]));
  return peak;
}

double window_rms(const std::vector<double>& values, std::size_t begin, std::size_t end) {
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = begin; i < std::min(end, values.size()); ++i, ++count) sum += values[i] * values[i];
  return count ? std::sqrt(sum / count) : 0.0;
}

}  // namespace

const char* verdict_word(const StabilityVerdict& verdict) {
  if (!verdict.enough_signal) return "not enough signal to judge";
  return verdict.stable ? "stable" : "UNSTABLE";
}

StabilityVerdict judge_stability(const std::vector<double>& rths, const std::vector<double>& reference,
                                 std::size_t record_ticks, double period, bool safety_tripped, bool aborted,
                                 const StabilityCriteria& criteria) {
  StabilityVerdict verdict;
  const std::size_t count = std::min(rths.size(), reference.size());
  const double reference_peak = window_peak(reference, 0, count);
  const auto second = static_cast<std::size_t>(std::llround(1.0 / period));
  for (std::size_t begin = 0; begin < count; begin += second) {
    if (window_peak(rths, begin, begin + second) > criteria.divergence_ratio * reference_peak) {
      verdict.diverging_at_s = begin * period;
      break;
    }
  }
  const auto window = static_cast<std::size_t>(std::llround(criteria.tail_window_s / period));
  if (count >= record_ticks + 2 * window) {
    const double start = window_rms(rths, record_ticks, record_ticks + window);
    const double end = window_rms(rths, count - window, count);
    verdict.tail_growth_ratio = start > 0 ? end / start : 0.0;
    verdict.tail_end_rms = end;
  }
  char text[200];
  if (safety_tripped) {
    verdict.stable = false;
    verdict.reason = "the safety supervisor tripped";
  } else if (aborted) {
    verdict.stable = false;
    verdict.reason = "the run was aborted: displacement diverged";
  } else if (count < second) {
    verdict.stable = false;
    verdict.enough_signal = false;
    std::snprintf(text, sizeof text, "%zu ticks, fewer than the %zu of one 1 s window", count, second);
    verdict.reason = text;
  } else if (!(reference_peak > 0)) {
    verdict.stable = false;
    verdict.enough_signal = false;
    verdict.reason = "the reference structure does not move (zero ground motion or scale)";
  } else if (!(reference_peak > kNoiseFloorFactor * criteria.displacement_noise_rms)) {
    verdict.stable = false;
    verdict.enough_signal = false;
    std::snprintf(text, sizeof text, "the reference's peak displacement %.3g is below %.0f x the LVDT noise RMS %.3g",
                  reference_peak, kNoiseFloorFactor, criteria.displacement_noise_rms);
    verdict.reason = text;
  } else if (record_ticks < second) {
    verdict.stable = false;
    verdict.enough_signal = false;
    std::snprintf(text, sizeof text, "the record is %zu ticks, shorter than one 1 s window", record_ticks);
    verdict.reason = text;
  } else if (verdict.diverging_at_s >= 0) {
    verdict.stable = false;
    std::snprintf(text, sizeof text, "response exceeds %.1f x the reference peak from t = %.1f s",
                  criteria.divergence_ratio, verdict.diverging_at_s);
    verdict.reason = text;
  } else if (verdict.tail_growth_ratio > criteria.tail_growth_limit) {
    verdict.stable = false;
    std::snprintf(text, sizeof text, "free vibration grows after the record (x%.2f over the tail)",
                  verdict.tail_growth_ratio);
    verdict.reason = text;
  }
  return verdict;
}

bool growth_may_be_noise(const StabilityVerdict& verdict, const StabilityCriteria& criteria) {
  return !verdict.stable && verdict.enough_signal && verdict.diverging_at_s < 0 &&
         verdict.tail_growth_ratio > criteria.tail_growth_limit && verdict.reason.rfind("free vibration", 0) == 0;
}

void judge_against_noise_floor(StabilityVerdict& verdict, const std::vector<double>& noise_only_rths, double period,
                               const StabilityCriteria& criteria) {
  if (!growth_may_be_noise(verdict, criteria)) return;
  const auto window = static_cast<std::size_t>(std::llround(criteria.tail_window_s / period));
  if (noise_only_rths.size() < window) return;
  const double floor = window_rms(noise_only_rths, noise_only_rths.size() - window, noise_only_rths.size());
  if (!(verdict.tail_end_rms <= kNoiseFloorFactor * floor)) return;
  verdict.enough_signal = false;
  char text[240];
  std::snprintf(text, sizeof text,
                "the free-vibration tail is at the sensor-noise floor (RMS %.3g at its end, %.3g from the noise "
                "alone); its growth x%.2f is the noise's, not the response's",
                verdict.tail_end_rms, floor, verdict.tail_growth_ratio);
  verdict.reason = text;
}

}  // namespace rths::host
