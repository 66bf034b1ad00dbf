#pragma once
#include <string>
#include <vector>

#include "host-tools/analysis/rths_loop_model.hpp"
// Stability and accuracy of one RTHS configuration with one tracking strategy (thesis ch. 5):
//  - stable or not, discrete (spectral radius of the tick-exact loop) and continuous;
//  - the RTHS and reference transfer functions ground acceleration -> displacement, their peaks
//    and the normalised maximum-gain error
//      Es = sqrt((M_rths/M_ref - 1)^2 + (w_rths/w_ref - 1)^2);
//  - the tracking transfer function x_m/x_d at w: amplitude A and the equivalent delay;
//  - the tolerable delay: the thesis's bound dt < C/(Ke - Me w^2) (A = 1, linearised) and the
//    exact one, the smallest pure delay at which Mn s^2 + Cn s + Kn + (Me s^2 + Ce s + Ke) e^(-s dt)
//    has a root on the imaginary axis.
namespace rths::host {

struct AnalysisPoint {
  double frequency_hz = 0;  // reference natural frequency w
  bool stable_discrete = false, stable_continuous = false;
  double spectral_radius = 0;       // discrete loop
  double max_real_part = 0;         // continuous loop
  double es_discrete = NAN, es_continuous = NAN;
  double peak_rths_discrete_hz = NAN, peak_rths_discrete = NAN;
  double peak_rths_continuous_hz = NAN, peak_rths_continuous = NAN;
  double peak_reference_hz = NAN, peak_reference = NAN;
  double tracking_amplitude = NAN;  // |x_m/x_d| at w (discrete)
  double tracking_delay_ms = NAN;   // -arg(x_m/x_d)/w (discrete; negative = lead)
  double tracking_amplitude_continuous = NAN, tracking_delay_continuous_ms = NAN;
  double delay_bound_ms = NAN;       // C / (Ke - Me w^2)
  double exact_delay_bound_ms = NAN; // exact pure-delay limit
  double second_mode_hz = NAN, second_mode_damping = NAN;  // least-damped discrete mode other than the fundamental
  // With an accuracy test (analysis_file.hpp): the normalised RMS RTHS error the tick-exact
  // linear loop predicts for the test's record (NAN when the loop is unstable), and the floor of
  // the tick for the same record (a perfect actuator one tick late).
  double predicted_normalised_rms_rths_error = NAN;
  double floor_normalised_rms_rths_error = NAN;
};

struct AnalysisSettings {
  double period = 1.0 / 1024;
  int io_latency_ticks = 0;
};

AnalysisPoint analyse_point(const PartitionedStructure& structure, const StateSpace& plant, const StrategyModel& strategy,
                            const AnalysisSettings& settings);

// An MDOF partition with one strategy: the tick-exact loop's stability, and Es from the peaks
// of the RTHS and reference transfer functions (ground acceleration -> the actuated DOF's
// displacement) around the whole structure's first mode.
struct MdofAnalysisPoint {
  double parameter = 0;           // the swept value
  double first_mode_hz = 0;       // whole structure, initial stiffness
  double spectral_radius = 0;
  bool stable = false;
  double es = NAN;
  double peak_rths_hz = NAN, peak_rths = NAN, peak_reference_hz = NAN, peak_reference = NAN;
};
MdofAnalysisPoint analyse_mdof_point(const MdofPartition& partition, const StateSpace& plant, const StrategyModel& strategy,
                                     const AnalysisSettings& settings);

// Exact tolerable pure delay (s) for amplitude 1; +inf when no delay destabilises.
double exact_delay_bound(const PartitionedStructure& structure);
double linearised_delay_bound(const PartitionedStructure& structure);

// Tracking transfer function x_m/x_d of an image with a plant at a frequency (Hz), discrete form
// (z G_zoh C1 / (1 - G_zoh C2 F): x_d(k+1) enters at tick k).
std::complex<double> discrete_tracking(const StateSpace& plant_zoh, const CoefficientImage& image, double hz, double period);
std::complex<double> continuous_tracking(const StateSpace& plant, const StrategyModel& strategy, double hz);

// Noise amplification (issue 14's goal: |x_m/x_d| <= 1.5 above 50 Hz): discrete_tracking from
// `from_hz` to Nyquist on a 0.25 Hz grid, and the peak of its magnitude and where it is.
struct TrackingSample {
  double hz;
  std::complex<double> response;
};
std::vector<TrackingSample> tracking_response_above(const StateSpace& plant_zoh, const CoefficientImage& image, double from_hz,
                                                    double period);
struct TrackingPeak {
  double gain = 0, hz = NAN;
};
// The peak of a sampled response with an amplitude and lead stage in front of it,
// r = a x_d(k+1) + L (x_d(k+1) - x_d(k)): the response times a + L (1 - z^-1) (a = 1, L = 0: none).
TrackingPeak tracking_peak(const std::vector<TrackingSample>& response, double period, double amplitude = 1,
                           double lead_ticks = 0);
TrackingPeak tracking_peak_above(const StateSpace& plant_zoh, const CoefficientImage& image, double from_hz, double period);

// Largest w such that every sweep point up to it is stable, refined by bisection between it and
// the first unstable point (NAN when the first point is already unstable; the sweep's end when
// all are stable).
struct StabilityLimit {
  double last_stable_hz = NAN;
  double first_unstable_hz = NAN;
  double refined_hz = NAN;
  bool stable_everywhere = false;
  bool unstable_at_first = false;
};
StabilityLimit stability_limit(const std::vector<double>& sweep_hz, const std::vector<bool>& stable,
                               const std::function<bool(double)>& is_stable, int bisections = 30);

// Peak of |H(j w)| searched on a grid from f_low to f_high, refined by golden section.
void transfer_peak(const std::function<double(double)>& magnitude, double f_low, double f_high, double& peak_hz, double& peak);

}  // namespace rths::host
