// Tests of operators/quality_acceptance.h: the acceptance rule
// (Q_new ≥ Q_old / q_r and Q_new ≥ q_a) on hand cases, and the relaxation
// schedule of q_r over the passes (starts at q_r0, decreases monotonically,
// ends at 1).
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/operators/quality_acceptance.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace {

using namespace Anisotropic_remeshing_3;

TEST(QualityAcceptance, DefaultsAcceptExactlyWhatDoesNotGetWorse) {
  const Quality_acceptance q;
  EXPECT_EQ(q.relative, 1.0);
  EXPECT_EQ(q.absolute, 0.0);
  EXPECT_TRUE(q.accepts(0.5, 0.5));  // equal: accepted
  EXPECT_TRUE(q.accepts(0.5, 0.6));
  EXPECT_FALSE(q.accepts(0.5, 0.4999));
  EXPECT_TRUE(q.accepts(0.0, 0.0));
  EXPECT_FALSE(q.accepts(0.1, -0.1));  // an inverted result
}

// Hand cases: accepted iff Q_new ≥ Q_old / q_r and Q_new ≥ q_a.
TEST(QualityAcceptance, AcceptsIffBothBoundsHold) {
  struct Case {
    double q_r, q_a, q_old, q_new;
    bool accepted;
  };
  const std::vector<Case> cases = {
      // relative bound only (q_a = 0)
      {2.0, 0.0, 0.8, 0.40, true},   // exactly Q_old / q_r
      {2.0, 0.0, 0.8, 0.39, false},  // just below
      {2.0, 0.0, 0.8, 0.90, true},   // better
      {10.0, 0.0, 0.5, 0.05, true},  // strong relaxation
      {10.0, 0.0, 0.5, 0.049, false},
      {1.0, 0.0, 0.3, 0.2999, false},  // no relaxation: no loss allowed
      // absolute bound decides
      {2.0, 0.3, 0.8, 0.45, true},   // both hold
      {2.0, 0.5, 0.8, 0.45, false},  // relative holds (≥ 0.4), absolute not
      {1.0, 0.2, 0.1, 0.15, false},  // better than before but below q_a
      {1.0, 0.2, 0.1, 0.20, true},   // exactly q_a
      // both fail
      {1.5, 0.6, 0.9, 0.3, false},
      // a cavity that was inverted may be replaced by anything not inverted above q_a
      {1.0, 0.0, -0.2, 0.01, true},
  };
  for (const Case& c : cases) {
    Quality_acceptance q;
    q.relative = c.q_r;
    q.absolute = c.q_a;
    EXPECT_EQ(q.accepts(c.q_old, c.q_new), c.accepted)
        << "q_r " << c.q_r << " q_a " << c.q_a << " Q_old " << c.q_old << " Q_new " << c.q_new;
    // Same answer as the rule written out.
    EXPECT_EQ(q.accepts(c.q_old, c.q_new), c.q_new >= c.q_old / c.q_r && c.q_new >= c.q_a);
  }
}

// Larger q_r never refuses what a smaller one accepts; larger q_a never accepts what a smaller one refuses.
TEST(QualityAcceptance, IsMonotoneInItsTolerances) {
  for (double q_old = 0.05; q_old < 1.0; q_old += 0.1)
    for (double q_new = 0.0; q_new < 1.0; q_new += 0.07)
      for (double q_r : {1.0, 1.2, 2.0, 5.0})
        for (double q_a : {0.0, 0.1, 0.3}) {
          Quality_acceptance base{q_r, q_a}, looser{2.0 * q_r, q_a}, stricter{q_r, q_a + 0.2};
          if (base.accepts(q_old, q_new)) {
            EXPECT_TRUE(looser.accepts(q_old, q_new));
          } else {
            EXPECT_FALSE(stricter.accepts(q_old, q_new));
          }
        }
}

// The schedule: pass 0 gets q_r0, every pass at most the one before, the
// last pass (and any later) 1; geometric in between.
TEST(QualityAcceptance, RelaxationScheduleStartsAtQr0AndDecreasesToOne) {
  for (double q_r0 : {1.0, 1.5, 4.0, 10.0, 100.0})
    for (int passes : {2, 3, 5, 8, 20}) {
      SCOPED_TRACE("q_r0 " + std::to_string(q_r0) + ", passes " + std::to_string(passes));
      EXPECT_DOUBLE_EQ(Quality_acceptance::relaxation_schedule(q_r0, 0, passes), q_r0);
      double previous = std::numeric_limits<double>::infinity();
      for (int k = 0; k < passes; ++k) {
        const double q = Quality_acceptance::relaxation_schedule(q_r0, k, passes);
        EXPECT_GE(q, 1.0);
        EXPECT_LE(q, q_r0);
        EXPECT_LE(q, previous);
        if (q_r0 > 1.0 && k > 0) {
          EXPECT_LT(q, previous) << "strictly decreasing while above 1";
        }
        previous = q;
      }
      EXPECT_EQ(Quality_acceptance::relaxation_schedule(q_r0, passes - 1, passes), 1.0);
      EXPECT_EQ(Quality_acceptance::relaxation_schedule(q_r0, passes + 3, passes), 1.0);
      // Geometric: constant ratio between consecutive passes before the last.
      if (passes >= 3 && q_r0 > 1.0) {
        const double r0 = Quality_acceptance::relaxation_schedule(q_r0, 1, passes) / q_r0;
        for (int k = 1; k + 1 < passes; ++k)
          EXPECT_NEAR(Quality_acceptance::relaxation_schedule(q_r0, k + 1, passes) /
                          Quality_acceptance::relaxation_schedule(q_r0, k, passes),
                      r0, 1e-12);
      }
    }
  EXPECT_EQ(Quality_acceptance::relaxation_schedule(10.0, 0, 1), 1.0);  // a single pass: no relaxation
  EXPECT_EQ(Quality_acceptance::relaxation_schedule(10.0, 0, 0), 1.0);
}

TEST(QualityAcceptance, RelaxationBelowOneIsAnError) {
  EXPECT_THROW(Quality_acceptance::relaxation_schedule(0.9, 0, 5), Error);
  EXPECT_THROW(Quality_acceptance::relaxation_schedule(-1.0, 2, 5), Error);
  EXPECT_NO_THROW(Quality_acceptance::relaxation_schedule(1.0, 0, 5));
}

}  // namespace
