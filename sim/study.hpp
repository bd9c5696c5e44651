// vdem — the punch study: one deposition shared by every case, the cases in parallel processes
// with a progress display, then the figures and the report.
#pragma once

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

}  // namespace vdem
