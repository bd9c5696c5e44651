// The Coulomb-capped tangential spring alone, and the shared return mapping.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <limits>

#include "contact/tangential_coulomb.hpp"
#include "random_contact.hpp"

namespace vdem {
namespace {

using testing::uniform;
using Law = CoulombSpring;

TEST(CoulombSpring, StickThenSlipAtTheCap) {
  const Law::Params p{200, 0.5};
  Law::State s;
  // v_t = +0.1 for dt = 0.01: each step adds -K v_t dt = -0.2 to f_s; cap 0.5 * 2 = 1.
  for (int k = 1; k <= 4; ++k) {
    const auto r = Law::evaluate(p, s, 0.1, 2.0, 0.01);
    EXPECT_NEAR(r.force, -0.2 * k, 1e-15);
    EXPECT_EQ(r.dissipated, 0.0);
    s = r.next;
  }
  auto r = Law::evaluate(p, s, 0.1, 2.0, 0.01);  // trial -1.0: exactly at the cap
  EXPECT_NEAR(r.force, -1.0, 1e-15);
  s = r.next;
  r = Law::evaluate(p, s, 0.1, 2.0, 0.01);  // trial -1.2: slip of 0.2/K at force 1
  EXPECT_NEAR(r.force, -1.0, 1e-15);
  EXPECT_NEAR(r.dissipated, 1.0 * 0.2 / 200, 1e-17);  // cap x slip distance
  EXPECT_NEAR(Law::stored_energy(p, r.next), 1.0 / 400, 1e-17);
  // The normal force drops to zero within one more step of the same motion: the cap falls from 1
  // to 0 while the displacement adds 0.2. Along that path the loss is the stored 1/(2K) plus the
  // work 0.2 x (mean force 1/2) / K of the last increment: 0.6/K in all.
  r = Law::evaluate(p, r.next, 0.1, 0.0, 0.01);
  EXPECT_EQ(r.force, 0.0);
  EXPECT_NEAR(r.dissipated, 1.0 / 400 + 0.5 * 0.2 / 200, 1e-16);
}

TEST(CappedIncrement, ExactInBothAnalyticLimits) {
  // Sliding at a constant cap 2 by 0.5 (force units): dissipation x k = 2 * 0.5.
  auto c = capped_increment(2.0, 0.5, 2.0);
  EXPECT_EQ(c.value, 2.0);
  EXPECT_DOUBLE_EQ(c.dissipated_k, 1.0);
  // A cap shrinking from 2 to 1.5 at fixed displacement: the stored loss (4 - 2.25)/2.
  c = capped_increment(-2.0, 0.0, 1.5);
  EXPECT_EQ(c.value, -1.5);
  EXPECT_DOUBLE_EQ(c.dissipated_k, 0.875);
  // Inside the cap: no loss.
  c = capped_increment(0.3, -0.4, 1.0);
  EXPECT_DOUBLE_EQ(c.value, -0.1);
  EXPECT_EQ(c.dissipated_k, 0.0);
}

RC_GTEST_PROP(CappedIncrementProperty, NeverNegativeAndTheSpecReturnMapping, ()) {
  const double c_old = uniform(0, 2), c = uniform(0, 2);
  const double a = uniform(-c_old, c_old), inc = uniform(-5, 5);
  const auto r = capped_increment(a, inc, c);
  RC_ASSERT(r.value == std::clamp(a + inc, -c, c));  // SPEC: increment, then clamp
  RC_ASSERT(r.dissipated_k >= 0);
}

// At a constant cap, brute force: walk the increment in 10^4 sub-steps (elastic, then sliding at
// the cap) and sum cap x slip. Exact for the kernel; the sub-steps resolve the slip onset to
// |inc|/10^4, so the bound is cap |inc| / 10^4. The walk itself rounds 10^4 times: each sum errs
// by at most half an ulp of its result (|f| <= c + |inc|), so the final value may differ from the
// kernel's by n eps (c + |inc|) / 2 (a seed gave 1.05e-12 against an earlier fixed 1e-12).
RC_GTEST_PROP(CappedIncrementProperty, ConstantCapDissipationIsCapTimesSlip, ()) {
  const double c = uniform(0, 2), a = uniform(-c, c), inc = uniform(-5, 5);
  const auto r = capped_increment(a, inc, c);
  const int n = 10000;
  double f = a, lost = 0;
  for (int k = 0; k < n; ++k) {
    const double trial = f + inc / n;
    const double next = std::clamp(trial, -c, c);
    lost += c * std::abs(trial - next);
    f = next;
  }
  const double walk_rounding = n * std::numeric_limits<double>::epsilon() * (c + std::abs(inc));
  RC_ASSERT(std::abs(f - r.value) <= 0.5 * walk_rounding);
  RC_ASSERT(std::abs(r.dissipated_k - lost) <= c * std::abs(inc) / n + 1e-12);
}

// A cap shrinking at fixed displacement releases exactly the stored-energy difference.
RC_GTEST_PROP(CappedIncrementProperty, ShrinkingCapDissipatesTheReleasedEnergy, ()) {
  const double c_old = uniform(0, 2), c = uniform(0, c_old);
  const double a = *rc::gen::arbitrary<bool>() ? c_old : -c_old;
  const auto r = capped_increment(a, 0.0, c);
  RC_ASSERT(std::abs(r.dissipated_k - 0.5 * (c_old * c_old - c * c)) <= 1e-15 * (1 + c_old));
}

}  // namespace
}  // namespace vdem
