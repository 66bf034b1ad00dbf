#include "host-tools/analysis/rths_loop_model.hpp"

#include <stdexcept>

#include "host-tools/design/butterworth_filter.hpp"

namespace rths::host {
namespace {

// Row vectors over [state..., ag]: each signal of the loop as a linear function of the loop
// state at tick k (or time t) and the ground acceleration.
using Row = Eigen::RowVectorXd;

struct Layout {
  int plant, filter, structure, controller, latency, n;
};

void check_plant(const StateSpace& plant) {
  if (plant.inputs() != 1 || plant.outputs() != 1) throw std::invalid_argument("plant must be SISO");
  if (plant.d.norm() != 0.0) throw std::invalid_argument("plant must be strictly proper");
  // Force from C, CA, CA^2 needs C B = C A B = 0 (relative degree >= 3).
  const double scale = (plant.c * plant.a * plant.a * plant.b).norm() + 1e-300;
  if (std::abs((plant.c * plant.b)(0, 0)) > 1e-9 * scale || std::abs((plant.c * plant.a * plant.b)(0, 0)) > 1e-9 * scale)
    throw std::invalid_argument("plant relative degree must be at least 3 (the specimen force uses x_m'')");
}

// The rows of the plant, filter and controller states, alike in discrete time (the next
// state) and continuous time (the derivative): only what drives each block differs, the
// plant's input (the command, after any I/O latency) and the controller's desired
// displacement (x_d(k+1) in the tick, x in the idealised loop).
void assemble_blocks(const Layout& l, const StateSpace& plant, const StateSpace& filter, const StateSpace& controller,
                     const Row& plant_input, const Row& measured, const Row& controller_desired, const Row& filtered,
                     Eigen::MatrixXd& rows) {
  const auto n = rows.cols();
  for (int i = 0; i < plant.states(); ++i) {
    Row r = Row::Zero(n);
    r.segment(l.plant, plant.states()) = plant.a.row(i);
    rows.row(l.plant + i) = r + plant.b(i, 0) * plant_input;
  }
  for (int i = 0; i < filter.states(); ++i) {
    Row r = filter.b(i, 0) * measured;
    r.segment(l.filter, filter.states()) += filter.a.row(i);
    rows.row(l.filter + i) = r;
  }
  for (int i = 0; i < controller.states(); ++i) {
    Row r = controller.b(i, 0) * controller_desired + controller.b(i, 1) * filtered;
    r.segment(l.controller, controller.states()) += controller.a.row(i);
    rows.row(l.controller + i) = r;
  }
}

// The loop as a state-space system from its [A | B] rows, with the outputs structure
// displacement and measured actuator displacement.
StateSpace loop_from_rows(const Eigen::MatrixXd& rows, const Row& displacement, const Row& measured, int inputs = 1) {
  const auto n = rows.rows();
  StateSpace loop;
  loop.a = rows.leftCols(n);
  loop.b = rows.rightCols(inputs);
  loop.c = Eigen::MatrixXd::Zero(2, n);
  loop.c.row(0) = displacement.head(n);
  loop.c.row(1) = measured.head(n);
  loop.d = Eigen::MatrixXd::Zero(2, inputs);
  return loop;
}

}  // namespace

StateSpace image_controller(const CoefficientImage& image) {
  const int n = image.controller_order;
  StateSpace s;
  s.a = Eigen::MatrixXd(n, n);
  s.b = Eigen::MatrixXd(n, 2);
  s.c = Eigen::MatrixXd(1, n);
  s.d = Eigen::MatrixXd(1, 2);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) s.a(i, j) = image.a[i][j];
    s.b(i, 0) = image.b[i][0];
    s.b(i, 1) = image.b[i][1];
    s.c(0, i) = image.c[i];
  }
  s.d(0, 0) = image.d[0];
  s.d(0, 1) = image.d[1];
  return s;
}

StateSpace image_filter(const CoefficientImage& image) {
  return biquad_cascade_system(image.feedback_filter, image.filter_sections);
}

StrategyModel strategy_from_image(const std::string& name, const CoefficientImage& image) {
  StrategyModel m;
  m.name = name;
  m.image = image;
  const double period = 1.0 / image.sample_rate_hz;
  m.continuous_controller = inverse_tustin(image_controller(image), period, 0.0);
  m.continuous_filter = inverse_tustin(image_filter(image), period, 0.0);
  return m;
}

namespace {

// The 1-DOF tick loop with either the ground acceleration as its one input or, for the
// converters' rounding and the sensors' noise (converter_inputs), three: what the DAC adds to
// the command it writes, what the displacement channel adds to x_m as the controller reads it,
// what the force channel adds to f_m as the integrator reads it.
StateSpace sdof_discrete_loop(const PartitionedStructure& s, const StateSpace& plant_continuous, const CoefficientImage& image,
                              double period, int latency, bool converter_inputs) {
  check_plant(plant_continuous);
  if (!(s.numerical_mass > 0)) throw std::invalid_argument("numerical mass must be positive for the explicit integrator");
  if (latency < 0) throw std::invalid_argument("latency must not be negative");
  const StateSpace plant = zero_order_hold(plant_continuous, period);
  const StateSpace filter = image_filter(image);
  const StateSpace controller = image_controller(image);
  Layout l;
  l.plant = 0;
  l.filter = plant.states();
  l.structure = l.filter + filter.states();
  l.controller = l.structure + 2;
  l.latency = l.controller + controller.states();
  l.n = l.latency + latency;
  const int n = l.n, inputs = converter_inputs ? 3 : 1;
  const auto zero = [&] { return Row::Zero(n + inputs); };

  Row measured = zero();
  measured.segment(l.plant, plant.states()) = plant_continuous.c;
  Row force = zero();
  force.segment(l.plant, plant.states()) = s.physical_stiffness * plant_continuous.c +
                                           s.physical_damping * plant_continuous.c * plant_continuous.a +
                                           s.physical_mass * plant_continuous.c * plant_continuous.a * plant_continuous.a;
  Row ground = zero(), read_measured = measured, read_force = force;
  if (converter_inputs) {
    read_measured(n + 1) = 1;
    read_force(n + 2) = 1;
  } else {
    ground(n) = 1;
  }
  // The continuous plant's state and the ZOH plant's state are the same coordinates.
  Row filtered = filter.d(0, 0) * read_measured;
  filtered.segment(l.filter, filter.states()) += filter.c;
  Row displacement = zero(), velocity = zero();
  displacement(l.structure) = 1;
  velocity(l.structure + 1) = 1;
  const double alpha = 4 * s.numerical_mass /
                       (4 * s.numerical_mass + 2 * period * s.damping() + period * period * s.stiffness());
  const Row acceleration =
      (-s.mass() * ground - s.numerical_damping * velocity - s.numerical_stiffness * displacement - read_force) / s.numerical_mass;
  const Row next_displacement = displacement + period * velocity + period * period * alpha * acceleration;
  const Row next_velocity = velocity + period * alpha * acceleration;
  Row command = controller.d(0, 0) * next_displacement + controller.d(0, 1) * filtered;
  for (int i = 0; i < controller.states(); ++i) command(l.controller + i) += controller.c(0, i);

  Eigen::MatrixXd next = Eigen::MatrixXd::Zero(n, n + inputs);  // [A | B]
  Row applied = command;
  if (latency > 0) {
    applied = zero();
    applied(l.latency + latency - 1) = 1;  // the oldest command in the line
    next.row(l.latency) = command;
    for (int i = 1; i < latency; ++i) next(l.latency + i, l.latency + i - 1) = 1;
  }
  if (converter_inputs) applied(n) += 1;  // the DAC's step on the command it writes
  assemble_blocks(l, plant, filter, controller, applied, read_measured, next_displacement, filtered, next);
  next.row(l.structure) = next_displacement;
  next.row(l.structure + 1) = next_velocity;
  return loop_from_rows(next, displacement, measured, inputs);
}

}  // namespace

StateSpace discrete_rths_loop(const PartitionedStructure& s, const StateSpace& plant_continuous, const CoefficientImage& image,
                              double period, int latency) {
  return sdof_discrete_loop(s, plant_continuous, image, period, latency, false);
}

StateSpace discrete_rths_loop_converter_inputs(const PartitionedStructure& s, const StateSpace& plant_continuous,
                                               const CoefficientImage& image, double period, int latency) {
  return sdof_discrete_loop(s, plant_continuous, image, period, latency, true);
}

StateSpace discrete_rths_loop(const MdofPartition& p, const StateSpace& plant_continuous, const CoefficientImage& image,
                              double period, int latency) {
  check_plant(plant_continuous);
  if (latency < 0) throw std::invalid_argument("latency must not be negative");
  const int dofs = p.dofs, a_dof = p.actuated_dof;
  const StateSpace plant = zero_order_hold(plant_continuous, period);
  const StateSpace filter = image_filter(image);
  const StateSpace controller = image_controller(image);
  Layout l;
  l.plant = 0;
  l.filter = plant.states();
  l.structure = l.filter + filter.states();
  l.controller = l.structure + 2 * dofs;
  l.latency = l.controller + controller.states();
  l.n = l.latency + latency;
  const int n = l.n, ag = n;
  const auto zero = [&] { return Row::Zero(n + 1); };
  Row measured = zero();
  measured.segment(l.plant, plant.states()) = plant_continuous.c;
  Row force = zero();
  force.segment(l.plant, plant.states()) = p.specimen_stiffness * plant_continuous.c +
                                           p.specimen_damping * plant_continuous.c * plant_continuous.a +
                                           p.specimen_mass * plant_continuous.c * plant_continuous.a * plant_continuous.a;
  Row filtered = filter.d(0, 0) * measured;
  filtered.segment(l.filter, filter.states()) += filter.c;
  // The numerical part: the whole structure less the specimen at the actuated DOF.
  Eigen::MatrixXd mass = p.mass, damping = p.damping, stiffness = p.stiffness;
  mass(a_dof, a_dof) -= p.specimen_mass;
  damping(a_dof, a_dof) -= p.specimen_damping;
  stiffness(a_dof, a_dof) -= p.specimen_stiffness;
  Eigen::MatrixXd integration = 4 * mass + 2 * period * p.damping + period * period * p.stiffness;
  const Eigen::MatrixXd alpha = integration.partialPivLu().solve(4 * mass);
  const Eigen::MatrixXd mass_inverse = mass.inverse();
  // Rows of d (displacements) and v (velocities) over the loop state.
  Eigen::MatrixXd displacement = Eigen::MatrixXd::Zero(dofs, n + 1), velocity = Eigen::MatrixXd::Zero(dofs, n + 1);
  for (int i = 0; i < dofs; ++i) {
    displacement(i, l.structure + i) = 1;
    velocity(i, l.structure + dofs + i) = 1;
  }
  Eigen::MatrixXd load = -(p.mass * p.influence) * Row::Unit(n + 1, ag);
  load.row(a_dof) -= force;
  const Eigen::MatrixXd acceleration = mass_inverse * (load - damping * velocity - stiffness * displacement);
  const Eigen::MatrixXd next_displacement = displacement + period * velocity + period * period * alpha * acceleration;
  const Eigen::MatrixXd next_velocity = velocity + period * alpha * acceleration;
  const Row desired = next_displacement.row(a_dof);
  Row command = controller.d(0, 0) * desired + controller.d(0, 1) * filtered;
  for (int i = 0; i < controller.states(); ++i) command(l.controller + i) += controller.c(0, i);

  Eigen::MatrixXd next = Eigen::MatrixXd::Zero(n, n + 1);  // [A | B]
  Row applied = command;
  if (latency > 0) {
    applied = zero();
    applied(l.latency + latency - 1) = 1;
    next.row(l.latency) = command;
    for (int i = 1; i < latency; ++i) next(l.latency + i, l.latency + i - 1) = 1;
  }
  assemble_blocks(l, plant, filter, controller, applied, measured, desired, filtered, next);
  next.middleRows(l.structure, dofs) = next_displacement;
  next.middleRows(l.structure + dofs, dofs) = next_velocity;
  return loop_from_rows(next, displacement.row(a_dof), measured);
}

StateSpace continuous_rths_loop(const PartitionedStructure& s, const StateSpace& plant, const StateSpace& controller,
                                const StateSpace& filter) {
  check_plant(plant);
  if (!(s.numerical_mass > 0)) throw std::invalid_argument("numerical mass must be positive");
  if (controller.inputs() != 2) throw std::invalid_argument("controller must have two inputs");
  Layout l;
  l.plant = 0;
  l.filter = plant.states();
  l.structure = l.filter + filter.states();
  l.controller = l.structure + 2;
  l.n = l.controller + controller.states();
  const int n = l.n, ag = n;
  const auto zero = [&] { return Row::Zero(n + 1); };
  Row measured = zero();
  measured.segment(l.plant, plant.states()) = plant.c;
  Row force = zero();
  force.segment(l.plant, plant.states()) =
      s.physical_stiffness * plant.c + s.physical_damping * plant.c * plant.a + s.physical_mass * plant.c * plant.a * plant.a;
  Row filtered = filter.d(0, 0) * measured;
  filtered.segment(l.filter, filter.states()) += filter.c;
  Row displacement = zero(), velocity = zero(), ground = zero();
  displacement(l.structure) = 1;
  velocity(l.structure + 1) = 1;
  ground(ag) = 1;
  const Row acceleration = (-s.mass() * ground - s.numerical_damping * velocity - s.numerical_stiffness * displacement - force) /
                           s.numerical_mass;
  Row command = controller.d(0, 0) * displacement + controller.d(0, 1) * filtered;
  for (int i = 0; i < controller.states(); ++i) command(l.controller + i) += controller.c(0, i);
  Eigen::MatrixXd derivative = Eigen::MatrixXd::Zero(n, n + 1);
  assemble_blocks(l, plant, filter, controller, command, measured, displacement, filtered, derivative);
  derivative.row(l.structure) = velocity;
  derivative.row(l.structure + 1) = acceleration;
  return loop_from_rows(derivative, displacement, measured);
}

}  // namespace rths::host
