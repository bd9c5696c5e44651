#include "study.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <vector>

#include "error.hpp"
#include "h5io.hpp"
#include "run.hpp"
#include "scene.hpp"

extern char** environ;

namespace vdem {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Child {
  std::string name, scene;
  pid_t pid = -1;
  int fd = -1;         // read end of the child's stderr
  std::string buffer;  // partial line
  std::ofstream log;
  double t = 0, indentation = 0, sps = 0, left = 0;
  std::size_t step = 0, total = 0;
  int status = -1;  // exit status once done
  int threads = 1;
  bool skipped = false;
  std::string last_error;
};

// A finished result of the same scene text can be reused; a different one needs --overwrite.
bool reusable(const std::string& h5, const Scene& s, bool overwrite) {
  if (!fs::exists(h5) || overwrite) return false;
  const h5::Reader r = h5::Reader::open(h5);
  if (r.has_attribute("/parameters", "scene_text") &&
      r.attribute_string("/parameters", "scene_text") == s.text)
    return true;
  throw Error(h5 + " holds a finished run of a different '" + s.name +
              "' scene: expected --overwrite to replace it, or another --out folder");
}

void spawn(Child& c, const StudyOptions& o, const std::string& folder, const std::string& packing,
           int threads) {
  int fds[2];
  if (pipe(fds) != 0) throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_adddup2(&fa, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  std::vector<std::string> args = {o.self,
                                   "run",
                                   c.scene,
                                   "--out",
                                   folder,
                                   "--packing",
                                   packing,
                                   "--threads",
                                   std::to_string(threads),
                                   "--machine-progress"};
  if (o.overwrite) args.push_back("--overwrite");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int rc = posix_spawn(&c.pid, o.self.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fds[1]);
  if (rc != 0) throw Error("cannot start '" + o.self + "': " + std::strerror(rc));
  c.fd = fds[0];
  c.log.open((fs::path(folder) / (c.name + ".log")).string());
}

// Lines "PROGRESS <t> <indentation> <step> <total> <steps/s>" update the display; every line goes
// to the case's log.
void consume(Child& c, const char* data, std::size_t n) {
  c.buffer.append(data, n);
  std::size_t pos;
  while ((pos = c.buffer.find('\n')) != std::string::npos) {
    const std::string line = c.buffer.substr(0, pos);
    c.buffer.erase(0, pos + 1);
    if (line.rfind("PROGRESS ", 0) == 0) {
      std::istringstream is(line.substr(9));
      is >> c.t >> c.indentation >> c.step >> c.total >> c.sps;
      c.left = c.sps > 0 ? double(c.total - c.step) / c.sps : 0;
    } else {
      c.log << line << "\n";
      if (line.rfind("vdem: ", 0) == 0) c.last_error = line;
    }
  }
  c.log.flush();
}

void display(const std::vector<Child>& cs, bool tty, double elapsed) {
  std::ostringstream os;
  char buf[256];
  for (const Child& c : cs) {
    const char* state = c.skipped       ? "reused"
                        : c.status == 0 ? "done"
                        : c.status > 0  ? "FAILED"
                        : c.pid > 0     ? "running"
                                        : "waiting";
    std::snprintf(
        buf, sizeof buf,
        "  %-12s %-8s indentation %6.4f in  step %6zu/%-6zu %7.0f steps/s  %5.0f s left\n",
        c.name.c_str(), state, c.indentation, c.step, c.total, c.sps, c.left);
    os << buf;
  }
  std::snprintf(buf, sizeof buf, "  elapsed %.0f s\n", elapsed);
  os << buf;
  if (tty) std::fprintf(stderr, "\x1b[%zuA", cs.size() + 1);  // redraw in place
  std::fputs(os.str().c_str(), stderr);
}

}  // namespace

int study_case_threads(int cores, int jobs, std::size_t to_start) noexcept {
  const int sharing = int(std::min<std::size_t>(std::size_t(std::max(1, jobs)), to_start));
  return std::max(1, cores / std::max(1, sharing));
}

int run_study(const StudyOptions& o) {
  if (!fs::is_directory(o.scenes)) throw Error(o.scenes + ": the scenes folder does not exist");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(o.scenes))
    if (e.path().extension() == ".toml" && e.path().filename() != "base.toml")
      files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(o.scenes + ": no case files (*.toml besides base.toml)");
  std::vector<Scene> scenes;
  for (const auto& f : files) scenes.push_back(load_scene(f));  // every file validated up front
  const std::string folder = o.output.empty() ? scenes.front().output.folder : o.output;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || access(folder.c_str(), W_OK) != 0)
    throw Error("results folder '" + folder + "' cannot be created or written");
  const auto start = Clock::now();

  // One deposition per distinct deposition key (the paper's cases share one).
  std::map<std::string, std::string> packing_of;
  RunOptions ro;
  ro.output_folder = folder;
  ro.progress = print_progress;
  std::vector<Child> cs(scenes.size());
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    const Scene& s = scenes[k];
    cs[k].name = s.name;
    cs[k].scene = files[k];
    cs[k].skipped = reusable((fs::path(folder) / (s.name + ".h5")).string(), s, o.overwrite);
    if (cs[k].skipped) continue;
    if (!s.generate)
      throw Error(files[k] + ": a study case needs [particles.generate] for the shared deposition");
    const std::string key = deposition_key(s);
    if (!packing_of.count(key))
      packing_of[key] = deposit(s, ro, (fs::path(folder) / ("packing-" + key + ".h5")).string());
  }

  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::max(1, o.jobs > 0 ? o.jobs : cores);
  std::size_t pending = 0;
  for (const Child& c : cs) pending += !c.skipped;
  const int threads = study_case_threads(cores, jobs, pending);
  const bool tty = isatty(STDERR_FILENO);
  std::fprintf(stderr,
               "study: %zu cases (%zu to run) in %s, %d at a time, %d thread(s) each (the last "
               "ones more, where cores would idle)\n",
               cs.size(), pending, folder.c_str(), jobs, threads);
  if (tty) std::fputs(std::string(cs.size() + 1, '\n').c_str(), stderr);
  install_stop_handlers();
  std::size_t next = 0;
  int running = 0;
  auto last = Clock::now() - std::chrono::seconds(60);
  while (true) {
    while (running < jobs && next < cs.size()) {
      Child& c = cs[next++];
      if (c.skipped) continue;
      // A last case starts while the one before it finishes: for that moment there is a thread
      // more than cores (the team barriers then block, not spin).
      c.threads = study_case_threads(cores, jobs, pending--);
      spawn(c, o, folder, packing_of.at(deposition_key(scenes[std::size_t(&c - cs.data())])),
            c.threads);
      ++running;
    }
    if (running == 0) break;
    std::vector<pollfd> pf;
    std::vector<Child*> who;
    for (Child& c : cs)
      if (c.fd >= 0) pf.push_back({c.fd, POLLIN, 0}), who.push_back(&c);
    poll(pf.data(), pf.size(), 500);
    for (std::size_t k = 0; k < pf.size(); ++k) {
      if (!(pf[k].revents & (POLLIN | POLLHUP))) continue;
      char buf[4096];
      const ssize_t n = read(pf[k].fd, buf, sizeof buf);
      if (n > 0) {
        consume(*who[k], buf, std::size_t(n));
        continue;
      }
      Child& c = *who[k];
      close(c.fd);
      c.fd = -1;
      int st = 0;
      waitpid(c.pid, &st, 0);
      c.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      if (c.status == 0) c.step = c.total, c.left = 0;
      --running;
    }
    if (stop_signal.load()) {
      for (Child& c : cs)
        if (c.fd >= 0) kill(c.pid, SIGTERM);  // children keep what they recorded and say so
    }
    const auto now = Clock::now();
    if (now - last > (tty ? std::chrono::seconds(1) : std::chrono::seconds(15))) {
      last = now;
      display(cs, tty, std::chrono::duration<double>(now - start).count());
    }
  }
  display(cs, tty, std::chrono::duration<double>(Clock::now() - start).count());
  int failed = 0;
  for (const Child& c : cs) {
    if (c.skipped || c.status == 0) continue;
    ++failed;
    std::fprintf(stderr, "study: case %s failed (exit %d): %s (log: %s)\n", c.name.c_str(),
                 c.status, c.last_error.c_str(), (fs::path(folder) / (c.name + ".log")).c_str());
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  std::fprintf(stderr, "study: %zu cases, %d failed, %.1f s wall\n", cs.size(), failed, wall);
  {
    std::ofstream t(fs::path(folder) / "study_timing.txt");
    t << "wall_time_s " << wall << "\njobs " << jobs << "\nthreads_per_job " << threads << "\n";
    for (const Child& c : cs)
      if (!c.skipped) t << "threads " << c.name << " " << c.threads << "\n";
  }
  if (o.figures && failed == 0 && !stop_signal.load()) {
    const fs::path scripts = fs::path(VDEM_SOURCE_DIR) / "scripts";
    const std::string cmd =
        "/usr/bin/python3 '" + (scripts / "report.py").string() + "' --figures '" + folder + "'";
    std::fprintf(stderr, "study: %s\n", cmd.c_str());
    if (std::system(cmd.c_str()) != 0) {
      std::fprintf(stderr, "study: the figures or the report failed (see above)\n");
      return 1;
    }
  }
  return failed == 0 && !stop_signal.load() ? 0 : 1;
}

}  // namespace vdem
