// The slider's free parameter (select/free_parameter.h): which one a kernel has, its
// scale and range, and the objective curves over lambda, against brute-force refits.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "brute_force.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/io/snapshot.h"
#include "fieldcal/io/snapshot_problem.h"
#include "fieldcal/select/free_parameter.h"
#include "synthetic.h"

using namespace fieldcal;
using fieldcal::testing::latticeSnapshot;

TEST(FreeParameter, MultiquadricsHaveR2AndSplinesLambda) {
  EXPECT_EQ(freeParameterOf(Kernel::hmq()), FreeParameter::R2);
  EXPECT_EQ(freeParameterOf(Kernel::rmq()), FreeParameter::R2);
  EXPECT_EQ(freeParameterOf(Kernel::polyharmonic(1)), FreeParameter::Smoothing);
  EXPECT_EQ(freeParameterOf(Kernel::polyharmonic(3)), FreeParameter::Smoothing);
  FitOptions o;
  o.r2 = 7.0;
  o.smoothing = 3.0;
  EXPECT_EQ(parameterValue(withParameter(o, FreeParameter::Smoothing, 5.0), FreeParameter::Smoothing), 5.0);
  EXPECT_EQ(withParameter(o, FreeParameter::Smoothing, 5.0).r2, 7.0);
  EXPECT_EQ(withParameter(o, FreeParameter::R2, 9.0).smoothing, 3.0);
}

TEST(FreeParameter, ScalesFollowTheNodeSpacing) {
  Snapshot s = latticeSnapshot(4, 4, 3, 0.5, 11);
  FitProblem p(s.measuredPoints(), s.truePoints());
  const double h = p.meanNearestNeighbour();
  EXPECT_NEAR(parameterScale(p, Kernel::hmq(), FreeParameter::R2), h * h, 1e-12 * h * h);
  EXPECT_NEAR(parameterScale(p, Kernel::polyharmonic(3), FreeParameter::Smoothing), h * h * h, 1e-12 * h * h * h);
  EXPECT_NEAR(parameterScale(p, Kernel::polyharmonic(1), FreeParameter::Smoothing), h, 1e-12 * h);
  const auto r = parameterRange(p, Kernel::polyharmonic(3), FreeParameter::Smoothing);
  EXPECT_NEAR(r.first, 1e-3 * h * h * h, 1e-9 * h * h * h);
  EXPECT_NEAR(r.second, 1e2 * h * h * h, 1e-9 * h * h * h);
  EXPECT_EQ(parameterRange(p, Kernel::hmq(), FreeParameter::R2), r2SearchRange(p));
}

TEST(FreeParameter, LambdaCurveEqualsBruteForceLeaveOneOut) {
  // Ground truth: N refits without one node each, at every scanned lambda (r^3, linear
  // tail, position target). Tolerance 1e-7 relative, as for Rippa's formula in test_fit.
  Snapshot s = latticeSnapshot(4, 4, 3, 0.5, 11);
  auto P = s.measuredPoints();
  auto Q = s.truePoints();
  FitProblem p(P, Q);
  FitOptions base;
  base.kernel = Kernel::polyharmonic(3);
  base.target = Target::Position;
  base.poly = PolyTail::Linear;
  const R2Curve c = scanLoocv(p, base, FreeParameter::Smoothing, 5);
  ASSERT_EQ(c.r2.size(), 5u);
  for (std::size_t i = 0; i < c.r2.size(); ++i) {
    FitOptions o = base;
    o.smoothing = c.r2[i];
    double sum = 0.0;
    for (std::size_t k = 0; k < P.size(); ++k) sum += fieldcal::testing::bruteForceLooError(P, Q, k, o).squaredNorm();
    const double brute = std::sqrt(sum / double(P.size()));
    EXPECT_NEAR(c.objective[i], brute, 1e-7 * brute) << "lambda " << c.r2[i];
  }
  // The curve is not flat: lambda moves the fit (the "two flat lines").
  EXPECT_GT(c.objective.back(), 1.01 * c.objective.front());
}

TEST(FreeParameter, UsableRangeSkipsFailedEnds) {
  const double inf = std::numeric_limits<double>::infinity();
  R2Curve c{{1, 2, 3, 4, 5}, {inf, 1.0, 0.5, 0.7, inf}};
  auto r = usableRange(c);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->first, 2.0);
  EXPECT_EQ(r->second, 4.0);
  EXPECT_FALSE(usableRange(R2Curve{{1, 2}, {inf, inf}}));
}

TEST(FreeParameter, UsableRangeIsWhereTheFitSucceeds) {
  // The bundled AC sample: at HMQ's largest R^2 ((10 h)^2 = 1.3e5 cm^2) Rippa's closed form
  // still gives a leave-one-out figure, but the fit itself is refused (node residual
  // 3.9e-4). The curve marks it failed, and every value of usableRange fits.
  const Snapshot s = readSnapshotFile(std::string(FIELDCAL_SAMPLES_DIR) + "/ac/snapshot.csv");
  const FitProblem p = makeFitProblem(s);
  FitOptions base;  // hmq, displacement, linear tail
  const R2Curve c = scanLoocv(p, base, FreeParameter::R2, 25);
  EXPECT_FALSE(std::isfinite(c.objective.back()));
  EXPECT_THROW(p.fit(withParameter(base, FreeParameter::R2, c.r2.back())), FitError);
  const auto usable = usableRange(c);
  ASSERT_TRUE(usable);
  EXPECT_LT(usable->second, c.r2.back());
  EXPECT_NO_THROW(p.fit(withParameter(base, FreeParameter::R2, usable->first)));
  EXPECT_NO_THROW(p.fit(withParameter(base, FreeParameter::R2, usable->second)));
}
