// The paper's line metric and the repeatability statistics, against hand-computed values.
#include <gtest/gtest.h>

#include "fieldcal/model/fit.h"
#include "fieldcal/quality/compare.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/quality/evaluate.h"
#include "synthetic.h"

using namespace fieldcal;

TEST(Evaluate, LineDeviationUsesTheTwoFixedCoordinates) {
  TrackSample s;
  s.truth = {std::nan(""), 10, 20};
  EXPECT_DOUBLE_EQ(lineDeviation({1000, 13, 24}, s, 0), 5.0);  // x is free
  TrackSet set;
  Track t;
  t.name = "a";
  t.axis = 0;
  for (double dy : {3.0, 0.0, -6.0}) {
    TrackSample ts;
    ts.truth = {0, 10, 20};
    ts.meas = {1, 10 + dy, 20};
    t.samples.push_back(ts);
  }
  set.tracks.push_back(t);
  TrackEvaluation ev = evaluateTracks(nullptr, set);
  EXPECT_DOUBLE_EQ(ev.before.max, 6.0);
  EXPECT_DOUBLE_EQ(ev.before.rms, std::sqrt((9.0 + 0 + 36) / 3));
  EXPECT_DOUBLE_EQ(ev.after.max, 6.0);
  EXPECT_EQ(ev.lines.size(), 1u);
}

TEST(Evaluate, CorrectionOfAKnownWarpShrinksTheDeviation) {
  auto s = fieldcal::testing::latticeSnapshot();
  auto tracks = fieldcal::testing::straightTracks();
  Corrector c(FitProblem(s.measuredPoints(), s.truePoints()).fit(FitOptions{}).model);
  TrackEvaluation ev = evaluateTracks(&c, tracks);
  EXPECT_GT(ev.before.max, 10.0);
  EXPECT_LT(ev.after.max, ev.before.max / 20);
}

TEST(Compare, StatisticsAndHistogram) {
  DistanceStats st = summarizeDistances({4, 1, 3, 2, 5});
  EXPECT_DOUBLE_EQ(st.mean, 3);
  EXPECT_DOUBLE_EQ(st.median, 3);
  EXPECT_DOUBLE_EQ(st.max, 5);
  EXPECT_DOUBLE_EQ(st.p95, 4.8);  // linear interpolation between ranks
  Histogram h = makeHistogram({0.1, 0.2, 0.95, 1.9}, 4);
  EXPECT_DOUBLE_EQ(h.binWidth, 0.5);
  std::size_t total = 0;
  for (auto c : h.counts) total += c;
  EXPECT_EQ(total, 4u);
  EXPECT_EQ(h.edges.size(), h.counts.size() + 1);
}

TEST(Compare, MatchesByIjkOrByTruePositionAndConvertsUnits) {
  Snapshot a = fieldcal::testing::latticeSnapshot(3, 3, 2);
  Snapshot b = a;
  for (auto& n : b.nodes) n.measPos += Eigen::Vector3d(0, 0, 2.0);
  std::reverse(b.nodes.begin(), b.nodes.end());
  auto cmp = compareSnapshots(a, b);
  EXPECT_EQ(cmp.matchedBy, "ijk");
  EXPECT_EQ(cmp.pairs.size(), a.nodes.size());
  EXPECT_NEAR(cmp.stats.max, 2.0, 1e-12);
  EXPECT_NEAR(cmp.stats.median, 2.0, 1e-12);
  // Without indices, and with B in millimetres.
  for (auto& n : b.nodes) {
    n.ijk.reset();
    n.measPos *= 10;
    n.truePos *= 10;
  }
  b.unit = Unit::Millimetre;
  auto cmp2 = compareSnapshots(a, b);
  EXPECT_EQ(cmp2.matchedBy, "true position");
  EXPECT_EQ(cmp2.pairs.size(), a.nodes.size());
  EXPECT_NEAR(cmp2.stats.mean, 2.0, 1e-9);
  // Nothing in common.
  for (auto& n : b.nodes) n.truePos += Eigen::Vector3d(5000, 0, 0);
  EXPECT_THROW(compareSnapshots(a, b), InputError);
}
