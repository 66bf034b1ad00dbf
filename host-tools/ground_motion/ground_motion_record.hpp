#pragma once
#include <stdexcept>
#include <string>
#include <vector>
// Ground-motion records for the host tools: reading PEER AT2 files (both header styles) and
// one-column files, unit conversion, scaling, and resampling onto the tick's grid.
namespace rths::host {

// A reading error that names the file, the line (1-based, 0 when not tied to a line) and the
// problem.
class GroundMotionError : public std::runtime_error {
 public:
  GroundMotionError(const std::string& file, int line, const std::string& problem);
};

struct GroundMotionRecord {
  std::string source;           // file it came from
  std::string description;      // header text (AT2) or empty
  double time_step = 0;         // s
  std::vector<double> samples;  // acceleration in g as read
  double peak_ground_acceleration() const;  // max |sample|, in the record's units
  int peak_index() const;
};

// PEER AT2: three free-text lines, then a line with NPTS and DT, either "4000 0.0100 NPTS, DT"
// (NGA) or "NPTS= 4000, DT= .0100 SEC" (NGA-West2), then exactly NPTS numbers, any per line.
// What a record may be, checked where it is read so that no size comes from an unchecked number:
// at most kMostRecordPoints samples (PEER records hold a few 10^4) at a time step in
// [kLeastTimeStep, kMostTimeStep] s (strong-motion records sample at 50-200 Hz).
inline constexpr long kMostRecordPoints = 1000000;
inline constexpr double kLeastTimeStep = 1e-5;
inline constexpr double kMostTimeStep = 1.0;

GroundMotionRecord read_peer_at2(const std::string& path);

// One value per line (blank lines skipped), the time step given by the caller.
GroundMotionRecord read_one_column(const std::string& path, double time_step);

// Either of the above, chosen by the file's extension (.AT2/.at2 is PEER, anything else is one
// column and needs a time step).
GroundMotionRecord read_ground_motion(const std::string& path, double time_step_for_one_column);

inline constexpr double kStandardGravityInchesPerSecondSquared = 9.80665 / 0.0254;  // 386.0886 in/s^2
inline constexpr double kStandardGravityMetersPerSecondSquared = 9.80665;

// Linear interpolation of a record onto t_k = k * tick_period, k = 0 .. floor(duration/period).
// Linear, not band-limited: the records are sampled at 100 or 50 Hz, the tick at 1024 Hz, and a
// piecewise-linear input is what the structure would feel between the digitised points with no
// added content; it keeps every original sample exactly (a tick within 1e-9 of a sample time, in
// units of the record's step, takes the sample itself) and adds no overshoot (a sinc or spline
// would ring at the record's sharp pulses).
std::vector<double> resample_linear(const GroundMotionRecord& record, double tick_period);

// Samples of `record` (in g) converted to the given acceleration units per g and multiplied by a
// scale factor; or scaled so that the peak becomes `target_pga_g` (in g).
std::vector<double> scaled_samples(const std::vector<double>& samples_g, double units_per_g, double factor);
double factor_for_target_pga(const GroundMotionRecord& record, double target_pga_g);

}  // namespace rths::host
