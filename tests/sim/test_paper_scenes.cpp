// The seven Table-2 scene files: they load, they are the paper's cases, and they share one
// deposition (issue 6: "the settled packing saved once and reused by every case").
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "sim/run.hpp"
#include "sim/scene.hpp"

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

}  // namespace
}  // namespace vdem
