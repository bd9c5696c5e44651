// vdem plugin for LAMMPS — parsing and validation of the contact law's keywords.
#include "vdem_law.h"

#include <algorithm>
#include <array>
#include <fstream>
#include <map>
#include <sstream>

#include "error.h"
#include "lammps.h"
#include "utils.h"

namespace vdem::lammps {

Law parse_law(LAMMPS_NS::LAMMPS* lmp, const std::string& command, int narg, char** arg, int& iarg) {
  std::string normal_law;
  std::map<std::string, double> numbers;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    const bool is_number =
        std::find(law_numbers.begin(), law_numbers.end(), key) != law_numbers.end();
    if (!is_number && key != "normal_law") break;
    if (iarg + 1 >= narg)
      lmp->error->all(FLERR, "{}: keyword {} has no value ({})", command, key, law_usage);
    if (numbers.count(key) || (key == "normal_law" && !normal_law.empty()))
      lmp->error->all(FLERR, "{}: keyword {} given twice", command, key);
    if (is_number)
      numbers[key] = LAMMPS_NS::utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    else
      normal_law = arg[iarg + 1];
    iarg += 2;
  }
  Law law;
  if (const std::string m = assemble_law(normal_law, numbers, law); !m.empty())
    lmp->error->all(FLERR, "{}: {}", command, m);
  return law;
}

StartHistory read_start_history(LAMMPS_NS::LAMMPS* lmp, const std::string& command,
                                const std::string& path) {
  std::ifstream in(path);
  if (!in) lmp->error->all(FLERR, "{}: history file {}: cannot open", command, path);
  StartHistory s;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (const auto c = line.find('#'); c != std::string::npos) line.resize(c);
    std::istringstream ls(line);
    std::string kind;
    if (!(ls >> kind)) continue;
    long a = 0, b = 0;
    std::array<double, 3> v{};
    bool ok = false;
    if (kind == "pair" && (ls >> a >> b >> v[0] >> v[1] >> v[2])) {
      ok = a != b;
      if (b < a) {
        std::swap(a, b);
        v[2] = -v[2];
      }
      s.pairs[{a, b}] = v;
    } else if (kind == "plane" && (ls >> a >> b >> v[0] >> v[1] >> v[2])) {
      ok = b >= 1;
      s.sides[{a, b}] = v;
    } else if (kind == "punch" && (ls >> a >> v[0] >> v[1] >> v[2])) {
      ok = true;
      s.sides[{a, 0}] = v;
    }
    if (!ok)
      lmp->error->all(FLERR,
                      "{}: history file {} line {}: expected 'pair A B D f_s m_c', "
                      "'plane ID K D f_s m_c' or 'punch ID D f_s m_c'",
                      command, path, lineno);
  }
  return s;
}

}  // namespace vdem::lammps
