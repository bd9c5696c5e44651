// vdem plugin for LAMMPS — `pair_style vdem`: vdem's contact laws (Walton–Braun hysteretic or
// linear spring–dashpot normal, Coulomb-capped tangential spring, rolling spring) between 2D disks
// (`dimension 2`, `atom_style sphere`), evaluated by vdem's kernels (kernels/geometry.hpp,
// contact/model.hpp, kernels/moment_update.hpp).
//
//   pair_style vdem [history FILE]
//   pair_coeff I J [normal_law walton_braun|linear_dashpot] k_normal K
//              unload_ratio E_r (walton_braun) | restitution e (linear_dashpot)
//              k_tangential K_s friction mu [k_rolling K_m rolling_friction mu_m]
//              [rolling_lever_scale s] [rolling_lever_fixed l]      (lammps/contact_law.hpp)
//
// The per-contact history (largest overlap D, tangential spring f_s, rolling spring m_c) lives in
// LAMMPS's neighbour-history fix, as for pair granular; it is committed once per step (not
// during setup), as vdem's time loop does. `history FILE` starts the touching contacts of the first
// evaluation from FILE's values (vdem_law.h: read_start_history), e.g. a settled packing's.
#pragma once

#include <vector>

#include "GRANULAR/pair_gran_hooke_history.h"
#include "vdem_law.h"

namespace LAMMPS_NS {

class PairVdem : public PairGranHookeHistory {
 public:
  explicit PairVdem(class LAMMPS* lmp);
  void compute(int eflag, int vflag) override;
  void settings(int narg, char** arg) override;
  void coeff(int narg, char** arg) override;
  void init_style() override;
  double init_one(int i, int j) override;
  double single(int, int, int, int, double, double, double, double&) override;
  void transfer_history(double* source, double* target) override;

 private:
  std::vector<vdem::lammps::Law> laws_;  // per type pair, (ntypes + 1)^2, symmetric
  int ntypes_ = 0;
  vdem::lammps::StartHistory start_;
  [[nodiscard]] vdem::lammps::Law& law(int i, int j) {
    return laws_[static_cast<std::size_t>(i * (ntypes_ + 1) + j)];
  }
};

}  // namespace LAMMPS_NS
