#include "host-tools/design/real_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "host-tools/analysis/rths_loop_model.hpp"

namespace rths::host {
namespace {

// The plant preceded by `ticks` unit delays: the command the plant sees is the one of `ticks`
// ticks before.
StateSpace with_input_delay(const StateSpace& plant, int ticks) {
  if (ticks == 0) return plant;
  const int n = plant.states();
  StateSpace s;
  s.a = Eigen::MatrixXd::Zero(n + ticks, n + ticks);
  s.b = Eigen::MatrixXd::Zero(n + ticks, 1);
  s.c = Eigen::MatrixXd::Zero(1, n + ticks);
  s.d = Eigen::MatrixXd::Zero(1, 1);
  s.a.topLeftCorner(n, n) = plant.a;
  s.a.block(0, n + ticks - 1, n, 1) = plant.b;  // the oldest command drives the plant
  for (int i = 1; i < ticks; ++i) s.a(n + i, n + i - 1) = 1;
  s.b(n, 0) = 1;
  s.c.leftCols(n) = plant.c;
  return s;
}

std::complex<double> loop_at(const StateSpace& plant_zoh, const StateSpace& controller, const StateSpace& filter, int latency,
                             std::complex<double> z) {
  return -siso_response(controller, z, 0, 1) * siso_response(filter, z) * std::pow(z, -latency) * siso_response(plant_zoh, z);
}

double wrap_degrees(double degrees) {  // to (-180, 180]
  double w = std::fmod(degrees + 180.0, 360.0);
  if (w <= 0) w += 360.0;
  return w - 180.0;
}

// Root of g between a and b (g(a), g(b) of opposite signs) by bisection.
double bisect(const std::function<double(double)>& g, double a, double b) {
  double ga = g(a);
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (a + b), gm = g(m);
    if ((gm < 0) == (ga < 0)) {
      a = m;
      ga = gm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

// Frequencies (Hz, ascending) where L is evaluated: a logarithmic grid to just below Nyquist
// plus dense points around every open-loop pole's frequency (a lightly damped mode's features
// are a fraction of a hertz wide; a plain grid steps over them).
std::vector<double> loop_grid(const std::vector<std::complex<double>>& open_loop_poles, double period) {
  const double nyquist = 0.5 / period;
  std::vector<double> grid = log_grid(1e-3, 0.99999 * nyquist, 6000);
  for (const auto& p : open_loop_poles) {
    if (std::abs(p) < 1e-12) continue;
    const double angle = std::abs(std::arg(p));
    const double width = std::max(std::abs(std::log(std::abs(p))), 1e-7);
    for (int k = -160; k <= 160; ++k) {
      const double theta = angle + k * width / 8;
      if (theta > 0 && theta < M_PI) grid.push_back(theta / (2 * M_PI * period));
    }
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  return grid;
}

// Change of arg(1 + L) along the contour z = radius e^{j theta} from theta a to b, subdividing
// until each step turns by less than 0.2 rad (then the principal difference is the change).
double argument_change(const std::function<std::complex<double>(double)>& one_plus_loop, double a, double b,
                       std::complex<double> fa, std::complex<double> fb, int depth) {
  const double step = std::arg(fb / fa);
  if (depth >= 50 || (std::abs(step) < 0.2 && depth > 0)) return step;
  const double m = 0.5 * (a + b);
  const std::complex<double> fm = one_plus_loop(m);
  return argument_change(one_plus_loop, a, m, fa, fm, depth + 1) + argument_change(one_plus_loop, m, b, fm, fb, depth + 1);
}

}  // namespace

std::complex<double> real_loop_response(const StateSpace& plant_zoh, const CoefficientImage& image, int latency, double hz) {
  const double period = 1.0 / image.sample_rate_hz;
  return loop_at(plant_zoh, image_controller(image), image_filter(image), latency, std::polar(1.0, 2 * M_PI * hz * period));
}

RealLoop assess_real_loop(const StateSpace& plant_continuous, const CoefficientImage& image, int latency) {
  if (latency < 0) throw std::invalid_argument("io_latency_ticks: must not be negative");
  if (!(image.sample_rate_hz > 0)) throw std::invalid_argument("image: sample rate must be positive");
  const double period = 1.0 / image.sample_rate_hz;
  const StateSpace plant = zero_order_hold(plant_continuous, period);
  const StateSpace controller = image_controller(image);
  const StateSpace filter = image_filter(image);
  RealLoop r;

  // Time domain: the tick's closed loop.
  const StateSpace closed = close_tracking_loop(with_input_delay(plant, latency), controller, filter);
  r.closed_loop_poles = poles(closed);
  r.spectral_radius = r.closed_loop_poles.size() ? r.closed_loop_poles.cwiseAbs().maxCoeff() : 0.0;
  for (int i = 0; i < r.closed_loop_poles.size(); ++i)
    if (std::abs(r.closed_loop_poles(i)) >= 1.0) ++r.unstable_poles;
  r.modes = modes_of_discrete(r.closed_loop_poles, period);
  for (const Mode& m : r.modes)
    if (m.damping_ratio < 1.0 && !(m.damping_ratio >= r.lightest_mode.damping_ratio)) r.lightest_mode = m;

  // Frequency domain: L on the unit circle (on a circle just outside it when an open-loop pole,
  // an integrator, sits on it: those poles then count as inside, as the closed loop's would).
  std::vector<std::complex<double>> open;
  for (const StateSpace* s : {&plant, &controller, &filter}) {
    const Eigen::VectorXcd p = poles(*s);
    for (int i = 0; i < p.size(); ++i) open.push_back(p(i));
  }
  double radius = 1.0;
  for (const auto& p : open)
    if (std::abs(std::abs(p) - 1.0) < 1e-9) radius = 1.0 + 1e-7;
  for (const auto& p : open)
    if (std::abs(p) > radius) ++r.open_loop_unstable_poles;
  const auto loop_hz = [&](double hz) { return loop_at(plant, controller, filter, latency, std::polar(radius, 2 * M_PI * hz * period)); };
  const std::vector<double> grid = loop_grid(open, period);
  const auto one_plus = [&](double theta) { return 1.0 + loop_at(plant, controller, filter, latency, std::polar(radius, theta)); };
  // Upper half of the circle (theta 0..pi); the lower half mirrors it for a real system.
  std::vector<double> thetas{0.0};
  for (double hz : grid) thetas.push_back(2 * M_PI * hz * period);
  thetas.push_back(M_PI);
  double turn = 0;
  std::complex<double> previous = one_plus(thetas[0]);
  for (std::size_t i = 1; i < thetas.size(); ++i) {
    const std::complex<double> next = one_plus(thetas[i]);
    turn += argument_change(one_plus, thetas[i - 1], thetas[i], previous, next, 0);
    previous = next;
  }
  const int winding = static_cast<int>(std::lround(2 * turn / (2 * M_PI)));  // counter-clockwise, whole circle
  r.unstable_poles_nyquist = r.open_loop_unstable_poles - winding;

  // Margins of L along the grid, each crossing refined on L itself.
  RealLoopMargins& m = r.margins;
  std::complex<double> lp = loop_hz(grid[0]);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const std::complex<double> l = loop_hz(grid[i]);
    const double sensitivity = 1.0 / std::abs(1.0 + l);
    if (sensitivity > m.peak_sensitivity) {
      m.peak_sensitivity = sensitivity;
      m.peak_sensitivity_hz = grid[i];
    }
    if (i > 0) {
      if ((std::abs(lp) - 1) * (std::abs(l) - 1) < 0) {
        const double hz = bisect([&](double f) { return std::abs(loop_hz(f)) - 1; }, grid[i - 1], grid[i]);
        const std::complex<double> at = loop_hz(hz);
        const double margin = wrap_degrees(std::arg(at) * 180 / M_PI + 180);
        ++m.gain_crossovers;
        if (margin < m.phase_margin_deg) {
          m.phase_margin_deg = margin;
          m.gain_crossover_hz = hz;
        }
        // The delay that turns this crossing onto -1: its phase margin, taken in (0, 360], over w.
        const double lag = margin > 0 ? margin : margin + 360;
        const double delay = lag / 360.0 / hz;
        if (delay < m.delay_margin_s) {
          m.delay_margin_s = delay;
          m.delay_margin_hz = hz;
        }
      }
      // Phase crossover: the imaginary part changes sign on the negative real half-axis.
      if ((lp.imag() < 0) != (l.imag() < 0) && (lp.real() < 0 || l.real() < 0)) {
        const double hz = bisect([&](double f) { return loop_hz(f).imag(); }, grid[i - 1], grid[i]);
        const std::complex<double> at = loop_hz(hz);
        if (at.real() < 0) {
          const double margin_db = -20 * std::log10(std::abs(at));
          if (margin_db > 0 && margin_db < m.gain_margin_db) {
            m.gain_margin_db = margin_db;
            m.phase_crossover_hz = hz;
          }
          if (margin_db <= 0 && margin_db > m.lower_gain_margin_db) m.lower_gain_margin_db = margin_db;
        }
      }
    }
    lp = l;
  }
  return r;
}

std::vector<std::string> real_loop_violations(const RealLoop& r, const RealLoopRequirements& q, const StateSpace& plant) {
  std::vector<std::string> v;
  char line[400];
  if (!r.stable()) {
    std::snprintf(line, sizeof line, "the real loop is UNSTABLE: %d closed-loop pole(s) on or outside the unit circle, spectral radius %.6f",
                  r.unstable_poles, r.spectral_radius);
    v.push_back(line);
  }
  if (r.margins.gain_margin_db < q.minimum_gain_margin_db) {
    std::snprintf(line, sizeof line, "real-loop gain margin %.2f dB at %.2f Hz is below the minimum %.2f dB",
                  r.margins.gain_margin_db, r.margins.phase_crossover_hz, q.minimum_gain_margin_db);
    v.push_back(line);
  }
  if (r.margins.phase_margin_deg < q.minimum_phase_margin_deg) {
    std::snprintf(line, sizeof line, "real-loop phase margin %.2f deg at %.2f Hz is below the minimum %.2f deg",
                  r.margins.phase_margin_deg, r.margins.gain_crossover_hz, q.minimum_phase_margin_deg);
    v.push_back(line);
  }
  if (r.lightest_mode.damping_ratio < q.minimum_closed_loop_damping) {
    std::snprintf(line, sizeof line, "closed-loop mode at %.2f Hz has damping ratio %.4f, below the floor %.4f",
                  r.lightest_mode.frequency_hz, r.lightest_mode.damping_ratio, q.minimum_closed_loop_damping);
    std::string sentence = line;
    // A closed-loop mode that sits on a plant mode is one W inverted: say so.
    for (const Mode& p : modes_of_continuous(poles(plant)))
      if (p.damping_ratio < 1 && std::abs(p.frequency_hz / r.lightest_mode.frequency_hz - 1) < 0.02) {
        std::snprintf(line, sizeof line, " (the plant's mode at %.2f Hz, damping %.4f, cancelled by the precompensator's inverse)",
                      p.frequency_hz, p.damping_ratio);
        sentence += line;
        break;
      }
    v.push_back(sentence);
  }
  return v;
}

std::string real_loop_summary(const RealLoop& r) {
  char line[400];
  const RealLoopMargins& m = r.margins;
  std::snprintf(line, sizeof line,
                "GM %.2f dB at %.2f Hz, PM %.2f deg at %.2f Hz, delay margin %.3f ms, max|S| %.3f at %.2f Hz; "
                "spectral radius %.6f, unstable poles %d (Nyquist %d), lightest mode %.2f Hz damping %.4f",
                m.gain_margin_db, m.phase_crossover_hz, m.phase_margin_deg, m.gain_crossover_hz, m.delay_margin_s * 1e3,
                m.peak_sensitivity, m.peak_sensitivity_hz, r.spectral_radius, r.unstable_poles, r.unstable_poles_nyquist,
                r.lightest_mode.frequency_hz, r.lightest_mode.damping_ratio);
  return line;
}

}  // namespace rths::host
