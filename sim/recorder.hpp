// vdem — the run's recorder: the observation series and the snapshot frames (kinematics and,
// when asked, the contact forces) a run appends to its results file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "h5io.hpp"
#include "particles.hpp"
#include "simulation.hpp"

namespace vdem {

struct Recorder {
  h5::File& file;
  bool ledger = true;  // the energy ledger by mechanism (false: the run's models book no losses)
  std::size_t snapshots = 0;
  // The scalar series under /observables at one step: the load, the indentation and the terms of
  // the energy ledger (without `ledger`: kinetic, potential and the work of punch and walls).
  void series(std::int64_t step, double t, double load, double indentation, const EnergyLedger& e);
  std::int64_t last_snapshot = -1;
  // One snapshot frame: the kinematics and, when `contacts`, the forces of every touching
  // contact. Buffered like the series: the run flushes the file at checkpoints and at its end.
  template <class Sim>
  void snapshot(const Sim& sim, std::int64_t step, double t, double indentation, bool contacts) {
    kinematics(sim.particles(), step, t, indentation);
    if (!contacts) return;
    const Particles& p = sim.particles();
    h5::ContactFrame frame;
    frame.step = step, frame.time = t;
    for (const auto& r : sim.contact_records()) {
      const auto id = std::int64_t(p.id[std::size_t(r.i)]);
      const double px = r.point.x(), py = r.point.y(), nx = r.normal.x(), ny = r.normal.y();
      if (r.j >= 0)
        frame.pairs.add(id, std::int64_t(p.id[std::size_t(r.j)]), px, py, nx, ny, r.normal_force,
                        r.tangential_force);
      else  // a wall k is j = -1 - k in the run, boundary k in the file; the punch is -1
        frame.boundary.add(id, r.j == punch_tag ? -1 : -1 - r.j, px, py, nx, ny, r.normal_force,
                           r.tangential_force);
    }
    file.contacts(frame);
  }
  // Positions, velocities, spins and rotations of one frame (no contacts).
  void kinematics(const Particles& p, std::int64_t step, double t, double indentation);
};

}  // namespace vdem
