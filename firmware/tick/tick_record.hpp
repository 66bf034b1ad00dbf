#pragma once
#include <cstdint>

#include "firmware/core/real.hpp"
#include "firmware/safety/safety_causes.hpp"
// What one tick did, handed to the board for logging (host: the CSV history; target: the
// run summary and checksum).
namespace rths {

struct TickRecord {
  std::uint32_t tick;
  real ground_acceleration;
  real desired_displacement;   // x_d(k+1) from the substructure
  real measured_displacement;  // x_m(k), LVDT
  real filtered_displacement;  // F x_m
  real measured_force;         // f_m(k), load cell
  real command;                // x_c written to the DAC (after the safety supervisor)
  std::int32_t dac_counts;
  SafetyState safety_state;
};

}  // namespace rths
