// ControlTick::configure and the tick rate, the time step and the channel count: each refusal
// leaves the tick with its previous configuration (nothing is taken), and a structure that
// drives another number of actuators than the tick's one channel is refused.
#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "bsp/host-emu/host_board.hpp"
#include "firmware/tick/control_tick.hpp"
#include "host-tools/config/test_file.hpp"

namespace rths {
namespace {

struct Configured {
  host::TestSetup setup = host::read_test_file(std::string(RTHS_SOURCE_DIR) + "/examples/tests/thesis-linear-inverse-5hz.json");
  EmulatedRig rig;
  HostBoard board{rig};
  std::unique_ptr<GroundMotionBuffer> ground_motion = std::make_unique<GroundMotionBuffer>();
  std::unique_ptr<ControlTick<HostBoard>> tick = std::make_unique<ControlTick<HostBoard>>(board, *ground_motion);

  Configured() {
    EXPECT_EQ(rig.configure(setup.rig.emulated), Status::ok);
    EXPECT_EQ(tick->configure(setup.rig.firmware, setup.structure, setup.coefficients), Status::ok);
    EXPECT_EQ(tick->ground_motion().load(setup.ground_acceleration.data(), 2048), Status::ok);
    for (int k = 0; k < 5; ++k) tick->run_once();
  }
  // A refused configure must leave the tick where it was: its tick count and its structure.
  void expect_untouched() const {
    EXPECT_EQ(tick->tick(), 5u);
    EXPECT_EQ(tick->substructure().configuration().time_step, setup.structure.time_step);
    EXPECT_EQ(tick->substructure().configuration().actuators, 1);
  }
};

TEST(TickConfiguration, RateOutsideTheRangeIsRefused) {
  Configured c;
  for (const std::uint32_t rate : {0u, 511u, 8193u}) {
    RigConfiguration rig = c.setup.rig.firmware;
    rig.tick_rate_hz = rate;
    StructureConfiguration structure = c.setup.structure;
    if (rate) structure.time_step = 1.0 / rate;
    CoefficientImage image = make_inner_loop_only_image(rate);
    EXPECT_EQ(c.tick->configure(rig, structure, image), Status::bad_tick_rate) << rate;
    c.expect_untouched();
  }
}

TEST(TickConfiguration, TimeStepMustBeTheTickPeriod) {
  Configured c;
  StructureConfiguration structure = c.setup.structure;
  for (const double step : {1.0 / 2048, 1.0 / 1000, 0.0, 1.0 / 1024 * (1 + 1e-6)}) {
    structure.time_step = step;
    EXPECT_EQ(c.tick->configure(c.setup.rig.firmware, structure, c.setup.coefficients), Status::bad_time_step) << step;
    c.expect_untouched();
  }
  // The image for another rate than the rig's is refused too.
  EXPECT_EQ(c.tick->configure(c.setup.rig.firmware, c.setup.structure, make_inner_loop_only_image(2048)),
            Status::bad_sample_rate);
  c.expect_untouched();
}

TEST(TickConfiguration, ActuatorCountMustBeTheTicksChannels) {
  Configured c;
  for (const int actuators : {0, 2, 3}) {
    StructureConfiguration structure = c.setup.structure;
    structure.actuators = actuators;
    EXPECT_EQ(c.tick->configure(c.setup.rig.firmware, structure, c.setup.coefficients), Status::bad_actuator_count)
        << actuators;
    c.expect_untouched();
  }
  EXPECT_NE(std::string(describe(Status::bad_actuator_count)).find("actuator count"), std::string::npos);
}

// The DAC's resolution has its own refusal (not a limit's), and nothing is taken.
TEST(TickConfiguration, DacBitsOtherThan16Or18AreRefused) {
  Configured c;
  for (const int bits : {0, 12, 17, 20}) {
    RigConfiguration rig = c.setup.rig.firmware;
    rig.dac_bits = bits;
    EXPECT_EQ(c.tick->configure(rig, c.setup.structure, c.setup.coefficients), Status::bad_dac_bits) << bits;
    c.expect_untouched();
  }
  for (const int bits : {16, 18}) {
    RigConfiguration rig = c.setup.rig.firmware;
    rig.dac_bits = bits;
    EXPECT_EQ(c.tick->configure(rig, c.setup.structure, c.setup.coefficients), Status::ok) << bits;
  }
  EXPECT_NE(std::string(describe(Status::bad_dac_bits)).find("16 or 18"), std::string::npos);
}

// Every gain of the rig (LVDT, load cell, command) must be finite and non-zero and every offset
// finite, checked by the firmware itself (the rig file's reader checks too, but a tick
// configured over another path must not divide by zero); nothing is taken.
TEST(TickConfiguration, GainsMustBeFiniteAndNonZero) {
  Configured c;
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (ChannelCalibration RigConfiguration::*channel :
       {&RigConfiguration::displacement_sensor, &RigConfiguration::force_sensor, &RigConfiguration::command_output}) {
    for (const ChannelCalibration bad : {ChannelCalibration{0.0, 0.0}, ChannelCalibration{inf, 0.0},
                                         ChannelCalibration{-inf, 0.0}, ChannelCalibration{nan, 0.0},
                                         ChannelCalibration{1.0, nan}, ChannelCalibration{1.0, inf}}) {
      RigConfiguration rig = c.setup.rig.firmware;
      rig.*channel = bad;
      EXPECT_EQ(c.tick->configure(rig, c.setup.structure, c.setup.coefficients), Status::bad_calibration)
          << bad.units_per_volt << " " << bad.offset;
      c.expect_untouched();
    }
  }
  // A negative gain is a wiring choice, not an error.
  RigConfiguration rig = c.setup.rig.firmware;
  rig.force_sensor.units_per_volt = -rig.force_sensor.units_per_volt;
  EXPECT_EQ(c.tick->configure(rig, c.setup.structure, c.setup.coefficients), Status::ok);
}

// The same test at 2048 Hz (rig, structure and controller all at the rig's rate) configures
// and runs: the rate is a configuration value, not a build constant.
TEST(TickConfiguration, AnotherRateConfiguresAndRuns) {
  Configured c;
  RigConfiguration rig = c.setup.rig.firmware;
  rig.tick_rate_hz = 2048;
  StructureConfiguration structure = c.setup.structure;
  structure.time_step = 1.0 / 2048;
  EXPECT_EQ(c.tick->configure(rig, structure, make_inner_loop_only_image(2048)), Status::ok);
  EXPECT_EQ(c.tick->tick(), 0u);
  EXPECT_EQ(c.tick->substructure().configuration().time_step, 1.0 / 2048);
}

}  // namespace
}  // namespace rths
