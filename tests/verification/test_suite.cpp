// The analytic verification suite as GoogleTest: one test per registered case, asserting that
// every row of the case passes its stated tolerance (the runner's own pass rule), and that each
// case produced rows at all (an empty case verifies nothing).
#include <gtest/gtest.h>

#include <cctype>
#include <string>

#include "verification/case.hpp"

namespace vdem::verification {
namespace {

class VerificationCase : public ::testing::TestWithParam<const Case*> {};

TEST_P(VerificationCase, EveryRowPasses) {
  const Case& c = *GetParam();
  const std::vector<Row> rows = c.run();
  ASSERT_FALSE(rows.empty()) << c.name << " produced no rows";
  for (const Row& r : rows) {
    EXPECT_TRUE(r.pass()) << r.case_name << " | " << r.quantity << ": analytic " << r.analytic
                          << ", computed " << r.computed << ", error " << r.error << " > tol "
                          << r.tolerance << " (" << r.reason << ")";
    EXPECT_GT(r.tolerance, 0.0) << r.quantity << ": a zero tolerance cannot absorb rounding";
  }
}

std::vector<const Case*> all_cases() {
  std::vector<const Case*> out;
  for (const Case& c : registry()) out.push_back(&c);
  return out;
}

INSTANTIATE_TEST_SUITE_P(Registry, VerificationCase, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<const Case*>& info) {
                           std::string name = info.param->name;
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

TEST(VerificationRegistry, HasTheContactCases) {
  int contact = 0;
  for (const Case& c : registry()) contact += c.name.rfind("contact_", 0) == 0;
  EXPECT_GE(contact, 12);
}

}  // namespace
}  // namespace vdem::verification
