// Bad input: particle types. Each invalid [[particles.types]] entry, particle type or generated
// type assignment stops with one vdem::Error naming the file and line, the key, the value and
// what was expected. The expected fragments are written from the scene text and the documented
// keys, not from the reader.
#include <gtest/gtest.h>

#include <string>

#include "tests/badinput/badinput.hpp"

namespace {

using namespace vdem::test::badinput;
using vdem::test::expect_all;

// The valid two-disk scene with two types, the second disk heavy.
std::string typed() {
  std::string t = replace_line(kValid, "density = ",
                               "density = 0.2476\n[[particles.types]]\nname = \"light\"\n"
                               "[[particles.types]]\nname = \"heavy\"\ndensity = 0.5");
  return replace_line(t, "position = [0.7, 0.05]", "position = [0.7, 0.05]\ntype = \"heavy\"");
}

// "file:line" of the first line of `text` starting with `line`.
std::string at(const std::string& file, const std::string& text, const std::string& line) {
  return file + ":" + std::to_string(line_of(text, line));
}

// `text` without its [[particles.list]] entries.
std::string without_list(std::string t) {
  for (const char* line :
       {"[[particles.list]]", "position = [0.5, 0.05]", "radius = 0.05", "[[particles.list]]",
        "position = [0.7, 0.05]", "type = \"heavy\"", "radius = 0.05"})
    t = replace_line(t, line, "");
  return t;
}

TEST_F(BadInput, TypedSceneRuns) {  // the positive control of the cases below
  const std::string p = write("scene.toml", typed());
  const auto r = run_cli({"run", p, "--out", path("out")});
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST_F(BadInput, UnknownParticleType) {
  const std::string text = replace_line(typed(), "type = \"heavy\"", "type = \"hevy\"");
  expect_all(load_error(text), {at(path("scene.toml"), text, "type = \"hevy\""),
                                "particles.list[1].type", "hevy", "one of \"light\" \"heavy\""});
  expect_all(run_bad(text).output, {"particles.list[1].type"});
}

TEST_F(BadInput, DuplicateTypeName) {
  const std::string text = replace_line(typed(), "name = \"heavy\"", "name = \"light\"");
  expect_all(load_error(text), {path("scene.toml") + ":", "particles.types[1].name", "light",
                                "a name no other [[particles.types]] entry has"});
}

TEST_F(BadInput, BadTypeName) {
  const std::string text = replace_line(typed(), "name = \"heavy\"", "name = \"he avy\"");
  expect_all(load_error(text), {at(path("scene.toml"), text, "name = \"he avy\""),
                                "particles.types[1].name", "he avy", "letters, digits"});
}

// Without particles.density a type must give its own.
TEST_F(BadInput, TypeWithoutDensity) {
  const std::string text = replace_line(typed(), "density = 0.2476", "");
  expect_all(load_error(text), {"particles.types[0].density is missing",
                                "or particles.density, which every type inherits"});
}

TEST_F(BadInput, TypeDensityOutOfRange) {
  const std::string text = replace_line(typed(), "density = 0.5", "density = -0.5");
  expect_all(load_error(text), {at(path("scene.toml"), text, "density = -0.5"),
                                "particles.types[1].density", "-0.5", "a finite number > 0"});
}

TEST_F(BadInput, UnknownKeyOfAType) {
  const std::string text = replace_line(typed(), "density = 0.5", "density = 0.5\ncolour = 1");
  expect_all(load_error(text), {"unknown key 'particles.types[1].colour'"});
}

// A generated bed: a pattern names only types, a mix only types with weights > 0, not both.
std::string generated(const std::string& assignment) {
  return replace_line(without_list(typed()), "[domain]",
                      "[particles.generate]\ncount = 4\nradius_min = 0.05\nradius_max = 0.05\n"
                      "region = [0.0, 0.0, 2.0, 1.0]\n" +
                          assignment + "\n[domain]");
}

TEST_F(BadInput, GeneratedPatternWithUnknownType) {
  const std::string text = generated("types = [\"light\", \"steel\"]");
  expect_all(load_error(text),
             {at(path("scene.toml"), text, "types = "), "particles.generate.types", "steel",
              "type names (of \"light\" \"heavy\")"});
}

TEST_F(BadInput, GeneratedMixWithUnknownTypeOrBadWeight) {
  std::string text = generated("mix = { light = 1.0, steel = 2.0 }");
  expect_all(load_error(text),
             {"particles.generate.mix.steel", "a type name (one of \"light\" \"heavy\")"});
  text = generated("mix = { light = 1.0, heavy = 0.0 }");
  expect_all(load_error(text), {"particles.generate.mix.heavy", "0", "a finite number > 0"});
}

TEST_F(BadInput, GeneratedPatternAndMixTogether) {
  const std::string text = generated("types = [\"light\"]\nmix = { heavy = 1.0 }");
  expect_all(load_error(text), {"particles.generate.mix", "either types = [...]", "not both"});
}

// A packing file carries no types.
TEST_F(BadInput, PackingWithSeveralTypes) {
  const std::string t = replace_line(without_list(typed()), "density = 0.2476",
                                     "density = 0.2476\npacking = \"bed.h5\"");
  expect_all(load_error(t), {"particles.types", "one type with particles.packing"});
}

// The typed scene with law sets per type ([[contact.type_*]] entries) before [run].
std::string with_type_laws(const std::string& entries) {
  return replace_line(typed(), "[run]", entries + "[run]");
}
const std::string kHeavyPair =
    "[[contact.type_pair]]\ntypes = [\"light\", \"heavy\"]\nk_normal = 6000.0\n";

TEST_F(BadInput, TypeLawsSceneRuns) {  // the positive control of the cases below
  const std::string p =
      write("scene.toml", with_type_laws(kHeavyPair + "[[contact.type_wall]]\ntype = \"heavy\"\n"
                                                      "unload_ratio = 5.0\n"));
  const auto r = run_cli({"run", p, "--out", path("out")});
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST_F(BadInput, TypePairWithUnknownType) {
  const std::string text =
      with_type_laws("[[contact.type_pair]]\ntypes = [\"light\", \"hevy\"]\nk_normal = 6000.0\n");
  expect_all(load_error(text), {at(path("scene.toml"), text, "types = [\"light\", \"hevy\"]"),
                                "contact.type_pair[0].types", "hevy",
                                "an array of two type names (one of \"light\" \"heavy\")"});
  expect_all(run_bad(text).output, {"contact.type_pair[0].types"});
}

TEST_F(BadInput, TypePairNotTwoNames) {
  const std::string text =
      with_type_laws("[[contact.type_pair]]\ntypes = [\"light\"]\nk_normal = 6000.0\n");
  expect_all(load_error(text), {"contact.type_pair[0].types", "an array of two type names"});
  const std::string missing = with_type_laws("[[contact.type_pair]]\nk_normal = 6000.0\n");
  expect_all(load_error(missing),
             {"contact.type_pair[0].types is missing", "an array of two type names"});
}

// [a, b] and [b, a] are one pair: given twice is an error, not a silent override.
TEST_F(BadInput, TypePairGivenTwiceInEitherOrder) {
  const std::string text = with_type_laws(
      kHeavyPair + "[[contact.type_pair]]\ntypes = [\"heavy\", \"light\"]\nk_normal = 7000.0\n");
  expect_all(load_error(text),
             {at(path("scene.toml"), text, "types = [\"heavy\", \"light\"]"),
              "contact.type_pair[1].types", "heavy",
              "a type pair no other [[contact.type_pair]] entry gives (contact.type_pair[0] gives "
              "it; [a, b] and [b, a] are one pair)"});
}

TEST_F(BadInput, TypePairWithAnotherNormalLaw) {
  const std::string text =
      with_type_laws(kHeavyPair + "normal_law = \"linear_dashpot\"\nrestitution = 0.5\n");
  expect_all(load_error(text), {at(path("scene.toml"), text, "normal_law = \"linear_dashpot\""),
                                "contact.type_pair[0].normal_law", "linear_dashpot",
                                "the normal law of contact.particle_particle (\"walton_braun\")",
                                "one normal law for every contact of a scene"});
}

TEST_F(BadInput, TypePairBadLawValueOrUnknownKey) {
  const std::string text =
      with_type_laws("[[contact.type_pair]]\ntypes = [\"light\", \"heavy\"]\nk_normal = -6000.0\n");
  expect_all(load_error(text), {at(path("scene.toml"), text, "k_normal = -6000.0"),
                                "contact.type_pair[0].k_normal", "-6000", "a finite number > 0"});
  const std::string unknown = with_type_laws(kHeavyPair + "colour = 1\n");
  expect_all(load_error(unknown), {"unknown key 'contact.type_pair[0].colour'"});
}

TEST_F(BadInput, TypeWallWithUnknownTypeOrTwice) {
  const std::string text =
      with_type_laws("[[contact.type_wall]]\ntype = \"medium\"\nk_normal = 6000.0\n");
  expect_all(load_error(text),
             {at(path("scene.toml"), text, "type = \"medium\""), "contact.type_wall[0].type",
              "medium", "a type name (one of \"light\" \"heavy\")"});
  const std::string twice = with_type_laws(
      "[[contact.type_wall]]\ntype = \"heavy\"\nk_normal = 6000.0\n"
      "[[contact.type_wall]]\ntype = \"heavy\"\nk_normal = 7000.0\n");
  expect_all(load_error(twice),
             {"contact.type_wall[1].type", "heavy",
              "a type no other [[contact.type_wall]] entry gives (contact.type_wall[0] gives it)"});
}

TEST_F(BadInput, TypePunchWithoutAPunch) {
  const std::string text =
      with_type_laws("[[contact.type_punch]]\ntype = \"heavy\"\nk_normal = 6000.0\n");
  expect_all(load_error(text),
             {"contact.type_punch", "a [punch] for [[contact.type_punch]] to act on"});
}

}  // namespace
