// One controller tick (output, then commit) and one filter step of the thesis H-infinity image
// in double, float and Q31 on the host. Compare the ratios within one run, not the times.
#include <benchmark/benchmark.h>

#include <cmath>

#include "firmware/signal/biquad_cascade.hpp"
#include "firmware/signal/q31_biquad_cascade.hpp"
#include "firmware/signal/q31_state_space_controller.hpp"
#include "firmware/signal/state_space_controller.hpp"
#include "tests/fixed-point/controller_runs.hpp"

namespace {

rths::CoefficientImage h_infinity_image() {
  for (const rths::host::StrategyModel& model : rths::fixed_point_test::thesis_strategies())
    if (model.image.strategy == static_cast<std::uint16_t>(rths::TrackingStrategy::h_infinity)) return model.image;
  return rths::make_inner_loop_only_image(1024);
}

// A slow sine, as the tick sees during a test (the values do not change the work done).
double desired_at(int k) { return 0.03 * std::sin(0.03 * k); }
double measured_at(int k) { return 0.029 * std::sin(0.03 * k - 0.1); }

template <class Controller>
void controller_tick(benchmark::State& state) {
  Controller controller;
  controller.configure(h_infinity_image());
  for (int k = 0; state.KeepRunning(); ++k) {
    benchmark::DoNotOptimize(controller.output(desired_at(k), measured_at(k)));
    controller.commit(desired_at(k), measured_at(k));
  }
}

template <class Filter>
void filter_step(benchmark::State& state) {
  Filter filter;
  filter.configure(h_infinity_image());
  for (int k = 0; state.KeepRunning(); ++k) benchmark::DoNotOptimize(filter.step(desired_at(k)));
}

}  // namespace

BENCHMARK(controller_tick<rths::FloatingPointStateSpaceController<double>>);
BENCHMARK(controller_tick<rths::FloatingPointStateSpaceController<float>>);
BENCHMARK(controller_tick<rths::Q31StateSpaceController>);
BENCHMARK(filter_step<rths::FloatingPointBiquadCascade<double>>);
BENCHMARK(filter_step<rths::FloatingPointBiquadCascade<float>>);
BENCHMARK(filter_step<rths::Q31BiquadCascade>);
BENCHMARK_MAIN();
