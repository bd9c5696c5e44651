#include "recorder.hpp"

namespace vdem {

void Recorder::series(std::int64_t step, double t, double load, double indentation,
                      const EnergyLedger& e) {
  file.append("/observables/load", step, t, load, "lbf");
  file.append("/observables/indentation", step, t, indentation, "in");
  file.append("/observables/kinetic", step, t, e.kinetic, "lbf in");
  file.append("/observables/potential", step, t, e.potential, "lbf in");
  if (ledger) {
    file.append("/observables/stored_normal", step, t, e.stored.normal, "lbf in");
    file.append("/observables/stored_tangential", step, t, e.stored.tangential, "lbf in");
    file.append("/observables/stored_rolling", step, t, e.stored.rolling, "lbf in");
    file.append("/observables/dissipated_normal", step, t, e.dissipated.normal, "lbf in");
    file.append("/observables/dissipated_sliding", step, t, e.dissipated.sliding, "lbf in");
    file.append("/observables/dissipated_rolling", step, t, e.dissipated.rolling, "lbf in");
  }
  file.append("/observables/work_punch", step, t, e.work_punch, "lbf in");
  file.append("/observables/work_walls", step, t, e.work_walls, "lbf in");
  if (ledger) file.append("/observables/residual", step, t, e.balance_residual(), "lbf in");
}

void Recorder::kinematics(const Particles& p, std::int64_t step, double t, double indentation) {
  const std::size_t n = p.size();
  std::vector<double> pos(2 * n), vel(2 * n);
  std::vector<std::int64_t> id(n);
  for (std::size_t k = 0; k < n; ++k) {
    pos[2 * k] = p.x[k], pos[2 * k + 1] = p.y[k];
    vel[2 * k] = p.vx[k], vel[2 * k + 1] = p.vy[k];
    id[k] = p.id[k];
  }
  ++snapshots;
  file.append("/particles/disks/position", step, t, pos, {n, 2}, "in");
  file.append("/particles/disks/velocity", step, t, vel, {n, 2}, "in s-1");
  file.append("/particles/disks/omega", step, t, p.omega, {n}, "rad s-1");
  file.append("/particles/disks/rotation", step, t, p.angle, {n}, "rad");
  file.append("/particles/disks/id", step, t, id, {n}, "1");
  file.append("/particles/disks/indentation", step, t, indentation, "in");
  last_snapshot = step;
}

}  // namespace vdem
