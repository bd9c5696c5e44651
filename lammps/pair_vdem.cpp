// vdem plugin for LAMMPS — `pair_style vdem` (see pair_vdem.h).
#include "pair_vdem.h"

#include <string>

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "kernels/geometry.hpp"
#include "kernels/moment_update.hpp"
#include "neigh_list.h"
#include "update.h"

using namespace LAMMPS_NS;

PairVdem::PairVdem(LAMMPS* lmp) : PairGranHookeHistory(lmp) {
  single_enable = 0;
  size_history = vdem::lammps::history_size;
  // History seen from j: D and f_s are unchanged (t and v_c . t both flip), m_c flips sign.
  nondefault_history_transfer = 1;
}

void PairVdem::settings(int narg, char** arg) {
  if (narg == 2 && std::string(arg[0]) == "history")
    start_ = vdem::lammps::read_start_history(lmp, "pair_style vdem", arg[1]);
  else if (narg != 0)
    error->all(
        FLERR,
        "pair_style vdem: expected no argument or 'history FILE' (the law is in pair_coeff)");
}

void PairVdem::coeff(int narg, char** arg) {
  if (narg < 2) error->all(FLERR, "pair_coeff vdem: expected I J and the law's keywords");
  if (!allocated) allocate();
  const int n = atom->ntypes;
  if (laws_.empty()) {
    ntypes_ = n;
    laws_.resize(static_cast<std::size_t>((n + 1) * (n + 1)));
  }
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, n, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, n, jlo, jhi, error);
  int iarg = 2;
  const vdem::lammps::Law parsed = vdem::lammps::parse_law(lmp, "pair_coeff vdem", narg, arg, iarg);
  if (iarg < narg)
    error->all(FLERR,
               "pair_coeff vdem: unknown keyword {} (law keywords: normal_law k_normal "
               "unload_ratio restitution k_tangential friction k_rolling rolling_friction "
               "rolling_lever_scale rolling_lever_fixed)",
               arg[iarg]);
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = std::max(jlo, i); j <= jhi; j++) {
      law(i, j) = parsed;
      law(j, i) = parsed;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "pair_coeff vdem: no type pair in {} {}", arg[0], arg[1]);
}

void PairVdem::init_style() {
  if (domain->dimension != 2)
    error->all(FLERR, "pair_style vdem: vdem's laws are for 2D disks; use dimension 2");
  PairGranHookeHistory::init_style();
}

double PairVdem::init_one(int i, int j) {
  if (setflag[i][j] == 0)
    error->all(FLERR, "pair_style vdem: no pair_coeff for types {} {} (every pair needs a law)", i,
               j);
  return PairGranHookeHistory::init_one(i, j);
}

double PairVdem::single(int, int, int, int, double, double, double, double&) {
  error->all(FLERR, "pair_style vdem does not support single()");
  return 0.0;
}

void PairVdem::transfer_history(double* source, double* target) {
  target[0] = source[0];
  target[1] = source[1];
  target[2] = -source[2];
}

void PairVdem::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  const bool commit = update->setupflag == 0;

  double** x = atom->x;
  double** f = atom->f;
  double** torque = atom->torque;
  const int* type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;

  const int inum = list->inum;
  const int* ilist = list->ilist;
  const int* numneigh = list->numneigh;
  int** firstneigh = list->firstneigh;
  int** firsttouch = fix_history->firstflag;
  double** firsthistory = fix_history->firstvalue;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    int* touch = firsttouch[i];
    double* allhistory = firsthistory[i];
    const int* jlist = firstneigh[i];
    const vdem::Disk di = vdem::lammps::disk_of(*atom, i);
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      double* history = &allhistory[vdem::lammps::history_size * jj];
      const vdem::Disk dj = vdem::lammps::disk_of(*atom, j);
      const vdem::GeometryResult g = vdem::disk_disk(di, dj);
      if (g.is_error())
        error->one(FLERR, "pair_style vdem: atoms {} and {}: {}", atom->tag[i], atom->tag[j],
                   vdem::to_string(g.status));
      if (!g.in_contact()) {
        touch[jj] = 0;
        for (int m = 0; m < vdem::lammps::history_size; m++) history[m] = 0.0;
        continue;
      }
      touch[jj] = 1;
      if (!start_.empty()) vdem::lammps::start_pair(start_, atom->tag[i], atom->tag[j], history);
      const vdem::PairLoad load =
          vdem::lammps::evaluate(law(type[i], type[j]), history, g.k, dt, commit);
      const vdem::PairBodyLoads b = vdem::moment_update(load, g.k.r_i, g.k.r_j);
      f[i][0] += b.i.force.x();
      f[i][1] += b.i.force.y();
      torque[i][2] += b.i.torque;
      if (newton_pair || j < nlocal) {
        f[j][0] += b.j.force.x();
        f[j][1] += b.j.force.y();
        torque[j][2] += b.j.torque;
      }
      if (evflag)
        ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, b.i.force.x(), b.i.force.y(), 0.0,
                     x[i][0] - x[j][0], x[i][1] - x[j][1], 0.0);
    }
  }
  start_ = {};  // only the first evaluation starts from the file
  if (vflag_fdotr) virial_fdotr_compute();
}
