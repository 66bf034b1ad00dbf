#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/core/status.hpp"
// The coefficient image: everything the tick needs to run one tracking strategy.
//
// The host computes it (host-tools `rths design`), the firmware applies it. The layout is one
// fixed-size, naturally aligned struct so that it can be stored, uploaded over CAN and checked
// without any parsing: the bytes are the image (little-endian, as on both boards). Every
// strategy the lab compares (inner loop only, linear inverse compensation, model-based
// feed-forward, H-infinity loop shaping) is one discrete linear system with two inputs,
//
//     u = [desired_displacement(k+1), filtered_measured_displacement(k)]
//     state(k+1) = A state(k) + B u,    actuator_command(k) = C state(k) + D u,
//
// preceded on the measured input by the feedback filter F(z), a cascade of biquads.
// H-infinity: B = [b, -b], D = [d, -d] (x_c = C(s)(x_d - F x_m)); feed-forward strategies
// leave the second column zero.
namespace rths {

inline constexpr std::uint32_t kCoefficientImageMagic = 0x53485452u;  // "RTHS" little-endian
// Layout 2 added the producer (rths_version, rths_commit); the host tools still read layout-1
// files (host-tools/design/coefficient_image_file.hpp), the firmware takes only this layout.
inline constexpr std::uint16_t kCoefficientLayoutVersion = 2;
inline constexpr int kMaxControllerOrder = 16;
inline constexpr int kMaxFilterSections = 4;
inline constexpr int kControllerInputs = 2;

enum class TrackingStrategy : std::uint16_t {
  inner_loop_only = 0,          // x_c = x_d: the SC6000 inner-loop PID alone
  linear_inverse = 1,           // Chen and Ricles (2009) inverse compensation
  model_based_feedforward = 2,  // Carrion and Spencer (2007) feed-forward
  h_infinity = 3,               // Glover-McFarlane loop shaping, this project's controller
};

// Bits of CoefficientImage::flags.
inline constexpr std::uint32_t kFlagBumpless = 1u << 0;  // may be activated while running
// The Q31 exponents below were computed for this set's coefficients (by the host tool, or by
// make_inner_loop_only_image for its trivial system). The fixed-point build refuses a set
// without it; every build refuses a set that has it but whose scaling is out of range.
inline constexpr std::uint32_t kFlagFixedPointScaled = 1u << 1;
// The reference is corrected by the adaptive amplitude and lead stage
// (firmware/signal/adaptive_tracking.hpp) with the parameters in CoefficientImage::adaptation.
inline constexpr std::uint32_t kFlagAdaptiveTracking = 1u << 2;
// With kFlagAdaptiveTracking: the stage corrects the band around the structure's first mode with
// a pair of its own, fitted there, beside the quasi-static pair (the split stage of
// adaptive_tracking.hpp). A set with this flag but not kFlagAdaptiveTracking is refused.
inline constexpr std::uint32_t kFlagAdaptiveModeBand = 1u << 3;
// Flags this firmware understands (a new flag goes here too); a set that asks for anything else
// was made for a newer firmware and is refused at activation rather than half-honoured.
inline constexpr std::uint32_t kKnownCoefficientFlags =
    kFlagBumpless | kFlagFixedPointScaled | kFlagAdaptiveTracking | kFlagAdaptiveModeBand;

// The adaptive stage's parameters, in the four bytes layout 2 had reserved (zero in every set
// made before it, and required to be zero in a set without kFlagAdaptiveTracking). Powers of two
// and small integers, so that a Q-format stage needs no other scaling.
struct TrackingAdaptation {
  std::uint8_t gain_exponent;            // step per tick 2^-n of the parameter error: 7..20
                                         // (2^-6 diverged on a two-tone test: tests/unit)
  std::uint8_t memory_exponent;          // running powers forget with 2^-n per tick: 2..16
  std::uint8_t amplitude_bound_percent;  // amplitude within 1 +- n / 100: 1..50
  std::uint8_t lead_bound_sixteenths;    // lead within +- n / 16 tick: 1..64
};
inline constexpr int kMinAdaptationGainExponent = 7, kMaxAdaptationGainExponent = 20;
inline constexpr int kMinAdaptationMemoryExponent = 2, kMaxAdaptationMemoryExponent = 16;
inline constexpr int kMaxAdaptationAmplitudePercent = 50, kMaxAdaptationLeadSixteenths = 64;

struct BiquadCoefficients {
  // y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2 (a0 normalised to 1)
  double b0, b1, b2, a1, a2;
};

struct CoefficientImage {
  std::uint32_t magic;
  std::uint16_t layout_version;
  std::uint16_t strategy;  // TrackingStrategy
  std::uint32_t sample_rate_hz;
  std::uint16_t controller_order;  // used size of the state, 0..kMaxControllerOrder
  std::uint16_t filter_sections;   // used biquads, 0..kMaxFilterSections (0: F = 1)
  std::uint32_t flags;
  std::uint32_t design_id;  // free tag set by the host tool (e.g. a hash of the design file)

  BiquadCoefficients feedback_filter[kMaxFilterSections];
  double a[kMaxControllerOrder][kMaxControllerOrder];
  double b[kMaxControllerOrder][kControllerInputs];
  double c[kMaxControllerOrder];
  double d[kControllerInputs];

  // Fixed-point scaling for the Q31 build: a signal with exponent e is q * 2^(e - 31), |value|
  // < 2^e (firmware/signal/q31_format.hpp). Computed by the host tool from the design's
  // worst-case (l1) gains for inputs inside the rig's displacement range
  // (host-tools/design/fixed_point_scaling.hpp); unused by the floating-point build.
  std::int8_t state_exponent[kMaxControllerOrder];
  std::int8_t input_exponent[kControllerInputs];
  std::int8_t output_exponent;
  std::int8_t filter_exponent;
  TrackingAdaptation adaptation;  // with kFlagAdaptiveTracking; zero otherwise

  // Which rths made this set (layout 2): the host tool's version and git commit as NUL-
  // terminated text ("0.1.0"; "0123456789ab", "-dirty" appended when its tree had changes).
  // Empty in a set the firmware makes itself (make_inner_loop_only_image). Covered by the CRC;
  // the firmware never acts on it: it is for tracing a result to the code that designed it.
  char rths_version[16];
  char rths_commit[24];

  std::uint32_t crc32;  // CRC-32 of every byte before this field
  std::uint32_t reserved_tail;
};

// Fixed storage: the size is part of the layout version. Changing the struct without changing
// kCoefficientLayoutVersion breaks stored images and CAN uploads, so this fails to compile.
static_assert(sizeof(CoefficientImage) == 2704, "coefficient image layout changed: bump kCoefficientLayoutVersion");
// Layout 1 was this struct without the producer: 2664 bytes, its CRC where rths_version is now.
inline constexpr std::size_t kLayout1ImageBytes = 2664;
static_assert(offsetof(CoefficientImage, rths_version) == kLayout1ImageBytes - 8, "layout 1 is layout 2 without the producer");
static_assert(offsetof(CoefficientImage, crc32) == sizeof(CoefficientImage) - 8, "CRC must cover all but the tail");

// CRC of an image as stored in its crc32 field.
std::uint32_t coefficient_image_crc(const CoefficientImage& image);

// Fills in the CRC field (host tools call this last).
void seal_coefficient_image(CoefficientImage& image);

// Validates an image completely before it may become active: magic, layout version, CRC,
// dimensions, finite values, the tick's sample rate, and the controller's stability (its
// state matrix must have spectral radius below one), and the Q31 scaling (required by the
// fixed-point build). Runs at configuration time, never in the tick.
Status check_coefficient_image(const CoefficientImage& image, std::uint32_t tick_rate_hz);

// Working storage of the stability check (two controller-sized matrices, 4 KiB). Whoever checks
// owns one, so that two checks never share it: the firmware's checkers are objects in fixed
// storage (the tick, the calibration pages: no stack, no heap on the target), while the host
// tools check on several threads at once (rths sweep runs cases in parallel).
struct ImageCheckScratch {
  double power[kMaxControllerOrder][kMaxControllerOrder];
  double product[kMaxControllerOrder][kMaxControllerOrder];
};

// As above, with the caller's scratch. The overload without it keeps its scratch on the stack:
// for host tools and tests, not for the target's configuration path.
Status check_coefficient_image(const CoefficientImage& image, std::uint32_t tick_rate_hz, ImageCheckScratch& scratch);

// An image for the inner loop alone (x_c = x_d, no filter): the safe default that a board
// boots with when no stored set is valid.
CoefficientImage make_inner_loop_only_image(std::uint32_t sample_rate_hz);

}  // namespace rths
