// Faults, tried as an adversary would: every case below once crashed vdem, lost or corrupted its
// results, or was accepted silently. Each test runs the real `vdem` command and asserts its exit
// status, its message (file, key, value, what was expected, or the cause of an I/O failure) and
// that every file it left reads back: a finished file complete, a ".part" with the status that
// says why it stopped.
// This file: resumed runs, corrupt and hostile packings, and I/O faults.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <hdf5.h>
#include <sys/stat.h>

#include <cstring>

#include "sim/error.hpp"
#include "sim/h5io.hpp"
#include "sim/run.hpp"
#include "sim/scene.hpp"
#include "tests/faults/faults.hpp"

extern char** environ;

namespace {

using namespace vdem::test::faults;
using vdem::test::CliResult;
using vdem::test::expect_all;

class Resumed : public Faults {
 protected:
  // kValid for 0.01 s with a checkpoint every 1e-3 s, stopped after step 100 as if interrupted;
  // returns the scene file.
  std::string interrupted_at_step_100() const {
    const std::string text = replaced(replaced(kValid, "duration = 1e-3", "duration = 1e-2"),
                                      "dt = 1.843e-5", "dt = 1.843e-5\ncheckpoint_every = 1e-3");
    const std::string scene = write("scene.toml", text);
    vdem::RunOptions o;
    o.output_folder = path("out");
    o.threads = 1;
    o.verbosity = 0;
    o.stop_after_step = 100;
    EXPECT_THROW((void)vdem::run_scene(vdem::load_scene(scene), o), vdem::Error);
    return scene;
  }
};

// A resumed run reports (and times) the steps it ran itself: 0.01 s at dt = 1.843e-5 is
// llround(542.6) = 543 steps; checkpoints every llround(1e-3 / 1.843e-5) = 54 steps; stopped
// after step 100, it resumes from step 54 and runs 543 - 54 = 489.
TEST_F(Resumed, CountsItsOwnSteps) {
  const std::string scene = interrupted_at_step_100();
  expect_interrupted(path("out/tiny.h5.part"), "stop_after_step at step 100");
  const CliResult r = vdem_cli({"run", scene, "--out", path("out"), "--resume", "--quiet"});
  EXPECT_EQ(r.status, 0) << r.output;
  expect_all(r.output, {"tiny: 2 particles, 489 steps in"});
  expect_complete(path("out/tiny.h5"));
}

// A resume cannot end before its checkpoint: a --duration shorter than the checkpoint's step
// once "finished" at once, a complete file whose last state lay beyond its end. Checkpoints every
// 54 steps (as above): stopped after step 100, the checkpoint is at step 54; --duration 5e-4 ends
// at llround(27.1) = 27. The refused resume leaves the .part as it was; the right one finishes.
TEST_F(Resumed, EndsAfterItsCheckpoint) {
  const std::string scene = interrupted_at_step_100();
  expect_error(vdem_cli({"run", scene, "--out", path("out"), "--resume", "--duration", "5e-4"}),
               {"cannot resume 'tiny'", "tiny.checkpoint.h5 is at step 54", "ends at step 27",
                "expected a --duration beyond the checkpoint"});
  expect_interrupted(path("out/tiny.h5.part"), "stop_after_step at step 100");
  const CliResult r = vdem_cli({"run", scene, "--out", path("out"), "--resume", "--quiet"});
  EXPECT_EQ(r.status, 0) << r.output;
  expect_complete(path("out/tiny.h5"));
}

// ------------------------------------------------------------------------------------------------
// Corrupt and hostile packings.

// Two disks resting on the floor, each pressed 0.001 in into it and into each other, with a
// history saying each contact was once twice that deep (so they start on the unloading branch).
vdem::h5::Packing resting_pair(std::int64_t id0, std::int64_t id1, bool history) {
  vdem::h5::Packing pk;
  pk.x = {0.5, 0.599};
  pk.y = {0.049, 0.049};
  pk.radius = {0.05, 0.05};
  pk.id = {id0, id1};
  if (history) {
    pk.contacts.a = {id0, id1, id0};
    pk.contacts.b = {-1, -1, id1};  // wall 0, wall 0, the other disk
    pk.contacts.columns = {{"max_overlap", vdem::FieldDimension::length, {0.002, 0.002, 0.002}},
                           {"tangential", vdem::FieldDimension::force, {0, 0, 0}},
                           {"rolling", vdem::FieldDimension::force, {0, 0, 0}}};
  }
  return pk;
}

TEST_F(Faults, PackingIdsOutOfRangeAreRefused) {
  for (const std::int64_t bad : {std::int64_t(-1), std::int64_t(4294967296)}) {
    SCOPED_TRACE(bad);
    const std::string pk = path("bad.h5");
    vdem::h5::write_packing(pk, resting_pair(bad, 7, false), true);
    expect_error(run_scene(kGenerated, {"--packing", pk}),
                 {"bad.h5", "/particles/disks/id " + std::to_string(bad) + " is out of range",
                  "expected ids from 0 to 4294967295"});
    EXPECT_FALSE(fs::exists(path("out/tiny.h5.part")));
  }
  const std::string pk = path("orphan.h5");
  auto orphan = resting_pair(3, 4, true);
  orphan.contacts.b[2] = 5;  // a contact with a particle the packing does not have
  vdem::h5::write_packing(pk, orphan, true);
  expect_error(run_scene(kGenerated, {"--packing", pk}),
               {"orphan.h5", "/contacts/history record 2 names id 5, which no particle has"});
}

// Ids are names, not indices: the largest id (which once wrapped to index 0 and wrote out of
// bounds) and ids of 2e8 (which once took 1.6 GB) run exactly as ids 0 and 1, bit for bit. The
// same bed without its history differs, so the history was placed in every run.
TEST_F(Faults, IdsAreNamesNotIndices) {
  auto run_with_ids = [&](std::int64_t a, std::int64_t b, bool history, const std::string& name) {
    const std::string pk = path(name + ".h5");
    vdem::h5::write_packing(pk, resting_pair(a, b, history), true);
    const CliResult r =
        run_scene(replaced(kGenerated, "name = \"tiny\"", "name = \"" + name + "\""),
                  {"--packing", pk, "--quiet"});
    EXPECT_EQ(r.status, 0) << r.output;
    const std::string out = path("out/" + name + ".h5");
    expect_complete(out);
    const auto f = vdem::h5::Reader::open(out);
    std::vector<double> all = f.read_series("/observables/kinetic").value.data;
    for (const char* s : {"/observables/stored_normal", "/observables/dissipated_normal"})
      for (double v : f.read_series(s).value.data) all.push_back(v);
    for (double v : f.read_frame("/particles/disks/position", 1).data) all.push_back(v);
    return all;
  };
  const auto small = run_with_ids(0, 1, true, "small");
  const auto top = run_with_ids(4294967295, 4294967294, true, "top");
  const auto large = run_with_ids(200000000, 200000001, true, "large");
  const auto none = run_with_ids(0, 1, false, "none");
  ASSERT_EQ(small.size(), top.size());
  ASSERT_EQ(small.size(), large.size());
  EXPECT_EQ(small, top);
  EXPECT_EQ(small, large);
  EXPECT_NE(small, none);
}

// A dataset that declares far more values than the file stores (a damaged or hostile file) is
// refused before the reader allocates them: here 1e9 positions (16 GB) in a file of a few KB.
TEST_F(Faults, DeclaredShapeBeyondTheFileIsRefused) {
  const std::string pk = path("huge.h5");
  {
    const hid_t f = H5Fcreate(pk.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t str = H5Tcopy(H5T_C_S1);
    H5Tset_size(str, 9);
    const hid_t scalar = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f, "status", str, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, str, "complete");
    H5Aclose(a);
    const hsize_t dims[2] = {1000000000, 2}, chunk[2] = {1024, 2};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 2, chunk);
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    const hid_t d =
        H5Dcreate2(f, "/particles/disks/position", H5T_IEEE_F64LE, space, lcpl, dcpl, H5P_DEFAULT);
    for (hid_t h : {d}) H5Dclose(h);
    H5Pclose(lcpl), H5Pclose(dcpl), H5Sclose(space), H5Sclose(scalar), H5Tclose(str);
    H5Fclose(f);
  }
  ASSERT_LT(fs::file_size(pk), 100000u);
  expect_error(run_scene(kGenerated, {"--packing", pk}),
               {"huge.h5", "/particles/disks/position", "declares 2000000000 values",
                "truncated or damaged"});
}

// A packing whose HDF5 structures are damaged: HDF5 does not check them all, and eight bytes of
// 0xff in the global heap (which holds the file's variable-length strings) made it crash with
// SIGSEGV or SIGABRT, loop, or allocate 4 GB. vdem reads an input file in a child process first,
// with bounded memory and CPU time. Each damaged variant of the heap either runs (the bytes held
// nothing the run reads) or is refused with one line naming the file; none crashes.
TEST_F(Faults, DamagedPackingIsRefusedNotACrash) {
  const std::string good = path("good.h5");
  vdem::h5::write_packing(good, resting_pair(0, 1, true), true);
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto heap = bytes.find("GCOL");
  ASSERT_NE(heap, std::string::npos) << "no global heap in the packing";
  int refused = 0, damaged_named = 0;
  for (std::size_t at = heap + 16; at + 8 <= std::min(bytes.size(), heap + 400); at += 8) {
    SCOPED_TRACE(at - heap);
    std::string damaged = bytes;
    damaged.replace(at, 8, std::string(8, '\xff'));
    const std::string pk = write("damaged.h5", damaged);
    const CliResult r = run_scene(kGenerated, {"--packing", pk, "--quiet", "--overwrite"});
    if (r.status == 0) {
      expect_complete(path("out/tiny.h5"));
      continue;
    }
    ++refused;
    expect_error(r, {pk});
    if (r.output.find("is damaged: reading it") != std::string::npos) ++damaged_named;
    EXPECT_FALSE(fs::exists(path("out/tiny.h5.part")));
  }
  EXPECT_GT(refused, 0) << "no damaged variant was refused: the test damaged nothing read";
  EXPECT_GT(damaged_named, 0) << "no variant reached the child's crash or limit";
}

// ------------------------------------------------------------------------------------------------
// I/O faults.

pid_t spawn_run(const std::vector<std::string>& args, const std::string& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<std::string> all{VDEM_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, VDEM_CLI, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

bool wait_for(const fs::path& p) {
  for (int k = 0; k < 600 && !fs::exists(p); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  return fs::exists(p);
}

// Waits for a spawned run that must stop with exit status 1 (no crash); what it printed.
std::string log_of_failed_run(pid_t live, const std::string& log) {
  int status = 0;
  EXPECT_EQ(waitpid(live, &status, 0), live);
  EXPECT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 1);
  std::stringstream text;
  text << std::ifstream(log).rdbuf();
  return text.str();
}

// A second run of the same case, even with --overwrite, is refused while the first one writes,
// and it no longer truncates the live file first: the first run's file stays whole.
TEST_F(Faults, OverwriteNeverTouchesALiveRun) {
  const std::string scene =
      write("scene.toml", replaced(kValid, "duration = 1e-3", "duration = 1000.0"));
  const pid_t live =
      spawn_run({"run", scene, "--out", path("out"), "--threads", "1"}, path("live.txt"));
  const fs::path part = path("out/tiny.h5.part");
  ASSERT_TRUE(wait_for(part));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto before = fs::file_size(part);
  ASSERT_GT(before, 0u);
  expect_error(vdem_cli({"run", scene, "--out", path("out"), "--overwrite"}),
               {"tiny.h5.part", "is being written by another run"});
  EXPECT_GE(fs::file_size(part), before);
  ASSERT_EQ(kill(live, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(live, &status, 0), live);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_FALSE(fs::exists(path("out/tiny.h5")));
  expect_interrupted(part.string(), "signal 2 at step");
}

// The results folder removed while a run writes into it: one line naming the file and the
// cause at the next write, exit 1, no crash.
TEST_F(Faults, VanishedFolderIsNamed) {
  const std::string scene =
      write("scene.toml", replaced(kValid, "duration = 1e-3", "duration = 1000.0"));
  const pid_t live =
      spawn_run({"run", scene, "--out", path("out"), "--threads", "1"}, path("live.txt"));
  ASSERT_TRUE(wait_for(path("out/tiny.h5.part")));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  fs::remove_all(path("out"));
  expect_all(log_of_failed_run(live, path("live.txt")),
             {"vdem: cannot write HDF5 file '" + path("out") + "/tiny.h5.part'",
              "the folder '" + path("out") + "' is gone (No such file or directory)"});
}

// A full disk (a 2 MB tmpfs): one line naming the file and the cause, exit 1, no crash at exit,
// and the ".part" readable with status "interrupted: <cause>" and everything written before.
class FullDisk : public Faults {
 protected:
  void SetUp() override {
    Faults::SetUp();
    if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a 2 MB tmpfs; skipped";
    fs::create_directories(path("full"));
    if (::mount("tmpfs", path("full").c_str(), "tmpfs", 0, "size=2m") != 0)
      GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << "); skipped";
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) ::umount2(path("full").c_str(), MNT_DETACH);
    Faults::TearDown();
  }
  bool mounted_ = false;
};

TEST_F(FullDisk, KeepsWhatWasWrittenAndSaysWhy) {
  // A snapshot every step for 1 s: far more than 2 MB.
  const std::string text = replaced(replaced(kValid, "duration = 1e-3", "duration = 1.0"),
                                    "snapshot_every = 5e-4", "snapshot_every = 1.843e-5");
  const CliResult r = vdem_cli({"run", write("scene.toml", text), "--out", path("full")});
  expect_error(
      r, {"cannot write HDF5 file '" + path("full") + "/tiny.h5.part'", "No space left on device"});
  expect_interrupted(path("full/tiny.h5.part"), "No space left on device");
  const auto f = vdem::h5::Reader::open(path("full/tiny.h5.part"));
  const std::size_t frames = f.frames("/particles/disks/position");
  EXPECT_GT(frames, 10u);  // most of the 2 MB holds snapshots
  for (std::size_t k = 0; k < frames; ++k) (void)f.read_frame("/particles/disks/position", k);
  EXPECT_FALSE(fs::exists(path("full/tiny.h5")));
}

// A disk too full for the file's reserve: refused at creation, with nothing left behind that
// would block the next run, which succeeds once there is room.
TEST_F(FullDisk, NoSpaceEvenForTheReserve) {
  // Fill the disk to the last 100 KB: the results file cannot even set its reserve aside.
  {
    std::ofstream fill(path("full/fill"), std::ios::binary);
    const std::string block(4096, 'x');
    for (int k = 0; k < (2048 - 100) / 4; ++k) fill << block;
  }
  const std::string scene = write("scene.toml", kValid);
  const CliResult r = vdem_cli({"run", scene, "--out", path("full")});
  expect_error(r, {path("full") + "/tiny.h5.part", "No space left on device"});
  EXPECT_FALSE(fs::exists(path("full/tiny.h5.part")));  // nothing that blocks the next run
  fs::remove(path("full/fill"));
  const CliResult again = vdem_cli({"run", scene, "--out", path("full")});
  EXPECT_EQ(again.status, 0) << again.output;
  expect_complete(path("full/tiny.h5"));
}

// The disk fills while a checkpointed run writes (its results or its next checkpoint, whichever
// writes first): the run stops with the cause, its .part keeps its status and the last
// checkpoint stays whole (each is written beside it and renamed), so with room again --resume
// finishes the run. 2 s at dt = 1.843e-5 is llround(108518.7) = 108519 steps, long
// enough (seconds) for the disk to fill first.
TEST_F(FullDisk, CheckpointedRunResumesAfterTheDiskFilled) {
  const std::string text =
      replaced(replaced(replaced(kValid, "duration = 1e-3", "duration = 2.0"), "dt = 1.843e-5",
                        "dt = 1.843e-5\ncheckpoint_every = 1e-3"),
               "snapshot_every = 5e-4", "observe_every = 1e-3");
  const std::string scene = write("scene.toml", text);
  const pid_t live =
      spawn_run({"run", scene, "--out", path("full"), "--threads", "1"}, path("live.txt"));
  ASSERT_TRUE(wait_for(path("full/tiny.checkpoint.h5")));
  {  // fill the disk to the last byte
    std::ofstream fill(path("full/fill"), std::ios::binary);
    const std::string block(4096, 'x');
    while (fill.write(block.data(), std::streamsize(block.size())) && fill.flush()) {
    }
  }
  expect_all(log_of_failed_run(live, path("live.txt")),
             {"vdem: cannot ", "HDF5 file '" + path("full/tiny."), "No space left on device"});
  expect_interrupted(path("full/tiny.h5.part"), "No space left on device");
  {
    const auto ck = vdem::h5::Reader::open(path("full/tiny.checkpoint.h5"));
    EXPECT_EQ(ck.attribute_string("/", "status"), "complete");
  }
  // Room again: the folder moved to a disk with space (the run's results, its checkpoint and
  // their reserves need more than the 2 MB disk holds).
  fs::remove(path("full/fill"));
  fs::copy(path("full"), path("again"));
  const CliResult r = vdem_cli({"run", scene, "--out", path("again"), "--resume", "--quiet"});
  EXPECT_EQ(r.status, 0) << r.output;
  expect_complete(path("again/tiny.h5"));
  const auto f = vdem::h5::Reader::open(path("again/tiny.h5"));
  EXPECT_EQ(f.read_series("/observables/load").step.back(), 108519);
}

}  // namespace
