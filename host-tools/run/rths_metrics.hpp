#pragma once
#include <vector>
// Accuracy metrics of one RTHS test (thesis ch. 6):
//  - RTHS error: the partitioned test's structural displacement against the reference
//    structure's, RMS and peak, normalised by the reference's peak displacement;
//  - tracking error: measured against desired actuator displacement, RMS and peak, absolute and
//    normalised by the desired peak;
//  - the actuator's delay, estimated by cross-correlating desired and measured displacement
//    (lag of the correlation peak, refined by a parabola through its neighbours);
//  - for comparison across papers (issue 13): RMS errors normalised by the standard deviation
//    of the reference (RTHS) or desired (tracking) signal, the peak tracking error normalised
//    by the desired peak, and a delay from the phase of the cross-spectrum in the band where
//    the desired signal has energy (a weighted straight line through the origin of phase
//    against frequency), which sensor noise does not flip the way it can the correlation peak.
namespace rths::host {

struct RthsMetrics {
  double reference_peak = 0;
  double rths_peak = 0;
  double normalised_rms_rths_error = 0;
  double normalised_peak_rths_error = 0;
  double rms_tracking_error = 0;
  double peak_tracking_error = 0;
  double normalised_rms_tracking_error = 0;
  double delay_s = 0;
  double rms_rths_error_over_reference_std = 0;
  double rms_tracking_error_over_desired_std = 0;
  double normalised_peak_tracking_error = 0;
  double cross_spectrum_delay_s = 0;
  double cross_spectrum_band_low_hz = 0, cross_spectrum_band_high_hz = 0;
};

// rths and reference: structural displacement at each tick; desired and measured: actuator
// displacement at each tick (desired[k] is the command target for tick k). `samples` limits the
// comparison to the part of the run that actually ran.
RthsMetrics compute_rths_metrics(const std::vector<double>& rths, const std::vector<double>& reference,
                                 const std::vector<double>& desired, const std::vector<double>& measured,
                                 double period, int max_lag_ticks = 100);

// Delay (s, positive: measured lags) from the in-band cross-spectrum phase: at 96 log-spaced
// frequencies from 2/duration to 0.45 fs, those where |X_desired|^2 is within 20 dB of its
// peak; tau = -sum(w phi omega) / sum(w omega^2), w = |X_desired|^2, phi = arg(X_m conj(X_d)).
// band_low/high get the band used.
double cross_spectrum_delay(const std::vector<double>& desired, const std::vector<double>& measured, double period,
                            double* band_low_hz = nullptr, double* band_high_hz = nullptr);

// Lag (in ticks, fractional) of `measured` behind `desired` that maximises their correlation.
double cross_correlation_lag(const std::vector<double>& desired, const std::vector<double>& measured,
                             int max_lag_ticks);

}  // namespace rths::host
