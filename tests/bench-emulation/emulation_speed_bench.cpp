// How fast the host-emulation board runs a test, in multiples of real time: the counter
// "x_real_time" is simulated seconds per CPU second, on one core (CPU time, because
// the shared CI machines make wall-clock time noisy).
#include <benchmark/benchmark.h>

#include "bsp/host-emu/lockstep_emulation.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/run/rths_test_run.hpp"

namespace {

// A 10-story shear building: the specimen is the first story's column (actuator on DOF 0), the
// numerical part the stories above and the rest of the first story.
rths::StructureConfiguration ten_story_building(const rths::StructureConfiguration& thesis) {
  rths::StructureConfiguration c = thesis;
  c.dofs = 10;
  const double story_mass = 0.5, story_stiffness = 4000.0;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) c.mass[i][j] = c.damping[i][j] = c.stiffness[i][j] = 0.0;
  for (int i = 0; i < 10; ++i) {
    c.mass[i][i] = story_mass;
    c.earthquake_mass[i] = story_mass;
    c.stiffness[i][i] = (i < 9 ? 2.0 : 1.0) * story_stiffness;
    if (i + 1 < 10) c.stiffness[i][i + 1] = c.stiffness[i + 1][i] = -story_stiffness;
  }
  c.earthquake_mass[0] += thesis.earthquake_mass[0] - thesis.mass[0][0];  // the specimen's mass
  c.rayleigh_mass_coefficient = 0.5;
  c.rayleigh_stiffness_coefficient = 2e-4;
  return c;
}

void run_and_count(benchmark::State& state, const rths::EmulationInputs& inputs) {
  for (auto _ : state) {
    const rths::EmulationResult result = rths::run_lockstep_emulation(inputs);
    if (result.status != rths::Status::ok) {
      state.SkipWithError(rths::describe(result.status));
      return;
    }
    benchmark::DoNotOptimize(result.summary.checksum);
  }
  const double simulated_seconds = double(inputs.ticks) / rths::kThesisTickRateHz;
  state.counters["x_real_time"] =
      benchmark::Counter(simulated_seconds * state.iterations(), benchmark::Counter::kIsRate);
}

const rths::host::TestSetup& thesis_setup() {
  static const rths::host::TestSetup setup =
      rths::host::read_test_file(std::string(RTHS_SOURCE_DIR) + "/examples/tests/thesis-worst-case-5hz.json");
  return setup;
}

void BM_ThesisOneDof(benchmark::State& state) { run_and_count(state, rths::host::emulation_inputs(thesis_setup())); }

void BM_TenStoryBuilding(benchmark::State& state) {
  rths::EmulationInputs inputs = rths::host::emulation_inputs(thesis_setup());
  inputs.structure = ten_story_building(inputs.structure);
  run_and_count(state, inputs);
}

}  // namespace

BENCHMARK(BM_ThesisOneDof)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TenStoryBuilding)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
