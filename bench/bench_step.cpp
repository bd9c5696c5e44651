// Benchmarks of the whole time step of sim/simulation.hpp.
//
// Scene: the settled 7503-disk bed of scenes/paper/base.toml under the 1 in punch, with the Table-1
// laws of scenes/paper/km-50.toml (PaperModel: Walton–Braun + Coulomb + rolling spring) and of
// scenes/paper/km-0.toml (NoRollingModel, K^m = 0). Walls and punch use NoRollingModel with f = 0,
// as vdem run does for these cases. The packing comes from $VDEM_PACKING or --packing=FILE; without
// either it is deposited once (vdem::deposit on base.toml, a few minutes) into
// <build>/bench-cache/ and reused while its deposition key matches.
//
// Every run starts from the same settled state at t = 0 (punch touching the bed, contact history
// restored from the packing), so repeated runs
// time the same steps. Counters:
//   per_particle_step = time per iteration / N (CPU time of the calling thread unless the benchmark
//                       says UseRealTime), in seconds with an SI prefix;
//   wall_ns_pps       = wall-clock ns per particle-step of the timed loop (always wall time);
//   contacts, pairs   = touching pairs and Verlet candidate pairs at the end of the run.
//
// BM_Step<Model>          one velocity Verlet step (kick-drift, compute_forces with the last kick
//                         in its gather, commit), 1 thread
// BM_StepTyped<Model>     BM_Step with the disks of two types, unlike pairs K^n 0.1 % stiffer:
//                         the pair kernel with a law set per pair of types
// BM_FusedSteps<Model>    54-step batches (vdem run's steps between two observations) as separate
//                         passes, as BM_Step's steps and as one VelocityVerlet::advance,
//                         interleaved: ns per particle-step of each and their ratios; fails if
//                         the three runs' kinematics are not bitwise equal
// BM_LedgerOff<Model>     the same 54-step advances with the energy ledger (Model) and without it
//                         (Model::WithoutLedger: no loss sums in the pair kernel and the sides),
//                         interleaved batch by batch, one thread: on_ns, off_ns per particle-step
//                         and off_over_on; fails if the two runs' kinematics are not bitwise equal.
//                         BM_Step and BM_FusedSteps also run <Model, ledger off> variants.
// BM_ComputeForces<Model> compute_forces only, same state every call (no rebuild, no commit)
// BM_StepThreads/T        BM_Step with PaperModel on T threads (wall time); speedup = 1-thread
//                         wall / T-thread wall of the runs just before it, in the same process
// BM_TwoCores             the 2-thread step (50-step advances, as vdem run) against each core
//                         alone and against two independent runs at once, interleaved:
//                         speed-ups, ceiling, efficiency
// BM_HostCeiling/2        the speed-up two threads can have on this machine now: independent
//                         multiply-add sweeps, 1 vs 2 threads, L1-resident (`ceiling`) and over
//                         half the step's data per thread (`stream_ceiling`); `handoff_ns`, one
//                         cache line moved between the cores
// BM_StepPerN/N           cost per particle-step for N disks on a jittered hexagonal lattice
//                         (nearly monodisperse, R = a/2 (1.005 + U[-0.01, 0.01]), 2.56-2.75
//                         contacts per disk, overlaps <= 3 % of R), no gravity, walls or punch,
//                         small random velocities (|v| <= 0.01 in/s); PaperModel, 1 thread. Each N
//                         times the first 200 steps from the lattice (repeated from a copy of
//                         it for small N); contacts_per_disk = touching pairs per disk, mean
//                         over the timed steps.
// BM_StepScaling          those four sizes stepped in turns in one run (the host's changes hit
//                         all alike): ns_N per size, max_over_min, sweep_GBps
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "bench_cache.hpp"
#include "bench_context.hpp"
#include "contact/model.hpp"
#include "integrators/velocity_verlet.hpp"
#include "sim/build.hpp"
#include "sim/h5io.hpp"
#include "sim/particles.hpp"
#include "sim/run.hpp"
#include "sim/scene.hpp"
#include "sim/simulation.hpp"
#include "step_lattice.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string g_packing;  // from --packing=FILE or $VDEM_PACKING; empty = deposit into the cache

std::string scene_path(const char* name) {
  return std::string(VDEM_SOURCE_DIR) + "/scenes/paper/" + name;
}

const std::string& packing_file() {
  static const std::string path = [] {
    if (!g_packing.empty()) return g_packing;
    const vdem::Scene base = vdem::load_scene(scene_path("base.toml"));
    const fs::path folder = vdem::bench::cache_folder();
    fs::create_directories(folder);
    const std::string file = (folder / ("packing-" + vdem::deposition_key(base) + ".h5")).string();
    vdem::RunOptions o;
    o.threads = 0;  // all cores: the deposition is setup, not measured
    std::fprintf(stderr, "bench_step: packing %s (deposited if missing: a few minutes)\n",
                 file.c_str());
    return vdem::deposit(base, o, file);
  }();
  return path;
}

// Walls and punch keep the energy ledger when the pairs do (Simulation asks for both or neither).
template <class PM>
using SideModel =
    std::conditional_t<PM::books_losses, vdem::NoRollingModel, vdem::NoRollingModel::WithoutLedger>;
template <class PM>
using PunchSim = vdem::Simulation<PM, SideModel<PM>>;

// The punch run of `case_file` on the settled bed, set up as vdem run does (history restored,
// ledger reset), forces evaluated at t = 0 with the packing's contact history.
// With `typed`, the disks alternate between two types of the same material whose pairs of unlike
// types have K^n 0.1 % stiffer: the pair kernel reads each pair's law set from its table.
template <class PM>
std::unique_ptr<PunchSim<PM>> punch_simulation(const char* case_file, bool typed = false) {
  static std::map<std::string, vdem::Scene> scenes;
  auto it = scenes.find(case_file);
  if (it == scenes.end())
    it = scenes.emplace(case_file, vdem::load_scene(scene_path(case_file))).first;
  vdem::Scene s = it->second;
  // The linear spring-dashpot between disks (restitution 1/sqrt(E_r), the paper's): the same bed
  // and lists through the same fast path with a law that has no history and reads rate and m*.
  if constexpr (std::is_same_v<typename PM::NormalLaw, vdem::LinearDashpotNormal>) {
    s.particle_particle.normal_law = vdem::NormalLawKind::linear_dashpot;
    s.particle_particle.restitution = 1 / std::sqrt(s.particle_particle.unload_ratio);
  }
  vdem::RunOptions o;
  o.packing = packing_file();
  vdem::Particles p = vdem::scene_particles(s, o);
  if (typed) {
    const vdem::ParticleType t = vdem::particle_types(s).front();
    s.types = {t, t};
    s.types[0].name = "a", s.types[1].name = "b";
    vdem::ContactLaw unlike = s.particle_particle;
    unlike.k_normal *= 1.001;
    s.type_pairs = {vdem::TypeLaw{{0, 1}, unlike, unlike}};
    p.type.resize(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) p.type[k] = std::uint32_t(k % 2);
  }
  auto sim =
      std::make_unique<PunchSim<PM>>(vdem::build_simulation<PM, SideModel<PM>>(s, std::move(p)));
  static const vdem::ContactHistory history = vdem::packing_history(packing_file());
  vdem::VelocityVerlet vv;
  vdem::start_from_history(*sim, vv, history);
  return sim;
}

using vdem::bench::report;

template <class Sim>
double timed_steps(benchmark::State& state, Sim& sim, std::size_t& steps) {
  vdem::VelocityVerlet stepper;
  sim.set_adaptive_team(false);  // the team asked for, whatever the pace
  const double dt = sim.config().dt;
  const auto start = Clock::now();
  for (auto _ : state) {
    stepper.step(sim, double(steps) * dt, dt);
    ++steps;
  }
  return std::chrono::duration<double>(Clock::now() - start).count();
}

template <class PM>
void BM_Step(benchmark::State& state, const char* case_file) {
  omp_set_num_threads(1);
  auto sim = punch_simulation<PM>(case_file);
  std::size_t steps = 0;
  const double wall = timed_steps(state, *sim, steps);
  report(state, *sim, wall, steps);
}
// The same with two types and a law set per pair of types (the typed pair kernel).
template <class PM>
void BM_StepTyped(benchmark::State& state, const char* case_file) {
  omp_set_num_threads(1);
  auto sim = punch_simulation<PM>(case_file, true);
  std::size_t steps = 0;
  const double wall = timed_steps(state, *sim, steps);
  report(state, *sim, wall, steps);
}

// The simulation seen as a plain MechanicalSystem (no compute_forces_shared): velocity Verlet
// steps it in separate passes (kick-drift, compute_forces, commit, kick), the baseline of the
// fused ones.
template <class Sim>
struct SeparatePasses {
  Sim& sim;
  [[nodiscard]] auto dof_blocks() noexcept { return sim.dof_blocks(); }
  void compute_forces(double t) { sim.compute_forces(t); }
  void commit() { sim.commit(); }
};

// The fused steps against the separate passes, interleaved batch by batch (the host's changes hit
// all three alike). Each iteration runs `batch` steps in each of three ways, on three copies of
// the same run, one thread:
//   passes   separate passes (SeparatePasses): kick-drift, compute_forces, commit, kick;
//   step     VelocityVerlet::step: the last kick done in the gather;
//   advance  VelocityVerlet::advance of the batch: each step's last kick and the next kick-drift
//            in the gather's pass (what vdem run does between two observations).
// Counters: passes_ns, step_ns, advance_ns per particle-step, and step/passes, advance/passes.
// The three runs must stay bitwise equal: the benchmark fails if their kinematics differ.
template <class PM>
void BM_FusedSteps(benchmark::State& state, const char* case_file) {
  const auto batch = std::size_t(state.range(0));
  omp_set_num_threads(1);
  std::unique_ptr<PunchSim<PM>> runs[3];
  for (auto& r : runs) r = punch_simulation<PM>(case_file);
  const double dt = runs[0]->config().dt;
  vdem::VelocityVerlet stepper;
  double seconds[3] = {0, 0, 0};
  std::size_t steps = 0;
  for (auto _ : state) {
    auto start = Clock::now();
    SeparatePasses<PunchSim<PM>> plain{*runs[0]};
    for (std::size_t k = steps; k < steps + batch; ++k) stepper.step(plain, double(k) * dt, dt);
    seconds[0] += std::chrono::duration<double>(Clock::now() - start).count();
    start = Clock::now();
    for (std::size_t k = steps; k < steps + batch; ++k) stepper.step(*runs[1], double(k) * dt, dt);
    seconds[1] += std::chrono::duration<double>(Clock::now() - start).count();
    start = Clock::now();
    stepper.advance(*runs[2], steps, dt, batch);
    seconds[2] += std::chrono::duration<double>(Clock::now() - start).count();
    steps += batch;
  }
  const vdem::Particles& a = runs[0]->particles();
  for (int r = 1; r < 3; ++r) {
    const vdem::Particles& b = runs[r]->particles();
    if (a.x != b.x || a.y != b.y || a.vx != b.vx || a.vy != b.vy || a.omega != b.omega ||
        a.angle != b.angle) {
      state.SkipWithError("the fused steps' kinematics differ from the separate passes'");
      return;
    }
  }
  const double per = 1e9 / (double(a.size()) * double(steps));
  state.counters["passes_ns"] = seconds[0] * per;
  state.counters["step_ns"] = seconds[1] * per;
  state.counters["advance_ns"] = seconds[2] * per;
  state.counters["step_over_passes"] = seconds[1] / seconds[0];
  state.counters["advance_over_passes"] = seconds[2] / seconds[0];
}

// The ledger's cost in the step: the same run with and without it, interleaved (the host's changes
// hit both alike), as vdem run steps between two observations (one 54-step advance; the ledger's
// observation itself is not timed).
template <class PM>
void BM_LedgerOff(benchmark::State& state, const char* case_file) {
  using Off = typename PM::WithoutLedger;
  const auto batch = std::size_t(state.range(0));
  omp_set_num_threads(1);
  auto on = punch_simulation<PM>(case_file);
  auto off = punch_simulation<Off>(case_file);
  on->set_adaptive_team(false);
  off->set_adaptive_team(false);
  const double dt = on->config().dt;
  vdem::VelocityVerlet stepper;
  double seconds[2] = {0, 0};
  std::size_t steps = 0;
  auto advance = [&](auto& sim, double& into) {
    const auto start = Clock::now();
    stepper.advance(sim, steps, dt, batch);
    into += std::chrono::duration<double>(Clock::now() - start).count();
  };
  bool on_first = true;  // the order alternates: neither run always finds the other's cache
  for (auto _ : state) {
    if (on_first) {
      advance(*on, seconds[0]);
      advance(*off, seconds[1]);
    } else {
      advance(*off, seconds[1]);
      advance(*on, seconds[0]);
    }
    on_first = !on_first;
    steps += batch;
  }
  const vdem::Particles& a = on->particles();
  const vdem::Particles& b = off->particles();
  if (a.x != b.x || a.y != b.y || a.vx != b.vx || a.vy != b.vy || a.omega != b.omega ||
      a.angle != b.angle || on->punch_load() != off->punch_load()) {
    state.SkipWithError("the run without the ledger moved differently from the run with it");
    return;
  }
  const double per = 1e9 / (double(a.size()) * double(steps));
  state.counters["on_ns"] = seconds[0] * per;
  state.counters["off_ns"] = seconds[1] * per;
  state.counters["off_over_on"] = seconds[1] / seconds[0];
}

template <class PM>
void BM_ComputeForces(benchmark::State& state, const char* case_file) {
  omp_set_num_threads(1);
  auto sim = punch_simulation<PM>(case_file);
  const auto start = Clock::now();
  std::size_t calls = 0;
  for (auto _ : state) {
    sim->compute_forces(0.0);
    benchmark::DoNotOptimize(sim->particles().fx.data());
    ++calls;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  report(state, *sim, wall, calls);
  state.counters["per_contact"] = benchmark::Counter(
      double(sim->stats().contacts),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

double g_one_thread_wall = 0;  // [s per step] of the last 1-thread BM_StepThreads run

void BM_StepThreads(benchmark::State& state) {
  const int threads = int(state.range(0));
  omp_set_num_threads(threads);
  auto sim = punch_simulation<vdem::PaperModel>("km-50.toml");
  std::size_t steps = 0;
  const double wall = timed_steps(state, *sim, steps);
  report(state, *sim, wall, steps);
  const double per_step = steps ? wall / double(steps) : 0;
  if (threads == 1) g_one_thread_wall = per_step;
  state.counters["threads"] = threads;
  if (g_one_thread_wall > 0 && per_step > 0)
    state.counters["speedup"] = g_one_thread_wall / per_step;
  omp_set_num_threads(1);
}

// The 2-core speed-up the machine allows at the moment, to read BM_StepThreads against: two
// threads each run a multiply-add sweep over an array of their own (no shared data, no
// synchronisation inside), against one thread doing one of them alone.
//   ceiling        = 2 x (1-thread time) / (2-thread time) with 16 KB per thread (L1-resident):
//                    2 on two free cores, less when the host shares them;
//   stream_ceiling = the same with 2 MB per thread, about half of what one step of the 7503-disk
//                    bed streams (20.3k candidate pairs x ~148 B of index, radii, history read and
//                    written, loads written and gathered, plus ~112 B x 7503 of particle arrays:
//                    ~3.9 MB). A step that streams its data can scale no better than this;
//   handoff_ns     = the time to move one cache line from one core to the other (a ping-pong):
//                    what each barrier, and each line of a stolen chunk, costs at least.
void BM_HostCeiling(benchmark::State& state) {
  // Each size's two arrays, allocated and filled once, a gap of 512 bytes apart (no cache line is
  // shared).
  constexpr std::size_t gap = 64;
  struct Sweeps {
    std::size_t n;
    int sweeps;
    std::vector<double> buf = std::vector<double>(2 * (n + gap), 1.0);
  };
  Sweeps small{2048, 20000};  // 16 KB per thread
  Sweeps large{262144, 160};  // 2 MB per thread, the same element count
  auto ceiling = [](Sweeps& s, double& one, double& two) {
    const std::size_t n = s.n, stride = n + gap;
    const int sweeps = s.sweeps;
    double* buf = s.buf.data();
    auto sweep = [n, sweeps](double* a) {
      for (int r = 0; r < sweeps; ++r) {
        for (std::size_t i = 0; i < n; ++i) a[i] = a[i] * 0.9999 + 0.5;
        benchmark::DoNotOptimize(a);
        benchmark::ClobberMemory();
      }
    };
    auto start = Clock::now();
    sweep(buf);
    one += std::chrono::duration<double>(Clock::now() - start).count();
    start = Clock::now();
#pragma omp parallel num_threads(2)
    sweep(buf + stride * std::size_t(omp_get_thread_num() % 2));
    two += std::chrono::duration<double>(Clock::now() - start).count();
  };
  // One cache line handed back and forth between the two threads: each waits for the other's
  // write, so every handoff is one line moved from core to core.
  constexpr int handoffs = 20000;
  auto ping_pong = [](double& seconds) {
    alignas(64) std::atomic<int> turn{0};
    const auto start = Clock::now();
#pragma omp parallel num_threads(2)
    {
      const int me = omp_get_thread_num() % 2;
      for (int k = me; k < handoffs; k += 2) {
        while (turn.load(std::memory_order_acquire) != k) {
        }
        turn.store(k + 1, std::memory_order_release);
      }
    }
    seconds += std::chrono::duration<double>(Clock::now() - start).count();
  };
  double one = 0, two = 0, stream_one = 0, stream_two = 0, handoff = 0;
  for (auto _ : state) {
    ceiling(small, one, two);
    ceiling(large, stream_one, stream_two);
    ping_pong(handoff);
  }
  state.counters["ceiling"] = two > 0 ? 2 * one / two : 0;
  state.counters["stream_ceiling"] = stream_two > 0 ? 2 * stream_one / stream_two : 0;
  state.counters["handoff_ns"] = 1e9 * handoff / (double(handoffs) * double(state.iterations()));
}

// The 2-thread step against what this host's two cores give this step now, all measured
// interleaved, batch by batch, so that the host's changes hit every figure alike. Each iteration
// runs `batch` steps in each of four ways, in a 2-thread team:
//   alone 0, alone 1  one run on thread 0 (1), the other thread idle: each core's own pace;
//   side by side      two independent one-thread runs at once, one per thread (each step in a
//                     nested one-thread region, vdem::engine::run_region): nothing shared, each run
//                     timing its own steps;
//   threaded          one run on both threads (the shared one-region step), 2 x batch steps.
// Every run advances 2 x batch steps per iteration, so all stay at about the same state.
// Counters, as ns per particle-step or ratios of wall times per step:
//   fast_ns, slow_ns    the faster and the slower core alone (BM_Step's step, while the other
//                       thread waits at a barrier);
//   threaded_ns         the 2-thread step;
//   speedup_vs_fast     fast_ns / threaded_ns: the speed-up a user sees against one thread on the
//                       better core; speedup_vs_slow the same against the other;
//   ceiling_vs_fast     fast core's time x (1/ta + 1/tb), ta and tb the two runs' times side by
//                       side: the speed-up two independent runs give, the most to expect of
//                       threads (2 on two free, equal cores; 1 + s when one core runs at s times
//                       the other's pace; less when running both slows each);
//   efficiency          speedup_vs_fast / ceiling_vs_fast: the threaded step's throughput over
//                       that of two independent runs (1: threads lose nothing to sharing).
void BM_TwoCores(benchmark::State& state) {
  constexpr std::size_t batch = 50;
  omp_set_num_threads(1);
  std::unique_ptr<PunchSim<vdem::PaperModel>> runs[3];
  for (auto& r : runs) r = punch_simulation<vdem::PaperModel>("km-50.toml");
  std::size_t done[3] = {0, 0, 0};            // steps of each run so far
  auto advance = [&](int k, std::size_t n) {  // as vdem run does: one advance of n steps
    auto& sim = *runs[k];
    vdem::VelocityVerlet stepper;
    sim.set_adaptive_team(false);  // the threaded run on both threads, whatever the pace
    stepper.advance(sim, done[k], sim.config().dt, n);
    done[k] += n;
  };
  double alone[2] = {0, 0}, side[2] = {0, 0}, threaded = 0;  // [s] summed over the iterations
  for (auto _ : state) {
#pragma omp parallel num_threads(2)
    {
      const int me = omp_get_thread_num() % 2;
      for (int who = 0; who < 2; ++who) {
        if (me == who) {
          const auto start = Clock::now();
          advance(who, batch);
          alone[who] += std::chrono::duration<double>(Clock::now() - start).count();
        }
#pragma omp barrier
      }
      const auto start = Clock::now();
      advance(me, batch);
      side[me] += std::chrono::duration<double>(Clock::now() - start).count();
    }
    omp_set_num_threads(2);
    const auto start = Clock::now();
    advance(2, 2 * batch);
    threaded += std::chrono::duration<double>(Clock::now() - start).count();
    omp_set_num_threads(1);
  }
  const double steps = double(state.iterations() * batch);  // each way's timed batches
  if (steps == 0) return;
  const double per_pps = 1e9 / (steps * double(runs[0]->particles().size()));
  const double a0 = alone[0], a1 = alone[1], ta = side[0], tb = side[1], t2 = threaded / 2;
  const double fast = std::min(a0, a1), slow = std::max(a0, a1);
  state.counters["fast_ns"] = fast * per_pps;
  state.counters["slow_ns"] = slow * per_pps;
  state.counters["threaded_ns"] = t2 * per_pps;
  state.counters["speedup_vs_fast"] = fast / t2;
  state.counters["speedup_vs_slow"] = slow / t2;
  state.counters["ceiling_vs_fast"] = fast * (1 / ta + 1 / tb);
  state.counters["efficiency"] = 1 / (t2 * (1 / ta + 1 / tb));
}

void register_all() {
  using vdem::NoRollingModel;
  using vdem::PaperModel;
  benchmark::RegisterBenchmark("BM_Step<PaperModel>/km-50", BM_Step<PaperModel>, "km-50.toml")
      ->Unit(benchmark::kMillisecond)
      ->MinTime(1.0);
  benchmark::RegisterBenchmark("BM_Step<PaperModel, ledger off>/km-50",
                               BM_Step<PaperModel::WithoutLedger>, "km-50.toml")
      ->Unit(benchmark::kMillisecond)
      ->MinTime(1.0);
  benchmark::RegisterBenchmark("BM_StepTyped<PaperModel>/km-50", BM_StepTyped<PaperModel>,
                               "km-50.toml")
      ->Unit(benchmark::kMillisecond)
      ->MinTime(1.0);
  benchmark::RegisterBenchmark("BM_Step<NoRollingModel>/km-0", BM_Step<NoRollingModel>, "km-0.toml")
      ->Unit(benchmark::kMillisecond)
      ->MinTime(1.0);
  benchmark::RegisterBenchmark("BM_Step<DashpotModel>/km-50", BM_Step<vdem::DashpotModel>,
                               "km-50.toml")
      ->Unit(benchmark::kMillisecond)
      ->MinTime(1.0);
  // 54 steps: observe_every = 0.001 s of scenes/paper/base.toml at dt = 1.843e-5 s.
  benchmark::RegisterBenchmark("BM_FusedSteps<PaperModel>/km-50", BM_FusedSteps<PaperModel>,
                               "km-50.toml")
      ->Arg(54)
      ->Unit(benchmark::kMillisecond)
      ->MinTime(2.0);
  benchmark::RegisterBenchmark("BM_FusedSteps<PaperModel, ledger off>/km-50",
                               BM_FusedSteps<PaperModel::WithoutLedger>, "km-50.toml")
      ->Arg(54)
      ->Unit(benchmark::kMillisecond)
      ->MinTime(2.0);
  benchmark::RegisterBenchmark("BM_FusedSteps<NoRollingModel>/km-0", BM_FusedSteps<NoRollingModel>,
                               "km-0.toml")
      ->Arg(54)
      ->Unit(benchmark::kMillisecond)
      ->MinTime(2.0);
  benchmark::RegisterBenchmark("BM_LedgerOff<PaperModel>/km-50", BM_LedgerOff<PaperModel>,
                               "km-50.toml")
      ->Arg(54)
      ->Unit(benchmark::kMillisecond)
      ->MinTime(2.0);
  benchmark::RegisterBenchmark("BM_ComputeForces<PaperModel>/km-50", BM_ComputeForces<PaperModel>,
                               "km-50.toml")
      ->Unit(benchmark::kMillisecond)
      ->MinTime(0.5);
  benchmark::RegisterBenchmark("BM_ComputeForces<NoRollingModel>/km-0",
                               BM_ComputeForces<NoRollingModel>, "km-0.toml")
      ->Unit(benchmark::kMillisecond)
      ->MinTime(0.5);
  benchmark::RegisterBenchmark("BM_StepThreads", BM_StepThreads)
      ->Arg(1)
      ->Arg(2)
      ->UseRealTime()
      ->MeasureProcessCPUTime()
      ->Unit(benchmark::kMillisecond)
      ->MinTime(1.0);
  benchmark::RegisterBenchmark("BM_TwoCores", BM_TwoCores)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond)
      ->MinTime(2.0);
  benchmark::RegisterBenchmark("BM_HostCeiling/2", BM_HostCeiling)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond)
      ->MinTime(0.5);
  vdem::bench::register_lattice_benchmarks();
}

}  // namespace

int main(int argc, char** argv) {
  // --packing=FILE is ours; everything else goes to Google Benchmark.
  std::vector<char*> args;
  for (int k = 0; k < argc; ++k) {
    if (std::strncmp(argv[k], "--packing=", 10) == 0)
      g_packing = argv[k] + 10;
    else
      args.push_back(argv[k]);
  }
  if (g_packing.empty())
    if (const char* e = std::getenv("VDEM_PACKING"); e && *e) g_packing = e;
  int n = int(args.size());
  vdem::bench::add_machine_context();
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
