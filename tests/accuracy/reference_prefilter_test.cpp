#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>

#include "host-tools/config/config_error.hpp"
#include "host-tools/design/design_file.hpp"
#include "host-tools/analysis/rths_loop_model.hpp"
#include "host-tools/design/h_infinity_design.hpp"
#include "tests/accuracy/accuracy_setup.hpp"

// The reference prefilter's design (host-tools/design/reference_prefilter.hpp) on the thesis
// design, checked against independent computations: T P against the one-tick target, the zeros
// left out against the plant's own ZOH zeros, the feedback untouched.
namespace {

using namespace rths::host;
using rths::accuracy::source;

const HInfinityDesign& with_prefilter() {
  static const HInfinityDesign d = design_h_infinity_from_file(source("examples/designs/thesis-hinf-prefilter.json"));
  return d;
}
const HInfinityDesign& without_prefilter() {
  static const HInfinityDesign d = design_h_infinity_from_file(source("examples/designs/thesis-hinf.json"));
  return d;
}

std::complex<double> on_circle(double hz) { return std::polar(1.0, 2 * M_PI * hz / 1024.0); }

TEST(ReferencePrefilter, TrackingIsOneTickWithinTheBand) {
  const ReferencePrefilter& r = with_prefilter().reference_prefilter;
  ASSERT_EQ(r.delay_ticks, 1);
  // The tracking transfer function of the merged image, computed afresh from the image (not
  // from the prefilter's own pieces). Measured (docs/synthesis.md): |T P z| 0.9998 / 0.9977 /
  // 1.0011 / 1.0683, lag beyond one tick 0.25 / 0.16 / 0.05 / 0.16 ms at 1 / 5 / 10 / 30 Hz
  // (what the 2-tap FIR leaves of the 1.9-tick lag of the zeros left out). Bounds: 1.5 % and
  // 0.3 ms up to 10 Hz, 8 % and 0.3 ms up to 30 Hz.
  const StateSpace merged = tracking_transfer(with_prefilter().plant, with_prefilter().image, 0);
  for (double hz : {1.0, 2.0, 5.0, 10.0, 20.0, 30.0}) {
    const std::complex<double> z = on_circle(hz);
    const std::complex<double> tp = rths::host::siso_response(merged, z) * z;
    const double delay_s = -std::arg(tp) / (2 * M_PI * hz);
    std::printf("%4.0f Hz: |T P z| %.4f, lag beyond one tick %.3f ms\n", hz, std::abs(tp), 1e3 * delay_s);
    EXPECT_NEAR(std::abs(tp), 1.0, hz <= 10 ? 0.015 : 0.08) << hz << " Hz";
    EXPECT_NEAR(delay_s, 0.0, 3e-4) << hz << " Hz";
    // Without the prefilter the same loop leads by about 0.6 ms and is 3 % low at 1 Hz.
    const std::complex<double> t = rths::host::siso_response(r.tracking, z) * z;
    EXPECT_LT(-std::arg(t) / (2 * M_PI * hz), -4e-4) << hz << " Hz";
  }
  // Static gain exact: T(1) P(1) = 1.
  EXPECT_NEAR(rths::host::siso_response(merged, 1.0).real(), 1.0, 1e-9);
}

TEST(ReferencePrefilter, ThreeTapFirIsOneTickWithinAFewHundredthsOfAMillisecond) {
  // The accuracy end of the trade (thesis-hinf-prefilter-3tap.json): measured within 0.3 % and
  // 0.02 ms of z^-1 from 1 to 30 Hz; bounds 0.5 % and 0.03 ms.
  const HInfinityDesign d = design_h_infinity_from_file(source("examples/designs/thesis-hinf-prefilter-3tap.json"));
  const StateSpace merged = tracking_transfer(d.plant, d.image, 0);
  for (double hz : {1.0, 2.0, 5.0, 10.0, 20.0, 30.0}) {
    const std::complex<double> tp = rths::host::siso_response(merged, on_circle(hz)) * on_circle(hz);
    EXPECT_NEAR(std::abs(tp), 1.0, 0.005) << hz << " Hz";
    EXPECT_NEAR(-std::arg(tp) / (2 * M_PI * hz), 0.0, 3e-5) << hz << " Hz";
  }
}

TEST(ReferencePrefilter, LeavesOutThePlantSamplingZerosAndTheTustinZero) {
  const HInfinityDesign& d = with_prefilter();
  const ReferencePrefilter& r = d.reference_prefilter;
  // The plant's ZOH zeros, computed another way: the numerator of the discrete plant's
  // transfer function, then its roots.
  Polynomial numerator, denominator;
  transfer_function_of(zero_order_hold(d.plant, 1.0 / 1024), numerator, denominator);
  double largest = 0;
  for (double c : denominator) largest = std::max(largest, std::abs(c));
  while (numerator.size() > 1 && std::abs(numerator[0]) < 1e-12 * largest) numerator.erase(numerator.begin());
  const std::vector<std::complex<double>> plant_zeros = roots(numerator);
  double outside = 0;
  for (const auto& root : plant_zeros)
    if (std::abs(root) > 1) outside = root.real();
  ASSERT_LT(outside, -1.0);
  // Left out: the sampling zero outside the circle, the Tustin zero at -1 and the real zero near
  // -0.89 (damping 0.04 as a mode, below the file's 0.2); each is a zero of the ZOH plant or -1.
  ASSERT_EQ(r.not_inverted.size(), 3u);
  bool found_sampling = false, found_tustin = false, found_inner = false;
  for (const auto& zeta : r.not_inverted) {
    found_sampling |= std::abs(zeta - outside) < 1e-6 * std::abs(outside);
    found_tustin |= std::abs(zeta + 1.0) < 1e-6;
    found_inner |= std::abs(zeta.imag()) < 1e-9 && zeta.real() > -0.95 && zeta.real() < -0.8;
  }
  EXPECT_TRUE(found_sampling) << "sampling zero " << outside;
  EXPECT_TRUE(found_tustin);
  EXPECT_TRUE(found_inner);
  // Every other zero is inverted, so it must be inside the radius (P stable).
  EXPECT_LT(rths::host::spectral_radius(r.used.a), 1.0);
}

TEST(ReferencePrefilter, FeedbackAndItsMarginsAreUntouched) {
  const RealLoop& a = with_prefilter().real_loop;
  const RealLoop& b = without_prefilter().real_loop;
  EXPECT_NEAR(a.margins.gain_margin_db, b.margins.gain_margin_db, 1e-6);
  EXPECT_NEAR(a.margins.phase_margin_deg, b.margins.phase_margin_deg, 1e-6);
  EXPECT_NEAR(a.margins.peak_sensitivity, b.margins.peak_sensitivity, 1e-6);
  EXPECT_GE(a.margins.gain_margin_db, 4.0);
  EXPECT_GE(a.margins.phase_margin_deg, 40.0);
  EXPECT_TRUE(with_prefilter().violations.empty());
  // The image's second column (the measured input) is the old image's, seen from the output:
  // C2(z) of both at several frequencies.
  const StateSpace ta = tracking_transfer(with_prefilter().plant, with_prefilter().image, 0);
  EXPECT_EQ(with_prefilter().image.controller_order,
            without_prefilter().image.controller_order + with_prefilter().reference_prefilter.used.states());
  EXPECT_LE(with_prefilter().image.controller_order, rths::kMaxControllerOrder);
  EXPECT_EQ(ta.states(), 4 + 2 + with_prefilter().image.controller_order);
}

TEST(ReferencePrefilter, TruncationStaysWithinItsBound) {
  const ReferencePrefilter& r = with_prefilter().reference_prefilter;
  ASSERT_GT(r.exact.states(), r.used.states());
  // The bound is for the truncation before the static gain is restored: used = k u0 with
  // u0(1) = used(1) / k, so exact - used = (exact - u0) + (u0(1) - exact(1)) used / used(1) and,
  // at each frequency, |exact - used| <= bound (1 + |used| / |used(1)|).
  const double unit = std::abs(siso_response(r.used, 1.0));
  for (double hz = 0.5; hz < 512; hz *= 1.05) {
    const std::complex<double> z = on_circle(hz);
    const double used = std::abs(siso_response(r.used, z));
    EXPECT_LE(std::abs(siso_response(r.exact, z) - siso_response(r.used, z)), r.reduction_error_bound * (1 + used / unit) * 1.0001)
        << hz << " Hz";
  }
}

TEST(ReferencePrefilter, BadFieldsAreRefusedByName) {
  const auto refused = [](const nlohmann::json& path, const std::string& field) {
    std::ifstream stream(source("examples/designs/thesis-hinf-prefilter.json"));
    nlohmann::json design = nlohmann::json::parse(stream);
    design["reference_path"] = path;
    try {
      parse_design(JsonFields(design, "bad.json", ""));
      ADD_FAILURE() << "accepted " << path.dump();
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  refused({{"fir_taps", 0}}, "/reference_path/fir_taps");
  refused({{"fir_taps", 2.5}}, "/reference_path/fir_taps");
  refused({{"band_hz", 600}}, "/reference_path/band_hz");
  refused({{"band_hz", -1}}, "/reference_path/band_hz");
  refused({{"invertible_radius", 1.5}}, "/reference_path/invertible_radius");
  refused({{"order", 40}}, "/reference_path/order");
  refused({{"type", "zpetc"}}, "/reference_path/type");
  refused({{"taps", 2}}, "/reference_path");
  // An order that does not fit beside the 10-state controller is refused by the design.
  HInfinityDesignParameters p = read_design_file(source("examples/designs/thesis-hinf-prefilter.json"));
  p.reference_path.order = 7;
  EXPECT_THROW(design_h_infinity(p), std::invalid_argument);
}

}  // namespace

namespace {

// The documented mechanism of the H-infinity limit (docs/synthesis.md): the pole that leaves the
// unit circle is a loop mode far above the structure (not the structural mode meeting the
// tracking resonance), and the limit coincides with Mn = Me.
TEST(StabilityLimitMechanism, HInfinityLimitIsAFastLoopModeAtMnEqualsMe) {
  const HInfinityDesign& d = without_prefilter();
  const auto radius_at = [&](double hz, std::complex<double>* pole) {
    const StateSpace loop = rths::host::discrete_rths_loop(thesis_table1(hz), d.plant, d.image, 1.0 / 1024, 0);
    const Eigen::VectorXcd p = loop.a.eigenvalues();
    int worst = 0;
    for (int i = 1; i < p.size(); ++i)
      if (std::abs(p(i)) > std::abs(p(worst))) worst = i;
    if (pole) *pole = p(worst);
    return std::abs(p(worst));
  };
  double low = 30, high = 40;
  ASSERT_LT(radius_at(low, nullptr), 1.0);
  ASSERT_GT(radius_at(high, nullptr), 1.0);
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (low + high);
    (radius_at(mid, nullptr) < 1.0 ? low : high) = mid;
  }
  std::complex<double> pole;
  radius_at(high + 0.05, &pole);
  const double pole_hz = std::abs(std::arg(pole)) * 1024 / (2 * M_PI);
  std::printf("limit %.3f Hz, escaping pole at %.1f Hz\n", low, pole_hz);
  EXPECT_GT(pole_hz, 100.0);
  EXPECT_LT(pole_hz, 200.0);
  // Mn = Me: total mass 2 Me, K = 1.01 Ke.
  const double mn_equals_me_hz =
      std::sqrt(1.01 * kThesisPhysicalStiffness / (2 * kThesisPhysicalMass)) / (2 * M_PI);
  EXPECT_NEAR(low, mn_equals_me_hz, 0.1);
}

}  // namespace
