// R^2 selection: Franke's formula, LOOCV minimisation against the scanned curve, and the
// paper's track objective.
#include <gtest/gtest.h>

#include "fieldcal/runtime/corrector.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/quality/evaluate.h"
#include "fieldcal/select/r2_select.h"
#include "synthetic.h"

using namespace fieldcal;

TEST(R2Select, FrankeFollowsItsFormula) {
  auto s = fieldcal::testing::latticeSnapshot();
  FitProblem p(s.measuredPoints(), s.truePoints());
  double R = 1.25 * p.boundingDiameter() / std::sqrt(double(p.size()));
  EXPECT_DOUBLE_EQ(frankeR2(p), R * R);
  R2Selection sel = selectR2(p, FitOptions{}, R2Method::Franke);
  EXPECT_DOUBLE_EQ(sel.r2, R * R);
}

TEST(R2Select, LoocvFindsTheMinimumOfItsObjective) {
  auto s = fieldcal::testing::latticeSnapshot(6, 6, 4, 0.5, 3);  // noisy: interior optimum
  FitProblem p(s.measuredPoints(), s.truePoints());
  FitOptions base;
  base.target = Target::Position;
  base.poly = PolyTail::None;
  R2Selection sel = selectR2(p, base, R2Method::Loocv);
  EXPECT_EQ(sel.objectiveName, "loocv_rms");
  ASSERT_FALSE(sel.curve.r2.empty());
  // No point of a fine independent scan does better than the selection (1e-6 relative).
  R2Curve fine = scanLoocv(p, base, 120);
  for (std::size_t k = 0; k < fine.r2.size(); ++k)
    EXPECT_GE(fine.objective[k], sel.objective * (1 - 1e-6)) << "r2=" << fine.r2[k];
  FitOptions o = base;
  o.r2 = sel.r2;
  EXPECT_NEAR(loocvObjective(p, o), sel.objective, 1e-12 * sel.objective);
  auto [lo, hi] = r2SearchRange(p);
  EXPECT_GE(sel.r2, lo);
  EXPECT_LE(sel.r2, hi);
}

TEST(R2Select, TracksObjectiveBeatsAPoorFixedChoice) {
  auto s = fieldcal::testing::latticeSnapshot(6, 6, 4, 0.3, 8);
  auto tracks = fieldcal::testing::straightTracks();
  FitProblem p(s.measuredPoints(), s.truePoints());
  FitOptions base;
  base.target = Target::Position;
  base.poly = PolyTail::None;
  R2Selection sel = selectR2(p, base, R2Method::Tracks, &tracks);
  EXPECT_EQ(sel.objectiveName, "track_max_deviation");
  FitOptions poor = base;
  poor.r2 = 1.0;
  EXPECT_LT(sel.objective, tracksObjective(p, poor, tracks));
  FitOptions chosen = base;
  chosen.r2 = sel.r2;
  Corrector c(p.fit(chosen).model);
  EXPECT_DOUBLE_EQ(evaluateTracks(&c, tracks).after.max, sel.objective);
  EXPECT_THROW(selectR2(p, base, R2Method::Tracks, nullptr), FitError);
}

TEST(R2Select, ParsesMethodNames) {
  EXPECT_EQ(parseR2Method("auto"), R2Method::Auto);
  EXPECT_EQ(parseR2Method("franke"), R2Method::Franke);
  EXPECT_FALSE(parseR2Method("100"));
  EXPECT_STREQ(r2MethodName(R2Method::Loocv), "loocv");
}
