#pragma once
#include <Eigen/Dense>
#include <vector>

#include "firmware/substructure/structure_configuration.hpp"
#include "host-tools/config/json_fields.hpp"
// An N-DOF partition from a test file's "structure" with "recipe": "mdof" (docs/emulation.md,
// "MDOF partitions"): the numerical part (mass, damping and stiffness matrices, or storeys with
// their nonlinear springs and P-Delta), the ground motion's influence vector, the DOF the
// actuator drives and the physical specimen's own mass, damping and stiffness there.
//
// Damping: a "damping" matrix as given, or the whole structure's damping from "rayleigh"
// (two modes and their ratios) or "modal_damping_ratios" (one per mode, classical damping
// C = M Phi diag(2 zeta_i w_i) Phi^T M with mass-normalised modes), computed for the whole
// structure (numerical part with the elements' initial stiffness, plus the specimen) and
// less the specimen's own damping: the numerical part supplies the rest, as the 1-DOF
// Table 1 recipe does (Cn = C - Ce).
namespace rths::host {

struct MdofPartition {
  int dofs = 0;
  int actuated_dof = 0;
  double specimen_mass = 0, specimen_damping = 0, specimen_stiffness = 0;
  Eigen::VectorXd influence;
  // The whole structure, for the reference solution and the analysis: numerical part plus the
  // specimen at the actuated DOF. stiffness: the linear part with P-Delta and the elements'
  // initial stiffness (the elements themselves are in `structure`).
  Eigen::MatrixXd mass, damping, stiffness;
  Eigen::MatrixXd linear_stiffness;  // `stiffness` without the hysteretic springs' initial stiffness
  std::vector<double> mode_frequencies_hz;  // of the whole structure, initial stiffness
  StructureConfiguration structure{};       // the numerical part as the firmware takes it
  bool nonlinear() const;
};

// Reads and checks a "recipe": "mdof" structure for a tick at rate_hz; errors name the field.
MdofPartition parse_mdof_partition(const JsonFields& fields, std::uint32_t rate_hz);

// The partition with its numerical mass divided by frequency_scale^2 and its numerical
// damping by frequency_scale (the numerical part's own frequencies times frequency_scale, its
// damping ratios kept), and the specimen's stiffness times specimen_stiffness_ratio (a stiffer
// or softer specimen than designed for). The whole-structure matrices, modes and earthquake
// masses follow.
MdofPartition scaled_partition(const MdofPartition& partition, double frequency_scale, double specimen_stiffness_ratio);

// The numerical part's elements' initial stiffness and the P-Delta stiffness, assembled
// (what the firmware adds to the stiffness matrix at configuration); P-Delta only, or the
// hysteretic springs only, when asked.
enum class ElementSet { all, p_delta, springs };
Eigen::MatrixXd element_initial_stiffness(const StructureConfiguration& structure, ElementSet set = ElementSet::all);

}  // namespace rths::host
