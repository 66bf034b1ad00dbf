#include "host-tools/config/mdof_partition.hpp"

#include <cmath>
#include <string>

#include "firmware/substructure/hysteretic_element.hpp"
#include "firmware/substructure/numerical_substructure.hpp"

namespace rths::host {
namespace {

std::string index_path(const JsonFields& fields, const std::string& key, int index) {
  return fields.field_path(key) + "/" + std::to_string(index);  // a JSON pointer, as every field path
}

// A square, symmetric n x n matrix (n from the first one read when n is 0).
Eigen::MatrixXd square_symmetric(const JsonFields& fields, const std::string& key, int& n) {
  const std::vector<std::vector<double>> rows = fields.matrix(key);
  const int size = static_cast<int>(rows.size());
  if (static_cast<int>(rows[0].size()) != size)
    fields.fail(fields.field_path(key), "must be square: " + std::to_string(size) + " rows of " +
                                            std::to_string(rows[0].size()) + " columns");
  if (n == 0) {
    if (size > kMaxDofs)
      fields.fail(fields.field_path(key), std::to_string(size) + " DOFs; the firmware holds at most " +
                                              std::to_string(kMaxDofs));
    n = size;
  } else if (size != n) {
    fields.fail(fields.field_path(key), "is " + std::to_string(size) + " x " + std::to_string(size) +
                                            ", the mass matrix is " + std::to_string(n) + " x " + std::to_string(n));
  }
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = rows[i][j];
  const double scale = m.cwiseAbs().maxCoeff();
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (std::abs(m(i, j) - m(j, i)) > 1e-12 * scale)
        fields.fail(index_path(fields, key, i) + "/" + std::to_string(j),
                    "must be symmetric: " + std::to_string(m(i, j)) + " against [" + std::to_string(j) + "][" +
                        std::to_string(i) + "] = " + std::to_string(m(j, i)));
  return m;
}

ElementConfiguration parse_spring(const JsonFields& spring, int dof_i, int dof_j) {
  ElementConfiguration e{};
  e.dof_i = dof_i;
  e.dof_j = dof_j;
  const std::string law = spring.text("law");
  if (law == "bilinear") {
    spring.only({"law", "stiffness", "post_yield_stiffness", "yield_deformation"});
    e.kind = ElementKind::bilinear_spring;
    e.stiffness[0] = spring.positive("stiffness");
    e.stiffness[1] = spring.non_negative("post_yield_stiffness");
    e.break_deformation[0] = spring.positive("yield_deformation");
  } else if (law == "trilinear") {
    spring.only({"law", "stiffnesses", "break_deformations"});
    e.kind = ElementKind::trilinear_spring;
    const std::vector<double> k = spring.numbers("stiffnesses");
    const std::vector<double> d = spring.numbers("break_deformations");
    if (k.size() != 3) spring.fail(spring.field_path("stiffnesses"), "needs three stiffnesses (the three branches)");
    if (d.size() != 2) spring.fail(spring.field_path("break_deformations"), "needs the two corner deformations");
    for (int i = 0; i < 3; ++i) e.stiffness[i] = k[i];
    e.break_deformation[0] = d[0];
    e.break_deformation[1] = d[1];
  } else if (law == "bouc_wen") {
    spring.only({"law", "stiffness", "post_yield_ratio", "yield_deformation", "a", "beta", "gamma", "exponent"});
    e.kind = ElementKind::bouc_wen_spring;
    e.stiffness[0] = spring.positive("stiffness");
    e.post_yield_ratio = spring.non_negative("post_yield_ratio");
    e.break_deformation[0] = spring.positive("yield_deformation");
    e.bouc_wen_a = spring.number_or("a", 1.0);
    e.bouc_wen_beta = spring.number_or("beta", 0.5);
    e.bouc_wen_gamma = spring.number_or("gamma", 0.5);
    e.bouc_wen_exponent = static_cast<int>(spring.integer_or("exponent", 1));
  } else {
    spring.fail(spring.field_path("law"), "unknown spring law '" + law + "' (known: bilinear, trilinear, bouc_wen)");
  }
  return e;
}

// "storeys": a shear building, storey 1 on the ground. Each storey's mass sits at its floor
// DOF; its linear stiffness and damping act on its drift; an optional hysteretic spring and
// P-Delta act on the same drift.
void parse_storeys(const JsonFields& fields, MdofPartition& p, Eigen::MatrixXd& mass, Eigen::MatrixXd& damping,
                   Eigen::MatrixXd& stiffness) {
  const nlohmann::json& list = fields.raw("storeys");
  if (!list.is_array() || list.empty()) fields.fail(fields.field_path("storeys"), "must be a non-empty array of storeys");
  if (list.size() > std::size_t(kMaxDofs))
    fields.fail(fields.field_path("storeys"), std::to_string(list.size()) + " storeys; the firmware holds at most " +
                                                  std::to_string(kMaxDofs) + " DOFs");
  const int n = static_cast<int>(list.size());
  p.dofs = n;
  mass = Eigen::MatrixXd::Zero(n, n);
  damping = Eigen::MatrixXd::Zero(n, n);
  stiffness = Eigen::MatrixXd::Zero(n, n);
  for (int s = 0; s < n; ++s) {
    const JsonFields storey(list[s], fields.file(), index_path(fields, "storeys", s));
    storey.only({"mass", "stiffness", "damping", "spring", "p_delta"});
    mass(s, s) = storey.positive("mass");
    const double k = storey.number_or("stiffness", 0.0);
    const double c = storey.number_or("damping", 0.0);
    if (k < 0) storey.fail(storey.field_path("stiffness"), "must not be negative");
    if (c < 0) storey.fail(storey.field_path("damping"), "must not be negative");
    const int below = s - 1;  // kGroundDof for the first storey
    const auto add_drift = [&](Eigen::MatrixXd& m, double value) {
      m(s, s) += value;
      if (below >= 0) {
        m(below, below) += value;
        m(s, below) -= value;
        m(below, s) -= value;
      }
    };
    add_drift(stiffness, k);
    add_drift(damping, c);
    StructureConfiguration& c_out = p.structure;
    if (storey.has("spring")) c_out.elements[c_out.element_count++] = parse_spring(storey.object("spring"), s, below);
    if (storey.has("p_delta")) {
      const JsonFields p_delta = storey.object("p_delta");
      p_delta.only({"gravity_load", "height"});
      ElementConfiguration e{};
      e.kind = ElementKind::p_delta;
      e.dof_i = s;
      e.dof_j = below;
      e.gravity_load = p_delta.number("gravity_load");
      e.height = p_delta.positive("height");
      c_out.elements[c_out.element_count++] = e;
    }
  }
}

Eigen::MatrixXd classical_damping(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& stiffness,
                                  const std::vector<double>& ratios, std::vector<double>& frequencies_hz) {
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(stiffness, mass);
  const Eigen::MatrixXd& phi = modes.eigenvectors();  // M-orthonormal
  Eigen::VectorXd weights(mass.rows());
  frequencies_hz.clear();
  for (int i = 0; i < mass.rows(); ++i) {
    const double w = std::sqrt(std::max(modes.eigenvalues()(i), 0.0));
    frequencies_hz.push_back(w / (2 * M_PI));
    weights(i) = ratios.empty() ? 0.0 : 2.0 * ratios[i] * w;
  }
  return mass * phi * weights.asDiagonal() * phi.transpose() * mass;
}

}  // namespace

bool MdofPartition::nonlinear() const {
  for (int e = 0; e < structure.element_count; ++e)
    if (structure.elements[e].kind != ElementKind::p_delta) return true;
  return false;
}

Eigen::MatrixXd element_initial_stiffness(const StructureConfiguration& structure, ElementSet set) {
  const int n = structure.dofs;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n, n);
  for (int e = 0; e < structure.element_count; ++e) {
    ElementParameters parameters;
    const char* problem = "";
    if (make_element_parameters(structure.elements[e], n, parameters, problem) != Status::ok) continue;
    const bool is_p_delta = parameters.kind == ElementKind::p_delta;
    if ((set == ElementSet::p_delta && !is_p_delta) || (set == ElementSet::springs && is_p_delta)) continue;
    const double value = double(parameters.kind == ElementKind::p_delta ? parameters.geometric_stiffness
                                                                         : parameters.initial_stiffness);
    const int i = parameters.dof_i, j = parameters.dof_j;
    k(i, i) += value;
    if (j != kGroundDof) {
      k(j, j) += value;
      k(i, j) -= value;
      k(j, i) -= value;
    }
  }
  return k;
}

MdofPartition scaled_partition(const MdofPartition& p, double frequency_scale, double specimen_stiffness_ratio) {
  MdofPartition s = p;
  const int a = p.actuated_dof, n = p.dofs;
  Eigen::MatrixXd mass = p.mass, damping = p.damping;
  mass(a, a) -= p.specimen_mass;
  damping(a, a) -= p.specimen_damping;
  mass /= frequency_scale * frequency_scale;
  damping /= frequency_scale;
  s.specimen_stiffness = p.specimen_stiffness * specimen_stiffness_ratio;
  s.mass = mass;
  s.mass(a, a) += p.specimen_mass;
  s.damping = damping;
  s.damping(a, a) += p.specimen_damping;
  s.stiffness(a, a) += s.specimen_stiffness - p.specimen_stiffness;
  s.linear_stiffness(a, a) += s.specimen_stiffness - p.specimen_stiffness;
  classical_damping(s.mass, s.stiffness, {}, s.mode_frequencies_hz);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      s.structure.mass[i][j] = mass(i, j);
      s.structure.damping[i][j] = damping(i, j);
    }
    s.structure.earthquake_mass[i] = (s.mass * s.influence)(i);
  }
  s.structure.physical_stiffness_estimate[0] = s.specimen_stiffness;
  s.structure.reference_mode_frequency_hz = s.mode_frequencies_hz.front();
  return s;
}

MdofPartition parse_mdof_partition(const JsonFields& fields, std::uint32_t rate_hz) {
  fields.only({"recipe", "integrator", "time_step", "mass", "stiffness", "damping", "storeys", "rayleigh",
               "modal_damping_ratios", "influence", "actuated_dof", "specimen"});
  MdofPartition p;
  StructureConfiguration& c = p.structure;
  Eigen::MatrixXd mass, damping, stiffness;
  if (fields.has("storeys")) {
    for (const char* key : {"mass", "stiffness", "damping"})
      if (fields.has(key)) fields.fail(fields.field_path(key), "give either storeys or matrices, not both");
    parse_storeys(fields, p, mass, damping, stiffness);
  } else {
    int n = 0;
    mass = square_symmetric(fields, "mass", n);
    stiffness = fields.has("stiffness") ? square_symmetric(fields, "stiffness", n) : Eigen::MatrixXd::Zero(n, n);
    damping = fields.has("damping") ? square_symmetric(fields, "damping", n) : Eigen::MatrixXd::Zero(n, n);
    p.dofs = n;
  }
  const int n = p.dofs;
  // The explicit integrator inverts the numerical mass: it must be positive definite.
  const Eigen::LLT<Eigen::MatrixXd> mass_factor(mass);
  if (mass_factor.info() != Eigen::Success)
    fields.fail(fields.field_path(fields.has("storeys") ? "storeys" : "mass"), "the mass matrix must be positive definite");

  c.dofs = n;
  c.time_step = 1.0 / double(rate_hz);
  const std::string integrator = fields.text_or("integrator", "chen_ricles");
  if (integrator == "newmark_average") {
    c.integrator = Integrator::newmark_average;
  } else if (integrator != "chen_ricles") {
    fields.fail(fields.field_path("integrator"), "unknown integrator '" + integrator + "' (known: chen_ricles, newmark_average)");
  }

  p.influence = Eigen::VectorXd::Ones(n);
  if (fields.has("influence")) {
    const std::vector<double> influence = fields.numbers("influence");
    if (static_cast<int>(influence.size()) != n)
      fields.fail(fields.field_path("influence"), "has " + std::to_string(influence.size()) + " entries, the structure " +
                                                      std::to_string(n) + " DOFs");
    for (int i = 0; i < n; ++i) p.influence(i) = influence[i];
  }
  const long actuated = fields.integer_or("actuated_dof", 0);
  if (actuated < 0 || actuated >= n)
    fields.fail(fields.field_path("actuated_dof"), "must be a DOF index, 0 to " + std::to_string(n - 1));
  p.actuated_dof = static_cast<int>(actuated);

  const JsonFields specimen = fields.object("specimen");
  specimen.only({"mass", "damping", "stiffness"});
  p.specimen_mass = specimen.non_negative("mass");
  p.specimen_damping = specimen.non_negative("damping");
  p.specimen_stiffness = specimen.non_negative("stiffness");

  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      c.mass[i][j] = mass(i, j);
      c.stiffness[i][j] = stiffness(i, j);
    }
  c.actuators = 1;
  c.actuator_dof[0] = p.actuated_dof;
  c.physical_damping_estimate[0] = p.specimen_damping;
  c.physical_stiffness_estimate[0] = p.specimen_stiffness;

  // The whole structure: numerical part (with the elements' initial and P-Delta stiffness) plus
  // the specimen at the actuated DOF.
  const int a = p.actuated_dof;
  p.mass = mass;
  p.mass(a, a) += p.specimen_mass;
  p.stiffness = stiffness + element_initial_stiffness(c);
  p.stiffness(a, a) += p.specimen_stiffness;
  p.linear_stiffness = p.stiffness - element_initial_stiffness(c, ElementSet::springs);
  const Eigen::LLT<Eigen::MatrixXd> stiffness_factor(p.stiffness);
  if (stiffness_factor.info() != Eigen::Success)
    fields.fail(fields.field_path(fields.has("storeys") ? "storeys" : "stiffness"),
                "the whole structure's stiffness (numerical part, P-Delta, specimen) must be positive definite");

  const int damping_forms = int(fields.has("damping") || (fields.has("storeys") && damping.norm() > 0)) +
                            int(fields.has("rayleigh")) + int(fields.has("modal_damping_ratios"));
  if (damping_forms > 1)
    fields.fail(fields.field_path("rayleigh"), "give one damping form: damping (matrix or storeys), rayleigh or modal_damping_ratios");
  Eigen::MatrixXd whole_damping = damping;
  whole_damping(a, a) += p.specimen_damping;
  classical_damping(p.mass, p.stiffness, {}, p.mode_frequencies_hz);
  if (fields.has("rayleigh")) {
    const JsonFields rayleigh = fields.object("rayleigh");
    rayleigh.only({"modes", "damping_ratios"});
    const std::vector<double> modes = rayleigh.numbers("modes");
    const std::vector<double> ratios = rayleigh.numbers("damping_ratios");
    if (modes.size() != 2 || ratios.size() != 2)
      rayleigh.fail(rayleigh.field_path("modes"), "needs two modes (1-based) and their two damping_ratios");
    double w[2];
    for (int i = 0; i < 2; ++i) {
      const int mode = static_cast<int>(modes[i]);
      if (mode != modes[i] || mode < 1 || mode > n)
        rayleigh.fail(rayleigh.field_path("modes"), "modes are 1 to " + std::to_string(n));
      if (!(ratios[i] >= 0 && ratios[i] < 1)) rayleigh.fail(rayleigh.field_path("damping_ratios"), "must be 0 to 1");
      w[i] = 2 * M_PI * p.mode_frequencies_hz[mode - 1];
    }
    if (!(std::abs(w[0] - w[1]) > 1e-9 * w[1])) rayleigh.fail(rayleigh.field_path("modes"), "must be two different modes");
    const double denominator = w[1] * w[1] - w[0] * w[0];
    const double a0 = 2.0 * w[0] * w[1] * (ratios[0] * w[1] - ratios[1] * w[0]) / denominator;
    const double a1 = 2.0 * (ratios[1] * w[1] - ratios[0] * w[0]) / denominator;
    whole_damping = a0 * p.mass + a1 * p.stiffness;
  } else if (fields.has("modal_damping_ratios")) {
    const std::vector<double> ratios = fields.numbers("modal_damping_ratios");
    if (static_cast<int>(ratios.size()) != n)
      fields.fail(fields.field_path("modal_damping_ratios"), "needs one ratio per mode (" + std::to_string(n) + ")");
    for (double r : ratios)
      if (!(r >= 0 && r < 1)) fields.fail(fields.field_path("modal_damping_ratios"), "ratios must be 0 to 1");
    whole_damping = classical_damping(p.mass, p.stiffness, ratios, p.mode_frequencies_hz);
  }
  p.damping = whole_damping;
  // The numerical part's damping: the whole structure's less the specimen's own.
  Eigen::MatrixXd numerical_damping = whole_damping;
  numerical_damping(a, a) -= p.specimen_damping;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) c.damping[i][j] = numerical_damping(i, j);
    c.earthquake_mass[i] = (p.mass * p.influence)(i);
  }
  c.reference_mode_frequency_hz = p.mode_frequencies_hz.front();

  StructureProblem problem;
  NumericalSubstructure check;
  if (check.configure(c, problem) != Status::ok)
    fields.fail(problem.index >= 0 ? fields.field_path(problem.field) + "/" + std::to_string(problem.index)
                                   : fields.field_path(problem.field),
                problem.problem);
  return p;
}

}  // namespace rths::host
