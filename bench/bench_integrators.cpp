// Integrator benchmarks.
//  BM_StepOverhead/<stepper>: one step of each stepper on the simulation's shape (3 blocks of 7503
//    DOFs) with a trivial force, i.e. the stepper's own cost per step (items = DOF updates).
//  WorkPrecision/<problem>/<stepper>/<k>: wall time of one run at dt_k, with the run's errors as
//    counters (err_<metric>), dt and dt/t_ref; bench/work_precision.py makes the table and plot.
#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "bench_context.hpp"
#include "integrators/gear.hpp"
#include "integrators/leapfrog.hpp"
#include "integrators/symplectic_euler.hpp"
#include "integrators/velocity_verlet.hpp"
#include "work_precision.hpp"
#ifdef VDEM_SOURCE_DIR  // the simulation layer is built
#include "work_precision_punch.hpp"
#endif

namespace {

// 3 blocks (x, y, angle) of n DOFs with F = -k q: the cheapest force that still depends on q.
class BlockSystem {
 public:
  explicit BlockSystem(std::size_t n) {
    for (int b = 0; b < 3; ++b) {
      q_[b].assign(n, 0.01 * b);
      v_[b].assign(n, 1.0);
      w_[b].assign(n, 1.0);
      f_[b].assign(n, 0.0);
      w_[b][0] = 0;  // one fixed DOF, as in a scene with walls
      blocks_[b] = {q_[b].data(), v_[b].data(), w_[b].data(), f_[b].data(), n};
    }
  }
  [[nodiscard]] std::span<const vdem::DofBlock> dof_blocks() const { return blocks_; }
  void compute_forces(double) {
    for (int b = 0; b < 3; ++b)
      for (std::size_t i = 0; i < q_[b].size(); ++i) f_[b][i] = -q_[b][i];
  }
  void commit() {}

 private:
  std::array<std::vector<double>, 3> q_, v_, w_, f_;
  std::array<vdem::DofBlock, 3> blocks_{};
};

template <class Stepper>
void BM_StepOverhead(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  BlockSystem s(n);
  Stepper st;
  st.initialize(s, 0);
  double t = 0;
  for (auto _ : state) {
    st.step(s, t, 1e-3);
    t += 1e-3;
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 3 *
                          static_cast<std::int64_t>(n));  // DOF updates per second
}
BENCHMARK(BM_StepOverhead<vdem::SymplecticEuler>)->Arg(7503);
BENCHMARK(BM_StepOverhead<vdem::Leapfrog>)->Arg(7503);
BENCHMARK(BM_StepOverhead<vdem::VelocityVerlet>)->Arg(7503);
BENCHMARK(BM_StepOverhead<vdem::Gear4>)->Arg(7503);
BENCHMARK(BM_StepOverhead<vdem::Gear5>)->Arg(7503);

template <class Problem, class Stepper>
void register_work_precision() {
  static Problem problem;  // lives for the program; benchmarks capture it
  const auto dts = problem.dts();
  for (std::size_t k = 0; k < dts.size(); ++k) {
    const double dt = dts[k];
    const std::string name = std::string("WorkPrecision/") + Problem::name + "/" + Stepper::name +
                             "/" + std::to_string(k);
    benchmark::RegisterBenchmark(name.c_str(), [dt](benchmark::State& state) {
      problem.template prepare<Stepper>(dt);
      std::size_t steps = 0;
      int rep = 0;
      for (auto _ : state) steps += problem.template run<Stepper>(dt, rep++).steps;
      const auto errs = problem.template errors<Stepper>(dt);
      const auto names = problem.metrics();
      for (std::size_t m = 0; m < names.size(); ++m) state.counters["err_" + names[m]] = errs[m];
      state.counters["dt"] = dt;
      state.counters["dt_over_tref"] = dt / problem.reference_time();
      state.counters["steps_per_run"] = static_cast<double>(steps) / rep;
    })->Unit(benchmark::kMicrosecond);
  }
}

template <class Problem>
void register_all_steppers() {
  register_work_precision<Problem, vdem::SymplecticEuler>();
  register_work_precision<Problem, vdem::Leapfrog>();
  register_work_precision<Problem, vdem::VelocityVerlet>();
  register_work_precision<Problem, vdem::Gear4>();
  register_work_precision<Problem, vdem::Gear5>();
}

}  // namespace

int main(int argc, char** argv) {
  register_all_steppers<vdem::bench::CollisionProblem<10>>();
  register_all_steppers<vdem::bench::CollisionProblem<1>>();
#ifdef VDEM_SOURCE_DIR
  register_all_steppers<vdem::bench::PunchAssemblyProblem>();
#endif
  vdem::bench::add_machine_context();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
