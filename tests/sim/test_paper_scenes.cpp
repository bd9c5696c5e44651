// The seven Table-2 scene files: they load, they are the paper's cases, and they share one
// deposition (issue 6: "the settled packing saved once and reused by every case").
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "sim/run.hpp"
#include "sim/scene.hpp"
#include "sim/study.hpp"

namespace vdem {
namespace {

namespace fs = std::filesystem;

std::map<std::string, Scene> paper_cases() {
  std::map<std::string, Scene> out;
  for (const auto& e : fs::directory_iterator(fs::path(VDEM_SOURCE_DIR) / "scenes" / "paper"))
    if (e.path().extension() == ".toml" && e.path().filename() != "base.toml") {
      Scene s = load_scene(e.path().string());
      out.emplace(s.name, std::move(s));
    }
  return out;
}

TEST(PaperScenes, SevenCasesOfTable2) {
  const auto cases = paper_cases();
  ASSERT_EQ(cases.size(), 7u);
  struct Row {
    double f, width, km, mtan;
  };
  const std::map<std::string, Row> table2 = {
      {"Km=0", {0, 1, 0, 0.1}},           {"Km=50", {0, 1, 50, 0.1}},
      {"Km=300", {0, 1, 300, 0.1}},       {"Km=1000", {0, 1, 1000, 0.1}},
      {"Frictional", {0.36, 1, 50, 0.1}}, {"Small", {0, 0.4, 50, 0.1}},
      {"Mtan=0.5", {0, 1, 50, 0.5}}};
  for (const auto& [name, row] : table2) {
    ASSERT_TRUE(cases.count(name)) << name;
    const Scene& s = cases.at(name);
    EXPECT_EQ(s.particle_wall.friction, row.f) << name;
    EXPECT_EQ(s.particle_punch.friction, row.f) << name;
    EXPECT_EQ(s.punch->width, row.width) << name;
    EXPECT_EQ(s.particle_particle.k_rolling, row.km) << name;
    EXPECT_EQ(s.particle_particle.rolling_friction, row.mtan) << name;
    EXPECT_EQ(s.dt, 1.843e-5) << name;
    EXPECT_EQ(s.generate->count, 7503u) << name;
  }
}

TEST(PaperScenes, AllCasesShareOneDeposition) {
  std::set<std::string> keys;
  for (const auto& [name, s] : paper_cases()) keys.insert(deposition_key(s));
  EXPECT_EQ(keys.size(), 1u);
}

// The study's seven cases on the 2-core machine, two at a time: the first six run on one thread
// each, the last alone on both (it ran on one while the other core idled for the 14-18 s a case
// takes: docs/performance.md, session 9). Then, for any pool: at least one thread a case, and the
// cases that can run side by side never given more threads in all than cores (or one each).
TEST(Study, LastCasesTakeTheIdleCores) {
  std::vector<int> got;
  for (std::size_t left = 7; left > 0; --left) got.push_back(study_case_threads(2, 2, left));
  EXPECT_EQ(got, (std::vector<int>{1, 1, 1, 1, 1, 1, 2}));
  // Never more threads in all than cores while the pool is full; never fewer than one.
  for (int cores : {1, 2, 3, 8})
    for (int jobs : {1, 2, 3, 8, 16})
      for (std::size_t left = 1; left <= 20; ++left) {
        const int t = study_case_threads(cores, jobs, left);
        EXPECT_GE(t, 1);
        const int beside = int(std::min<std::size_t>(std::size_t(jobs), left));
        EXPECT_LE(t * beside, std::max(cores, beside)) << cores << " " << jobs << " " << left;
      }
}

}  // namespace
}  // namespace vdem
