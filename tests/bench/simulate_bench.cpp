// `smcpc simulate` of the paper experiment (2,400 steps, 3 agents) without
// file output: the counter realtime_factor is simulated time / wall time.
//
//   build/bin/simulate_bench

#include <benchmark/benchmark.h>

#include "smcpc/config/load.hpp"
#include "smcpc/runtime/lockstep_simulation.hpp"
#include "smcpc/transport/inprocess_bus.hpp"

namespace {

void BM_SimulatePaperExperiment(benchmark::State& state) {
  const auto scenario =
      smcpc::config::load_scenario(SMCPC_SOURCE_DIR "/config/paper-experiment.yaml");
  const double simulated =
      static_cast<double>(scenario.timing.steps()) * scenario.timing.sample_time;
  for (auto _ : state) {
    smcpc::transport::InProcessBus bus;
    smcpc::runtime::LockstepSimulation sim(scenario, bus);
    sim.run();
    benchmark::DoNotOptimize(sim.trajectory().rows.data());
  }
  state.counters["realtime_factor"] = benchmark::Counter(
      simulated * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_SimulatePaperExperiment)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
