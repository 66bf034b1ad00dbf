#pragma once
#include <vector>

#include "host-tools/config/mdof_partition.hpp"
// The reference response of an MDOF partition, computed independently of the firmware: the
// whole structure (numerical part plus the specimen's mass, damping and stiffness at the
// actuated DOF, no actuator) under the test's ground acceleration. Linear structures
// (P-Delta included) are integrated exactly for the first-order-hold record by the matrix
// exponential, as the 1-DOF reference; with hysteretic springs, by classical Runge-Kutta with
// 16 sub-steps per tick. Neither is the firmware's Chen-Ricles or Newmark step.
namespace rths::host {

// The actuated DOF's displacement at t_k = k * period for k = 0 .. ticks-1, from rest.
std::vector<double> reference_displacement(const MdofPartition& partition, const std::vector<double>& ground_acceleration,
                                           double period, std::size_t ticks);
// Any DOF's (storey's) displacement, the same way.
std::vector<double> reference_displacement(const MdofPartition& partition, const std::vector<double>& ground_acceleration,
                                           double period, std::size_t ticks, int dof);

}  // namespace rths::host
