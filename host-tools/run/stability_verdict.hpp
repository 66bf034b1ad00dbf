#pragma once
#include <string>
#include <vector>
// Is the partitioned test stable? An RTHS that loses stability does so by negative damping:
// its response grows exponentially where the reference's decays. The verdict looks for that
// in two ways, so that it catches divergence early in a long record and still decides
// marginal cases:
//  - early warning: the first 1 s window in which the RTHS peak exceeds `divergence_ratio`
//    times the reference's overall peak (the test would be stopped there);
//  - growth in free vibration: after the record ends, a stable RTHS decays (to the noise
//    floor, where sensor noise keeps it stationary); an unstable one grows exponentially. The
//    RMS of the last `tail_window_s` of the tail is compared with the RMS of the first
//    `tail_window_s` after the record; above `tail_growth_limit` it grows. RMS over windows of
//    several seconds, and a limit of 2, keep the random fluctuation of a noise-driven, lightly
//    damped response (correlation time 1/(zeta w), 1.6 s at 5 Hz, 2 %) from being read as
//    growth; a growth rate sigma doubles the RMS in ln 2 / sigma, so over 5 s between the
//    windows' centres the criterion flags sigma > 0.14 1/s (equivalent damping ratio below
//    -0.0044 at 5 Hz). Slower growth needs a longer tail, which the test file can ask for.
// A safety trip or an aborted run is always "unstable".
// Some runs carry too little signal for either answer, and get "not enough signal to judge":
//  - fewer ticks than one divergence window (1 s), or a record shorter than that: nothing to
//    compare (a one-sample record is an impulse, not a ground motion);
//  - a reference that never moves (peak 0: a zero record), or whose peak is below twice the
//    displacement sensor's noise RMS: no response to grow that the noise does not swamp;
//  - a free-vibration tail at the sensor-noise floor: when the growth test fires, the same
//    test is run with the noise alone (no ground motion) and, if the tail's end is within
//    kNoiseFloorFactor of what noise alone sustains there, the growth is the noise floor's
//    build-up, not the response's (the thesis's worst case at ground-motion scale 0.03).
namespace rths::host {

inline constexpr double kNoiseFloorFactor = 2.0;

struct StabilityVerdict {
  bool stable = true;
  bool enough_signal = true;     // false: "not enough signal to judge" (stable is false too)
  std::string reason;            // why it is judged unstable or not judged, empty when stable
  double diverging_at_s = -1;    // first window over the divergence ratio, -1 if none
  double tail_growth_ratio = 0;  // RMS(end of tail) / RMS(start of tail)
  double tail_end_rms = 0;       // RMS of the tail's last window
};

// "stable", "UNSTABLE" or "not enough signal to judge".
const char* verdict_word(const StabilityVerdict& verdict);

struct StabilityCriteria {
  double divergence_ratio = 2.0;
  double tail_window_s = 3.0;
  double tail_growth_limit = 2.0;
  // The displacement sensor's noise RMS: a reference whose peak is below kNoiseFloorFactor
  // times it cannot be told from the noise (a ground-motion scale of 1e-300, say).
  double displacement_noise_rms = 0.0;
};

StabilityVerdict judge_stability(const std::vector<double>& rths, const std::vector<double>& reference,
                                 std::size_t record_ticks, double period, bool safety_tripped, bool aborted,
                                 const StabilityCriteria& criteria = {});

// True when `verdict` rests on tail growth alone, which sensor noise can fake (see above).
bool growth_may_be_noise(const StabilityVerdict& verdict, const StabilityCriteria& criteria = {});

// Re-judges a tail-growth verdict against the RTHS displacement of the same test driven by the
// sensor noise alone: at the noise floor it becomes "not enough signal to judge".
void judge_against_noise_floor(StabilityVerdict& verdict, const std::vector<double>& noise_only_rths,
                               double period, const StabilityCriteria& criteria = {});

}  // namespace rths::host
