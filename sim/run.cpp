#include "run.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>
#include <thread>
#include <type_traits>
#include <variant>

#include "checkpoint.hpp"
#include "error.hpp"
#include "h5io.hpp"
#include "kernels/version.hpp"
#include "recorder.hpp"
#include "run_parts.hpp"

namespace vdem {

std::atomic<int> stop_signal{0};

namespace {

namespace fs = std::filesystem;
using namespace run_detail;

extern "C" void on_stop(int sig) {
  stop_signal.store(sig);
}

template <class PM, class WM, class Stepper>
RunSummary run_with(const Scene& s, const SceneModel& m, const RunOptions& o, Particles p,
                    const std::string& packing) {
  const ContactHistory history = packing_history(packing, packing == o.packing ? o.frame : -1);
  const std::string folder = o.output_folder.empty() ? s.output.folder : o.output_folder;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw Error("output folder '" + folder + "' cannot be created: " + ec.message());
  const std::string path = (fs::path(folder) / (s.name + ".h5")).string();
  const std::string ckpt_path = (fs::path(folder) / (s.name + ".checkpoint.h5")).string();
  const bool checkpoints = s.checkpoint_every > 0;
  // Restart points (see below) are every restart_every steps from the start.
  constexpr std::size_t restart_every = 5000;
  if ((checkpoints || o.resume || o.extend) && s.integrator == IntegratorKind::gear)
    throw Error(s.file +
                ": checkpoints need a stepper without private state: run.integrator = "
                "\"gear\" keeps higher derivatives; expected \"velocity_verlet\" or "
                "\"symplectic_euler\"");
  // Resume: the checkpoint, and what the interrupted file recorded up to it, read before the
  // new file replaces the old ".part".
  std::optional<Checkpoint> ck;
  Recorded recorded;
  if (o.resume) {
    if (!fs::exists(ckpt_path))
      throw Error("cannot resume '" + s.name + "': no checkpoint " + ckpt_path +
                  " (expected a run with run.checkpoint_every > 0 that was interrupted)");
    // The checkpoint and the .part of a killed run may be damaged: each is read through in a
    // child first (h5::probe_read).
    ck = h5::guarded_read(ckpt_path, [&] { return read_checkpoint(ckpt_path); });
    if (ck->scene_text != s.text)
      throw Error("cannot resume '" + s.name + "' from " + ckpt_path +
                  ": it was written for a different scene (expected the same resolved scene)");
    if (ck->id.size() != p.size())
      throw Error("cannot resume '" + s.name + "': " + ckpt_path + " has " +
                  std::to_string(ck->id.size()) + " particles, the scene " +
                  std::to_string(p.size()));
    const std::string part = path + ".part";
    if (!fs::exists(part))
      throw Error("cannot resume '" + s.name + "': the interrupted results " + part +
                  " are missing (expected them beside the checkpoint)");
    // A shorter --duration than the interrupted run's cannot end before its checkpoint.
    if (const auto total = std::size_t(std::llround(s.duration / s.dt));
        std::size_t(ck->step) >= total)
      throw Error("cannot resume '" + s.name + "': " + ckpt_path + " is at step " +
                  std::to_string(ck->step) + " (t = " + number_text(double(ck->step) * s.dt) +
                  " s), the duration " + number_text(s.duration) + " s ends at step " +
                  std::to_string(total) + " (expected a --duration beyond the checkpoint)");
    recorded =
        h5::guarded_read(part, [&] { return read_recorded(part, ck->step, ck->last_snapshot); });
  } else if (o.extend) {
    if (!fs::exists(path))
      throw Error("cannot continue '" + s.name + "': no finished results " + path +
                  " (expected a completed run of this scene)");
    ck = h5::guarded_read(path, [&] {
      const h5::Reader r = h5::Reader::open(path);
      if (!r.exists("/restart/checkpoint"))
        throw Error("cannot continue '" + s.name + "': " + path +
                    " holds no final state (/restart; expected results of a velocity Verlet or "
                    "symplectic Euler run)");
      return read_checkpoint(r, "/restart");
    });
    if (ck->scene_text != s.text)
      throw Error("cannot continue '" + s.name + "' from " + path +
                  ": it was written for a different scene (expected the same scene; give the "
                  "longer duration with --duration)");
    if (ck->id.size() != p.size())
      throw Error("cannot continue '" + s.name + "': " + path + " has " +
                  std::to_string(ck->id.size()) + " particles, the scene " +
                  std::to_string(p.size()));
    const auto new_total = std::size_t(std::llround(s.duration / s.dt));
    if (new_total <= std::size_t(ck->step))
      throw Error("cannot continue '" + s.name + "': " + path + " already holds " +
                  std::to_string(ck->step) + " steps and the duration gives " +
                  std::to_string(new_total) + " (expected a longer --duration)");
    recorded =
        h5::guarded_read(path, [&] { return read_recorded(path, ck->step, ck->last_snapshot); });
    // The last observation of a run is taken at its end; a longer run takes it only on the
    // observation grid.
    const auto every =
        std::max<std::size_t>(1, std::size_t(std::llround(s.output.observe_every / s.dt)));
    if (std::size_t(ck->step) % every != 0)
      for (auto& sd : recorded.series)
        if (sd.group.rfind("/observables/", 0) == 0 && !sd.series.step.empty() &&
            sd.series.step.back() == ck->step) {
          const std::size_t per = sd.series.value.data.size() / sd.series.step.size();
          sd.series.step.pop_back();
          sd.series.time.pop_back();
          sd.series.value.data.resize(sd.series.value.data.size() - per);
          if (!sd.series.value.shape.empty()) --sd.series.value.shape[0];
        }
  }
  const double rmean = mean_radius(p);
  auto cfg = make_config<PM, WM>(s, m.run, rmean);
  // Every check of the input comes before the results file: a refused scene leaves no ".part".
  std::optional<PunchBody> punch = place_punch(s, p);
  if (!ck) check_tunnelling(p, s.dt, s.max_overlap_fraction, 1, 0.0);  // as the first build will
  h5::File file =
      h5::File::create(path, o.resume || o.extend || o.overwrite || s.output.overwrite, o.author);
  if (ck) {
    if (punch) punch->bottom0 = ck->punch_bottom0;  // where it started, not where the bed is now
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (std::int64_t(p.id[k]) != ck->id[k])
        throw Error("cannot resume '" + s.name + "': particle " + std::to_string(k) + " has id " +
                    std::to_string(p.id[k]) + " in the scene but " + std::to_string(ck->id[k]) +
                    " in " + ckpt_path);
      p.x[k] = ck->x[k], p.y[k] = ck->y[k], p.angle[k] = ck->angle[k];
      p.vx[k] = ck->vx[k], p.vy[k] = ck->vy[k], p.omega[k] = ck->omega[k];
      p.fx[k] = ck->fx[k], p.fy[k] = ck->fy[k], p.torque[k] = ck->torque[k];
    }
  } else {
    std::fill(p.angle.begin(), p.angle.end(), 0.0);  // rotation is counted from the run's start
  }
  const std::size_t n = p.size();

  // Parameters and geometry, before the first step: an interrupted file still says what it was.
  write_run_header(file, s, m, p, punch, packing, cfg.skin);
  write_recorded(file, recorded);

  Simulation<PM, WM> sim(std::move(p), make_walls(s), punch, cfg);
  Stepper stepper;
  if (ck) {
    // The saved forces feed the first half-kick; lists and history come at the first evaluation.
    // A restart point (every restart_every steps) rebuilds its lists; elsewhere they are those
    // of the saved build.
    typename Simulation<PM, WM>::ListState list;
    if (std::size_t(ck->step) % restart_every != 0) list = {ck->list_x, ck->list_y, ck->list_time};
    sim.restore(ck->history, ck->ledger, std::size_t(ck->step), std::move(list));
  } else {
    try {
      start_from_history(sim, stepper, history);
    } catch (const Error& e) {  // the first evaluation failed: the status says why
      try {
        (void)file.interrupt(e.what());
      } catch (const Error&) {  // the first failure is the one to report
      }
      throw;
    }
  }
  Recorder obs{file, PM::books_losses};
  if (ck) obs.snapshots = std::size_t(ck->snapshots), obs.last_snapshot = ck->last_snapshot;
  const double dt = s.dt;
  const auto total = std::size_t(std::llround(s.duration / dt));
  const auto observe =
      std::max<std::size_t>(1, std::size_t(std::llround(s.output.observe_every / dt)));
  const auto periodic =
      s.output.snapshot_every > 0
          ? std::max<std::size_t>(1, std::size_t(std::llround(s.output.snapshot_every / dt)))
          : std::size_t(0);
  std::vector<double> targets = s.output.snapshot_indentations;
  std::sort(targets.begin(), targets.end());
  std::size_t next_target = ck ? std::size_t(ck->next_target) : 0;
  auto indentation = [&](double t) { return punch ? -punch->offset(t).y() : 0.0; };
  if (o.verbosity > 1)
    std::fprintf(stderr,
                 "plan: %zu particles, %zu steps of dt = %.4g s (t = 0 to %.4g s), %s, skin %.4g "
                 "in, %d threads; results %s\n",
                 n, total, dt, double(total) * dt, to_string(s.integrator), cfg.skin,
                 omp_get_max_threads(), file.part_path().c_str());
  if (!ck) obs.series(0, 0, sim.punch_load(), 0, sim.ledger());
  // With snapshots on, the first frame is the state at t = 0 (targets at indentation <= 0 are it).
  if (!ck && (periodic || !targets.empty())) {
    obs.snapshot(sim, 0, 0, 0, s.output.contacts);
    while (next_target < targets.size() && targets[next_target] <= 1e-12) ++next_target;
  }
  double max_load = ck ? ck->max_load : 0.0;
  const auto start = Clock::now();
  auto last = start;
  std::size_t step = ck ? std::size_t(ck->step) : 0;
  const std::size_t first_step = step;
  const auto every_checkpoint =
      checkpoints ? std::max<std::size_t>(1, std::size_t(std::llround(s.checkpoint_every / dt)))
                  : std::size_t(0);
  // The state after the last completed step is written if the next one runs away. Rather than
  // copying the kinematics before every step (3.4 % of a run, docs/performance.md), the run
  // keeps a restart point every `restart_every` steps (particles and contact history) and, on a
  // failure, replays from it to the last good step: the replay is the resume path (same lists,
  // history and forces; the run rebuilds its lists at each restart point as it does at a
  // checkpoint), so it reproduces the run bitwise. Gear keeps private derivatives a restart point
  // does not hold: with it the kinematics are still copied before every step.
  const bool replayable = s.integrator != IntegratorKind::gear;
  struct Restart {
    std::size_t step = 0;
    Particles particles;
    ContactHistory history;                       // the replay needs no ledger: only kinematics
    typename Simulation<PM, WM>::ListState list;  // empty: the lists are rebuilt there
  } restart;
  auto keep_restart = [&] {
    restart.step = step;
    restart.particles = sim.particles();
    // A resumed run has not placed its history and lists yet: they wait for the first
    // evaluation.
    const bool resumed = step == first_step && ck;
    restart.history = resumed ? ck->history : sim.export_history();
    restart.list = {};
    if (step % restart_every == 0)
      sim.request_rebuild();
    else if (resumed)
      restart.list = {ck->list_x, ck->list_y, ck->list_time};
  };
  Particles good;  // Gear only: the kinematics before the step
  auto keep_good = [&good](const Particles& p) {
    good.x = p.x, good.y = p.y, good.angle = p.angle;
    good.vx = p.vx, good.vy = p.vy, good.omega = p.omega;
  };
  // The last good state after `step` completed steps.
  auto last_good = [&]() -> Particles {
    if (!replayable) {
      good.id = sim.particles().id;
      return good;
    }
    Simulation<PM, WM> again(restart.particles, make_walls(s), punch, cfg);
    again.restore(restart.history, EnergyLedger{}, restart.step, restart.list);
    Stepper replay;
    for (std::size_t k = restart.step; k < step; ++k) replay.step(again, double(k) * dt, dt);
    return again.particles();
  };
  // Everything a run continued from this step needs (a checkpoint, or the final state).
  auto state = [&](std::size_t target, double load_max) {
    Checkpoint c;
    c.scene_text = s.text;
    c.integrator = to_string(s.integrator);
    c.step = std::int64_t(step);
    c.punch_bottom0 = punch ? punch->bottom0 : 0.0;
    c.next_target = std::int64_t(target);
    c.last_snapshot = obs.last_snapshot;
    c.snapshots = std::int64_t(obs.snapshots);
    c.max_load = load_max;
    c.ledger = sim.ledger();
    const Particles& q = sim.particles();
    c.x = q.x, c.y = q.y, c.angle = q.angle, c.vx = q.vx, c.vy = q.vy, c.omega = q.omega;
    c.fx = q.fx, c.fy = q.fy, c.torque = q.torque;
    c.id.assign(q.id.begin(), q.id.end());
    c.history = sim.export_history();
    auto list = sim.list_state();
    c.list_x = std::move(list.x), c.list_y = std::move(list.y), c.list_time = list.time;
    return c;
  };
  // The next step at which the loop must see synchronous kinematics: an observation, snapshot,
  // checkpoint, restart point, test stop or the end. The steps up to it run in one advance
  // (velocity Verlet fuses them); Gear's kinematics are kept before every step.
  auto next_stop = [&] {
    auto next_multiple = [&](std::size_t every) {
      return every ? (step / every + 1) * every : total;
    };
    if (!replayable) return step + 1;
    std::size_t until = std::min({total, next_multiple(observe), next_multiple(periodic),
                                  next_multiple(every_checkpoint), next_multiple(restart_every)});
    if (o.stop_after_step > step) until = std::min(until, std::size_t(o.stop_after_step));
    if (next_target < targets.size())
      for (std::size_t k = step + 1; k < until; ++k)
        if (indentation(double(k) * dt) >= targets[next_target] - 1e-12) return k;
    return until;
  };
  try {
    while (step < total) {
      if (!replayable)
        keep_good(sim.particles());
      else if (step == first_step || step % restart_every == 0)
        keep_restart();  // the first, and every restart_every steps
      // `step` counts the completed steps as they complete: a failure inside the advance leaves
      // it at the last good one.
      advance_steps(stepper, sim, step, dt, next_stop() - step, [&](std::size_t k) noexcept {
        max_load = std::max(max_load, sim.punch_load());
        step = k + 1;
      });
      const double t = double(step) * dt;
      const double ind = indentation(t);
      if (step % observe == 0 || step == total)
        obs.series(std::int64_t(step), t, sim.punch_load(), ind, sim.ledger());
      bool snap = periodic && step % periodic == 0;
      while (next_target < targets.size() && ind >= targets[next_target] - 1e-12) {
        snap = true;
        ++next_target;
      }
      if (snap) obs.snapshot(sim, std::int64_t(step), t, ind, s.output.contacts);
      if (every_checkpoint && step % every_checkpoint == 0 && step < total) {
        file.flush();  // the results up to here are on disk before the checkpoint names them
        write_checkpoint(ckpt_path, state(next_target, max_load));
      }
      const bool test_stop = o.stop_after_step && step == o.stop_after_step;
      if (stop_signal.load() || test_stop) {
        const std::string why = (test_stop ? std::string("stop_after_step")
                                           : "signal " + std::to_string(stop_signal.load())) +
                                " at step " + std::to_string(step);
        if (std::int64_t(step) > obs.last_snapshot)  // else this step's snapshot is the last
          obs.snapshot(sim, std::int64_t(step), t, ind, false);
        const std::string kept = file.interrupt(why);
        throw Error("run '" + s.name + "' interrupted (" + why +
                    "); everything recorded so far is in " + kept);
      }
      const auto now = Clock::now();
      if (o.progress && now - last > std::chrono::seconds(1)) {
        last = now;
        const double el = std::chrono::duration<double>(now - start).count();
        o.progress(s.name, t, ind, step, total, double(step - first_step) / el);
      }
    }
  } catch (const Error& e) {
    if (file.is_open()) {
      // Everything recorded stays, with the last good state (after `step` completed steps) as
      // the final frame, and the file is marked as failed.
      if (std::int64_t(step) > obs.last_snapshot && !stop_signal.load()) {
        Particles frame;
        std::size_t at = step;
        try {
          frame = last_good();
        } catch (const std::exception&) {  // not expected: the replay repeats good steps
          frame = restart.particles, at = restart.step;
        }
        try {
          if (std::int64_t(at) > obs.last_snapshot)  // else the file already ends with it
            obs.kinematics(frame, std::int64_t(at), double(at) * dt, indentation(double(at) * dt));
        } catch (const Error&) {  // a full disk: the file keeps what it had, the status says why
        }
      }
      try {
        (void)file.interrupt(e.what());
      } catch (const Error&) {  // the first failure is the one to report
      }
    }
    throw;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const EnergyLedger e = sim.ledger();
  RunSummary sum;
  sum.steps = step;
  sum.first_step = first_step;
  sum.wall_time_s = wall;
  sum.steps_per_s = wall > 0 ? double(step - first_step) / wall : 0;
  sum.energy_ledger = PM::books_losses;
  if constexpr (PM::books_losses) {
    sum.energy_residual = e.balance_residual();
    sum.energy_scale =
        std::abs(e.work_punch) + e.dissipated.total() + std::abs(e.kinetic) + e.stored.total();
  }
  sum.max_load = max_load;
  sum.particles = n;
  file.attribute("/", "wall_time_s", wall);
  file.attribute("/", "steps", std::int64_t(step));
  file.attribute("/", "steps_per_s", sum.steps_per_s);
  file.attribute("/", "threads", std::int64_t(omp_get_max_threads()));
  file.attribute("/", "rebuilds", std::int64_t(sim.stats().rebuilds));
  file.attribute("/", "energy_ledger", PM::books_losses ? "by mechanism" : "off");
  if constexpr (PM::books_losses) {
    file.attribute("/", "energy_residual", sum.energy_residual);
    file.attribute("/", "energy_scale", sum.energy_scale);
  }
  if (replayable) write_checkpoint(file, "/restart", state(next_target, max_load));
  sum.results = file.finish();
  if (o.verbosity > 1)
    std::fprintf(stderr, "neighbour lists: %zu rebuilds in %zu steps, %zu candidate pairs\n",
                 sim.stats().rebuilds, step - first_step, sim.stats().pairs);
  fs::remove(ckpt_path, ec);  // finished: a later --resume must not start from a stale state
  if (obs.snapshots > 0)      // the sidecar shows snapshots; a run without them has none to show
    h5::write_xdmf(sum.results, (fs::path(sum.results).replace_extension(".xdmf")).string());
  return sum;
}

}  // namespace

RunSummary run_scene(const Scene& scene, const RunOptions& o) {
  Scene s = scene;
  if (o.duration != 0) {  // 0: the scene's run.duration; anything else replaces it, if it can
    if (!(o.duration > 0) || !std::isfinite(o.duration))
      throw Error("--duration " + number_text(o.duration) +
                  " is invalid: expected a finite number of seconds > 0");
    if (!(o.duration / s.dt <= max_steps))
      throw Error("--duration " + number_text(o.duration) + " is invalid: expected at most " +
                  number_text(max_steps) + " steps of run.dt = " + number_text(s.dt) +
                  " s (it is " + number_text(o.duration / s.dt) + " steps)");
    s.duration = o.duration;
  }
  std::string packing;
  // The scene resolved once: materials and each side's laws, for everything below.
  const SceneModel m = resolve_model(s);
  Particles p = scene_particles(s, m, o, &packing);
  check_dt(s, p, m.run, o, "run.dt");
  set_threads(s, o);
  if (o.verbosity > 0) std::fprintf(stderr, "%s\n", describe(m.run.sides).c_str());
  // Without the energy ledger the same laws run without their loss bookkeeping: compiled for
  // velocity Verlet only (the production stepper; the others are for verification), which keeps
  // the run's instantiations at 4/3 of those with the ledger alone.
  return dispatch(s.integrator, m.run.sides, [&](auto pm, auto wm, auto st2) {
    using PM = decltype(pm);
    using WM = decltype(wm);
    using St = decltype(st2);
    if (!s.output.energy_ledger) {
      if constexpr (std::is_same_v<St, VelocityVerlet>)
        return run_with<typename PM::WithoutLedger, typename WM::WithoutLedger, St>(
            s, m, o, std::move(p), packing);
      else
        throw Error(s.file +
                    ": output.energy_ledger = false needs run.integrator = "
                    "\"velocity_verlet\", not \"" +
                    std::string(to_string(s.integrator)) + "\"");
    }
    return run_with<PM, WM, St>(s, m, o, std::move(p), packing);
  });
}

void print_progress(const std::string& label, double t, double indentation, std::size_t step,
                    std::size_t total, double sps) {
  const double left = sps > 0 ? double(total - step) / sps : 0;
  const bool dep = label == "deposition";
  std::fprintf(stderr, "[%s] t = %.4f s, %s %.4g %s, step %zu/%zu, %.0f steps/s, %.0f s left\n",
               label.c_str(), t, dep ? "max speed" : "indentation", indentation,
               dep ? "in/s" : "in", step, total, sps, left);
}

void install_stop_handlers() {
  std::signal(SIGINT, on_stop);
  std::signal(SIGTERM, on_stop);
}

}  // namespace vdem
