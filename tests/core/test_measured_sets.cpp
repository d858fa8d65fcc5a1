// The measured snapshots bundled in resources/samples/measured (real trackers, third
// party; see the README there): held-out checks of the recommended fit. Each set is split
// into 5 folds over its nodes (fixed seed); the fit on four folds corrects the fifth's
// readings, which it never saw. The default must be no worse than no correction on every
// set (do no harm) and stay below the stated bounds, measured when they were set
// (docs/ACCURACY.md has the full table).
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "fieldcal/runtime/corrector.h"
#include "fieldcal/select/kfold.h"
#include "fieldcal/select/recommended_fit.h"
#include "fieldcal/io/snapshot.h"
#include "fieldcal/io/snapshot_problem.h"

using namespace fieldcal;

namespace {

struct HeldOutResult {
  double corrected = 0;    // mean |corrected - true| over the held-out readings
  double uncorrected = 0;  // mean |reading - true|
  int fellBack = 0;        // folds whose fit fell back to a simpler model
};

HeldOutResult heldOut(const std::string& name) {
  const Snapshot all = readSnapshotFile(std::string(FIELDCAL_SAMPLES_DIR) + "/measured/" + name + "/snapshot.csv");
  const Folds folds = makeFolds(all.nodes.size(), 5, 20261216);
  HeldOutResult r;
  for (const auto& fold : folds) {
    const std::set<std::size_t> out(fold.begin(), fold.end());
    Snapshot train = all;
    train.nodes.clear();
    for (std::size_t i = 0; i < all.nodes.size(); ++i)
      if (!out.count(i)) train.nodes.push_back(all.nodes[i]);
    const RecommendedFit fit = recommendFit(makeFitProblem(train), recommendedSpec());
    r.fellBack += fit.record.fellBack ? 1 : 0;
    const Corrector corrector(fit.fit.model);
    for (std::size_t i : fold) {
      const auto& n = all.nodes[i];
      r.corrected += (corrector.correct(n.measPos) - n.truePos).norm();
      r.uncorrected += (n.measPos - n.truePos).norm();
    }
  }
  r.corrected /= double(all.nodes.size());
  r.uncorrected /= double(all.nodes.size());
  return r;
}

}  // namespace

TEST(MeasuredSets, OfficeDeskIsImproved) {
  // Flock of Birds, 66 set points on a desk (planar): 3.92 cm uncorrected, 2.91 corrected
  // when this bound was set.
  const HeldOutResult r = heldOut("fob-desk-left");
  EXPECT_NEAR(r.uncorrected, 3.92, 0.01);
  EXPECT_LT(r.corrected, 3.2) << "uncorrected " << r.uncorrected;
  EXPECT_LE(r.corrected, r.uncorrected);
}

TEST(MeasuredSets, LowDistortionBoardIsNotMadeWorse) {
  // Anser EMT, 41 points on a board, millimetre-level errors: 0.200 cm uncorrected,
  // 0.125 corrected when this bound was set.
  const HeldOutResult r = heldOut("anser-duplo-standard");
  EXPECT_NEAR(r.uncorrected, 0.200, 0.001);
  EXPECT_LT(r.corrected, 0.15) << "uncorrected " << r.uncorrected;
  EXPECT_LE(r.corrected, r.uncorrected);
}

TEST(MeasuredSets, FreezerIsLeftAloneRatherThanMadeWorse) {
  // A sensor inside a freezer, 16 points: every interpolant does worse than no correction
  // on held-out points (paper 33.6 cm, r with a linear tail 23.8 vs 22.6 uncorrected), so
  // the default must fall back, and say so.
  const HeldOutResult r = heldOut("fob-freezer-right");
  EXPECT_LE(r.corrected, r.uncorrected * (1 + 1e-12));
  EXPECT_GE(r.fellBack, 4) << "folds that fell back";
  const RecommendedFit full = recommendFit(
      makeFitProblem(readSnapshotFile(std::string(FIELDCAL_SAMPLES_DIR) + "/measured/fob-freezer-right/snapshot.csv")),
      recommendedSpec());
  EXPECT_TRUE(full.record.fellBack);
  EXPECT_EQ(full.fit.model.form, ModelForm::None);
  ASSERT_FALSE(full.notes.empty());
  EXPECT_NE(full.notes.front().find("do no harm"), std::string::npos);
}
