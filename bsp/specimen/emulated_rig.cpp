#include "bsp/specimen/emulated_rig.hpp"

#include "drivers/emulated/emulated_converters.hpp"

namespace rths {

Status EmulatedRig::configure(const EmulatedRigConfiguration& configuration) {
  const SensorModel& sensors = configuration.sensors;
  if ((sensors.dac_bits != 16 && sensors.dac_bits != 18) || sensors.io_latency_ticks < 0 ||
      sensors.io_latency_ticks > kMaxIoLatencyTicks || !(sensors.displacement_noise_rms >= 0) ||
      !(sensors.force_noise_rms >= 0) || sensors.displacement_sensor.units_per_volt == 0.0 ||
      sensors.force_sensor.units_per_volt == 0.0)
    return Status::bad_limit;
  // Only the chosen model is configured; the other stays as it was and is never stepped.
  TransferFunctionActuator candidate = actuator_;
  ServoHydraulicActuator physical_candidate = servo_hydraulic_;
  CsiActuator csi_candidate = csi_;
  Status status = Status::bad_structure;
  switch (configuration.actuator_model) {
    case ActuatorModel::transfer_function:
      status = candidate.configure(configuration.actuator, configuration.period);
      break;
    case ActuatorModel::servo_hydraulic:
      status = physical_candidate.configure(configuration.servo_hydraulic, configuration.specimen,
                                            configuration.period);
      break;
    case ActuatorModel::csi:
      status = csi_candidate.configure(configuration.csi, configuration.specimen, configuration.period);
      break;
  }
  if (status != Status::ok) return status;
  configuration_ = configuration;
  actuator_ = candidate;
  servo_hydraulic_ = physical_candidate;
  csi_ = csi_candidate;
  reset();
  return Status::ok;
}

void EmulatedRig::reset() {
  actuator_.reset();
  servo_hydraulic_.reset();
  csi_.reset();
  noise_.reseed(configuration_.sensors.noise_seed);
  dac_counts_ = 0;
  for (double& value : latency_line_) value = 0.0;
  latency_head_ = 0;
  last_command_ = 0.0;
  interlock_inputs = {};
  interlock_outputs = {};
}

double EmulatedRig::displacement() const {
  switch (configuration_.actuator_model) {
    case ActuatorModel::servo_hydraulic: return servo_hydraulic_.displacement();
    case ActuatorModel::csi: return csi_.displacement();
    case ActuatorModel::transfer_function: break;
  }
  return actuator_.displacement();
}

// The load cell sits between the actuator's rod and the specimen: it reads the force that moves
// the specimen, Me a + Ce v + Ke x, for both actuator models (for the physical one that is the
// piston's force A (p1 - p2) less the piston's own inertia and friction).
double EmulatedRig::force() const {
  switch (configuration_.actuator_model) {
    case ActuatorModel::servo_hydraulic: return servo_hydraulic_.load_cell_force();
    case ActuatorModel::csi: return csi_.load_cell_force();
    case ActuatorModel::transfer_function: break;
  }
  const SpecimenProperties& specimen = configuration_.specimen;
  return specimen.mass * actuator_.acceleration() + specimen.damping * actuator_.velocity() +
         specimen.stiffness * actuator_.displacement();
}

bool EmulatedRig::state_finite() const {
  const double x = displacement(), f = force();
  return x - x == 0.0 && f - f == 0.0;
}

AdcFrame EmulatedRig::read_adc() {
  const SensorModel& sensors = configuration_.sensors;
  const double displacement = EmulatedRig::displacement() + sensors.displacement_noise_rms * noise_.standard_normal();
  const double force_value = force() + sensors.force_noise_rms * noise_.standard_normal();
  AdcFrame frame;
  frame.displacement_counts = emulated_adc_convert((displacement - sensors.displacement_sensor.offset) /
                                                   sensors.displacement_sensor.units_per_volt);
  frame.force_counts =
      emulated_adc_convert((force_value - sensors.force_sensor.offset) / sensors.force_sensor.units_per_volt);
  return frame;
}

void EmulatedRig::advance() {
  const SensorModel& sensors = configuration_.sensors;
  const double volts = emulated_dac_volts(dac_counts_, sensors.dac_bits);
  const double command = volts * sensors.command_input.units_per_volt + sensors.command_input.offset;
  // Delay line: the command written now reaches the valve io_latency_ticks periods later.
  const int length = sensors.io_latency_ticks + 1;
  latency_line_[latency_head_] = command;
  const int oldest = (latency_head_ + 1) % length;
  const double applied = latency_line_[sensors.io_latency_ticks == 0 ? latency_head_ : oldest];
  latency_head_ = oldest;
  last_command_ = applied;
  switch (configuration_.actuator_model) {
    case ActuatorModel::transfer_function: actuator_.advance(applied); break;
    case ActuatorModel::servo_hydraulic: servo_hydraulic_.advance(applied); break;
    case ActuatorModel::csi: csi_.advance(applied); break;
  }
}

}  // namespace rths
