// Detection times in seconds at every tick rate: the thesis rig's limits (examples/rigs/
// thesis-rig.json, windows in seconds, rates per second) read for a rig at 1024, 2048 and
// 4096 Hz, and the supervisor driven with the same physical fault at each rate. Each check
// trips (or moves) after the time the file states, within one tick of that rate: a limit that
// still counted ticks would take half or a quarter of the time at the faster rates.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "firmware/safety/safety_supervisor.hpp"
#include "host-tools/config/rig_file.hpp"

namespace rths {
namespace {

const std::string kThesisRig = std::string(RTHS_SOURCE_DIR) + "/examples/rigs/thesis-rig.json";

class DetectionTime : public ::testing::TestWithParam<std::uint32_t> {
 protected:
  void SetUp() override {
    file = host::read_json_file(kThesisRig);
    file["sample_rate_hz"] = GetParam();
  }
  // The rig file at this rate, with `changes` merged into its limits.
  RigConfiguration rig(const nlohmann::json& changes = nlohmann::json::object()) const {
    nlohmann::json json = file;
    for (const auto& item : changes.items()) json["limits"][item.key()] = item.value();
    return host::parse_rig(host::JsonFields(json, "thesis-rig.json", "")).firmware;
  }
  double rate() const { return double(GetParam()); }
  double period() const { return 1.0 / rate(); }
  double limit(const char* key) const { return file["limits"][key].get<double>(); }

  // Ticks the supervisor runs `inputs(k)` for, from a fresh configuration, until it trips;
  // 0 when it has not tripped within `within_s`.
  template <class Inputs>
  std::uint32_t ticks_to_trip(const RigConfiguration& configuration, Inputs inputs, double within_s) const {
    SafetySupervisor supervisor;
    supervisor.configure(configuration.limits, configuration.tick_rate_hz);
    const std::uint32_t limit_ticks = static_cast<std::uint32_t>(within_s * rate());
    for (std::uint32_t k = 0; k < limit_ticks; ++k) {
      bool altered = false;
      supervisor.supervise(inputs(k), altered);
      if (supervisor.state() == SafetyState::tripped) {
        last_cause = supervisor.cause();
        return k + 1;
      }
    }
    return 0;
  }
  nlohmann::json file;
  mutable TripCause last_cause = TripCause::none;
};

SafetyInputs at_rest() {
  SafetyInputs in{};
  in.adc.displacement_counts = 100;
  in.adc.force_counts = 100;
  return in;
}

// An LVDT 0.2 in away from where the substructure wants it (twice max_tracking_error):
// tracking_error_s = 31.25 ms of it trips.
TEST_P(DetectionTime, TrackingErrorWindowIsInSeconds) {
  const std::uint32_t ticks = ticks_to_trip(
      rig(), [](std::uint32_t) {
        SafetyInputs in = at_rest();
        in.measured_displacement = real(0.2);
        return in;
      },
      1.0);
  ASSERT_GT(ticks, 0u);
  EXPECT_EQ(last_cause, TripCause::tracking_error);
  EXPECT_NEAR(ticks * period(), limit("tracking_error_s"), 1.01 * period()) << ticks << " ticks at " << rate() << " Hz";
}

// Converter counts frozen while the command travels at 1 in/s (0.002 in, the travel the
// rig requires, after 2 ms): sensor_stuck_s = 15.6 ms after the counts froze it trips.
TEST_P(DetectionTime, StuckSensorWindowIsInSeconds) {
  const double step = 1.0 * period();
  const std::uint32_t ticks = ticks_to_trip(
      rig({{"max_tracking_error", 0}}),
      [step](std::uint32_t k) {
        SafetyInputs in = at_rest();
        in.requested_command = real(step * k);
        in.desired_displacement = in.requested_command;
        return in;
      },
      1.0);
  ASSERT_GT(ticks, 0u);
  EXPECT_TRUE(last_cause == TripCause::displacement_sensor_stuck || last_cause == TripCause::force_sensor_stuck);
  EXPECT_NEAR(ticks * period(), limit("sensor_stuck_s"), 1.01 * period()) << ticks << " ticks at " << rate() << " Hz";
}

// An LVDT reading that starts moving at twice max_velocity: the velocity over the window
// (velocity_window_s, 7.8 ms by default) passes the limit once half the window has seen the
// motion.
TEST_P(DetectionTime, VelocityWindowIsInSeconds) {
  const double speed = 2.0 * limit("max_velocity");
  const double onset_s = 0.05;
  const std::uint32_t onset = static_cast<std::uint32_t>(onset_s * rate());
  const double step = speed * period();
  const std::uint32_t ticks = ticks_to_trip(
      rig(),
      [onset, step](std::uint32_t k) {
        SafetyInputs in = at_rest();
        const double x = k < onset ? 0.0 : step * (k - onset + 1);
        in.measured_displacement = real(x);
        in.desired_displacement = real(x);  // no tracking error
        in.adc.displacement_counts = 100 + std::int32_t(k);
        in.adc.force_counts = 100 + std::int32_t(k % 2);
        return in;
      },
      1.0);
  ASSERT_GT(ticks, onset);
  EXPECT_EQ(last_cause, TripCause::velocity_limit);
  const double detected_after = (ticks - onset) * period();
  EXPECT_NEAR(detected_after, 0.5 / 128, 1.01 * period()) << ticks - onset << " ticks at " << rate() << " Hz";
}

// Missed ticks are a time lost: 3 ms of missed periods is tolerated with max_missed_s = 4 ms,
// 6 ms is not, whatever the rate.
TEST_P(DetectionTime, MissedTicksAreATime) {
  const RigConfiguration configuration = rig({{"max_missed_s", 0.004}});
  const auto missing = [](std::uint16_t count) {
    return [count](std::uint32_t k) {
      SafetyInputs in = at_rest();
      in.interlocks.missed_ticks = k == 10 ? count : 0;
      return in;
    };
  };
  EXPECT_EQ(ticks_to_trip(configuration, missing(std::uint16_t(std::lround(0.003 * rate()))), 0.1), 0u);
  EXPECT_EQ(ticks_to_trip(configuration, missing(std::uint16_t(std::lround(0.006 * rate()))), 0.1), 11u);
  EXPECT_EQ(last_cause, TripCause::missed_ticks);
}

// The rate limit is per second: a command asked to jump 1 in travels max_command_rate x 0.1 s
// in 0.1 s at every tick rate.
TEST_P(DetectionTime, RateLimitIsPerSecond) {
  // The tracking checks off: the LVDT stays at 0 while the command moves.
  const RigConfiguration configuration = rig({{"max_tracking_error", 0}, {"max_command_deviation", 0}});
  SafetySupervisor supervisor;
  supervisor.configure(configuration.limits, configuration.tick_rate_hz);
  SafetyInputs in = at_rest();
  in.requested_command = real(1.0);
  in.desired_displacement = real(1.0);
  in.measured_displacement = real(0.0);
  real command = 0;
  const std::uint32_t ticks = static_cast<std::uint32_t>(std::lround(0.1 * rate()));
  for (std::uint32_t k = 0; k < ticks; ++k) {
    in.adc.displacement_counts = 100 + std::int32_t(k % 2);  // a live converter (not stuck)
    in.adc.force_counts = 100 + std::int32_t(k % 2);
    bool altered = false;
    command = supervisor.supervise(in, altered);
  }
  ASSERT_EQ(supervisor.state(), SafetyState::running);
  EXPECT_NEAR(double(command), limit("max_command_rate") * (ticks * period()), 1e-9);  // the same in/s
}

INSTANTIATE_TEST_SUITE_P(Rates, DetectionTime, ::testing::Values(1024u, 2048u, 4096u),
                         [](const ::testing::TestParamInfo<std::uint32_t>& info) {
                           return std::to_string(info.param) + "Hz";
                         });

}  // namespace
}  // namespace rths
