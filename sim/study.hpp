// vdem — the punch study: one deposition shared by every case, the cases in parallel processes
// with a progress display, then the figures and the report.
#pragma once

#include <cstddef>
#include <string>

namespace vdem {

struct StudyOptions {
  std::string scenes = "scenes/paper";  // every *.toml but base.toml is a case
  std::string output;                   // results folder; empty = the scenes' output.folder
  int jobs = 0;                         // parallel cases; 0 = all cores
  bool overwrite = false;               // run again cases whose finished results exist
  bool figures = true;                  // run scripts/figures.py and scripts/report.py
  std::string self;                     // path of the vdem executable (for the child processes)
};

// Returns the process exit status: 0 when every case finished.
int run_study(const StudyOptions& o);

// Threads for the next case to start, when `to_start` cases (it included) are still to start and
// `jobs` run at a time on `cores`: the cores shared among the cases that can run beside it, so
// the last of 7 cases on 2 cores takes both, not one while the other idles. (A case's results are
// the same bits on any thread count.)
[[nodiscard]] int study_case_threads(int cores, int jobs, std::size_t to_start) noexcept;

}  // namespace vdem
