// An interrupted run (SIGINT, SIGTERM) closes its HDF5 file with everything recorded so far,
// says so, and exits non-zero: the real `vdem` executable, signalled while it runs.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "sim/h5io.hpp"
#include "tests/support/two_disk_scene.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

// Two disks resting on a floor for a long time: the run is still going when the signal comes.
const std::string kScene = vdem::test::two_disk_scene("1000.0", "observe_every = 1e-3\n");

void interrupted_by(int sig) {
  const fs::path dir = fs::temp_directory_path() /
                       ("vdem-signal-" + std::to_string(::getpid()) + "-" + std::to_string(sig));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene = (dir / "tiny.toml").string(), log = (dir / "log.txt").string();
  std::ofstream(scene) << kScene;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<std::string> args = {VDEM_EXE,    "run", scene, "--out", (dir / "out").string(),
                                   "--threads", "1"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, VDEM_EXE, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  // Wait until the run is stepping (its results file exists), then let it record a little.
  const fs::path part = dir / "out" / "tiny.h5.part";
  for (int k = 0; k < 600 && !fs::exists(part); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(part));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(kill(pid, sig), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));  // handled, not killed by the signal
  EXPECT_EQ(WEXITSTATUS(status), 1);
  std::stringstream text;
  text << std::ifstream(log).rdbuf();
  EXPECT_NE(text.str().find("interrupted (signal " + std::to_string(sig) + " at step"),
            std::string::npos)
      << text.str();
  EXPECT_NE(text.str().find("everything recorded so far is in"), std::string::npos) << text.str();
  EXPECT_FALSE(fs::exists(dir / "out" / "tiny.h5"));  // never mistaken for a finished run
  const auto r = vdem::h5::Reader::open(part.string());
  EXPECT_EQ(
      r.attribute_string("/", "status").rfind("interrupted: signal " + std::to_string(sig), 0), 0u);
  const auto load = r.read_series("/observables/load");
  EXPECT_GE(load.step.size(), 2u);  // step 0 and at least one more observation were kept
  EXPECT_EQ(r.frames("/particles/disks/position"), 1u);  // the state at the signal
}

TEST(Signals, SigintKeepsWhatWasRecorded) {
  interrupted_by(SIGINT);
}
TEST(Signals, SigtermKeepsWhatWasRecorded) {
  interrupted_by(SIGTERM);
}

}  // namespace
