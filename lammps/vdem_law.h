// vdem plugin for LAMMPS — the contact law of `pair_style vdem` and `fix vdem/wall`, read from
// keyword/value arguments (the keywords of contact_law.hpp) and validated with vdem's own
// parameter checks; the start history of a run read from a file.
#pragma once

#include <array>
#include <map>
#include <string>
#include <utility>

#include "atom.h"
#include "contact_law.hpp"
#include "kernels/geometry.hpp"

namespace LAMMPS_NS {
class LAMMPS;
}

namespace vdem::lammps {

// Parses law keywords from arg[iarg] on; stops at the first word that is not a law keyword and
// leaves iarg there. Reports errors through LAMMPS's error->all, prefixed by `command`
// (e.g. "pair_coeff vdem"), naming the keyword, the value and what was expected.
Law parse_law(LAMMPS_NS::LAMMPS* lmp, const std::string& command, int narg, char** arg, int& iarg);

// Atom i of a 2D `atom_style sphere` system as vdem's kernels see it.
[[nodiscard]] inline Disk disk_of(const LAMMPS_NS::Atom& atom, int i) {
  return {{atom.x[i][0], atom.x[i][1]},
          {atom.v[i][0], atom.v[i][1]},
          atom.omega[i][2],
          atom.radius[i],
          atom.rmass[i]};
}

// Contact history to start from (e.g. a settled packing's), read from a text file whose lines are
//   pair  ID_A ID_B D f_s m_c     a disk-disk contact, seen from A (n from B to A)
//   plane ID K D f_s m_c          the contact of disk ID with the K-th plane of fix vdem/wall
//   punch ID D f_s m_c            the contact of disk ID with the punch
// (`#` starts a comment). Every MPI rank reads the whole file.
struct StartHistory {
  std::map<std::pair<long, long>, std::array<double, 3>> pairs;  // (A, B) with A < B, from A
  std::map<std::pair<long, long>, std::array<double, 3>> sides;  // (ID, slot), slot 0 = punch
  [[nodiscard]] bool empty() const { return pairs.empty() && sides.empty(); }
};
StartHistory read_start_history(LAMMPS_NS::LAMMPS* lmp, const std::string& command,
                                const std::string& path);
// The start history of the pair (a, b) seen from a, if any.
inline bool start_pair(const StartHistory& s, long a, long b, double* history) {
  const bool swap = b < a;
  const auto it = s.pairs.find(swap ? std::pair{b, a} : std::pair{a, b});
  if (it == s.pairs.end()) return false;
  history[0] = it->second[0];
  history[1] = it->second[1];                          // f_s: t and v_c . t both flip
  history[2] = swap ? -it->second[2] : it->second[2];  // m_c flips with the pair's order
  return true;
}

}  // namespace vdem::lammps
