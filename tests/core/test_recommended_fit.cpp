// The recommended fit and its model specification: which parts are chosen and by what,
// what a request keeps, planar nodes, and the specification's round trip through the
// calibration file (and what the loader refuses).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <limits>

#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/fieldcal.h"
#include "fieldcal/quality/reading_quality.h"
#include "fieldcal/select/r2_select.h"
#include "fieldcal/select/recommended_fit.h"
#include "synthetic.h"

using namespace fieldcal;
using nlohmann::json;

namespace {

FitProblem latticeProblem(int nx = 5, int ny = 5, int nz = 4, double noise = 0.4, unsigned seed = 3) {
  auto s = fieldcal::testing::latticeSnapshot(nx, ny, nz, noise, seed);
  return FitProblem(s.measuredPoints(), s.truePoints());
}

// A board: true and measured points exactly in the plane z = 10, warped within it.
FitProblem boardProblem() {
  std::vector<Eigen::Vector3d> P, Q;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 6; ++j) {
      const Eigen::Vector3d q(20.0 * i, 20.0 * j, 10.0);
      Q.push_back(q);
      P.push_back(q + Eigen::Vector3d(3 * std::sin(q.y() / 40), 2 * std::cos(q.x() / 50), 0));
    }
  return FitProblem(P, Q);
}

Calibration roundTrip(const RecommendedFit& fit) {
  const Calibration cal = makeCalibration(fit, Unit::Centimetre, makeProvenance("dir/snap.csv", "abc"));
  return parseCalibration(calibrationToJson(cal), "cal.json");
}

}  // namespace

TEST(RecommendedFit, TheDefaultChoosesEveryPartAndSaysHow) {
  const FitProblem problem = latticeProblem();
  const RecommendedFit r = recommendFit(problem, recommendedSpec());
  ASSERT_TRUE(r.selection);
  const ModelSpec& s = r.spec;
  EXPECT_EQ(s.form.origin, PartOrigin::Chosen);
  EXPECT_EQ(s.form.criterion, "kfold_mean_error");
  EXPECT_EQ(s.kernel.origin, PartOrigin::Chosen);
  EXPECT_EQ(s.target.criterion, "kfold_mean_error");
  EXPECT_EQ(s.tail.criterion, "kfold_mean_error");
  if (s.kernel.value.usesR2()) {
    EXPECT_EQ(s.r2.criterion, "loocv_mean_error");
  } else {
    EXPECT_EQ(s.r2.origin, PartOrigin::Default);
    EXPECT_EQ(s.r2.value, 0.0);
  }
  EXPECT_EQ(s.folds, kDefaultFoldCount);
  EXPECT_EQ(s.foldSeed, kDefaultFoldSeed);
  // The fit is the chosen candidate's, fitted to all nodes.
  const ModelCandidate& c = r.selection->chosenCandidate();
  EXPECT_EQ(modelName(s), c.name);
  EXPECT_EQ(r.fit.model.r2, c.options.kernel.usesR2() ? c.options.r2 : 0.0);
  EXPECT_EQ(r.fit.model.smoothing, c.options.smoothing);
  EXPECT_EQ(r.record.method, "auto");
  EXPECT_EQ(r.record.chosen, long(r.selection->chosen));
  EXPECT_EQ(r.record.candidates.size(), r.selection->candidates.size());
}

TEST(RecommendedFit, UserPartsAreKeptAndChosenPartsSurviveAFixedRSquared) {
  const FitProblem problem = latticeProblem();
  ModelSpec request;
  request.kernel.fix(Kernel::hmq());
  const RecommendedFit first = recommendFit(problem, request);
  EXPECT_EQ(first.spec.kernel.origin, PartOrigin::User);
  EXPECT_EQ(first.spec.kernel.value, Kernel::hmq());
  EXPECT_EQ(first.spec.r2.criterion, "loocv_mean_error");
  // The desktop app's slider: R^2 by hand on top of that choice.
  ModelSpec slider = first.spec;
  slider.r2.fix(777.0);
  slider.method = R2Method::Fixed;
  const RecommendedFit second = recommendFit(problem, slider);
  EXPECT_FALSE(second.selection);
  EXPECT_EQ(second.fit.model.r2, 777.0);
  EXPECT_EQ(second.spec.r2.origin, PartOrigin::User);
  EXPECT_EQ(second.spec.target, first.spec.target);  // still "chosen by kfold_mean_error"
  EXPECT_EQ(second.spec.tail, first.spec.tail);
  EXPECT_EQ(second.record.method, "fixed");
  EXPECT_TRUE(std::isfinite(second.record.loocvRms));
  RecommendOptions preview;
  preview.computeLoocv = false;
  EXPECT_TRUE(std::isnan(recommendFit(problem, slider, preview).record.loocvRms));
  // A fixed R^2 needs a value.
  ModelSpec bad;
  bad.method = R2Method::Fixed;
  EXPECT_THROW(recommendFit(problem, bad), FitError);
  ModelSpec tracks;
  tracks.method = R2Method::Tracks;
  EXPECT_THROW(recommendFit(problem, tracks), FitError);
  // Bad numbers are refused even where a simple model would have won.
  ModelSpec negative;
  negative.smoothing.fix(-1.0);
  EXPECT_THROW(recommendFit(problem, negative), FitError);
  ModelSpec nanR2;
  nanR2.r2.fix(std::numeric_limits<double>::quiet_NaN());
  EXPECT_THROW(recommendFit(problem, nanR2), FitError);
}

TEST(RecommendedFit, RSquaredMethodsKeepTheDefaultsOfTheOtherParts) {
  const FitProblem problem = latticeProblem();
  ModelSpec franke;
  franke.method = R2Method::Franke;
  const RecommendedFit r = recommendFit(problem, franke);
  EXPECT_EQ(r.spec.kernel.origin, PartOrigin::Default);
  EXPECT_EQ(r.spec.kernel.value, Kernel::hmq());
  EXPECT_EQ(r.spec.r2.criterion, "franke");
  EXPECT_DOUBLE_EQ(r.fit.model.r2, frankeR2(problem));
  ModelSpec loocv;
  loocv.method = R2Method::Loocv;
  EXPECT_EQ(recommendFit(problem, loocv).spec.r2.criterion, "loocv_rms");
}

TEST(RecommendedFit, AFixedSimpleFormIsFittedAsItIs) {
  const FitProblem problem = latticeProblem();
  for (ModelForm f : {ModelForm::None, ModelForm::Rigid, ModelForm::Affine}) {
    ModelSpec request;
    request.form.fix(f);
    const RecommendedFit r = recommendFit(problem, request);
    EXPECT_EQ(r.fit.model.form, f);
    EXPECT_EQ(r.spec.form.origin, PartOrigin::User);
    EXPECT_TRUE(std::isnan(r.fit.diagnostics.rcond));  // no system was solved
    const Calibration back = roundTrip(r);
    EXPECT_EQ(back.model.form, f);
    EXPECT_EQ(back.spec, r.spec);
  }
}

TEST(RecommendedFit, PlanarNodesGetTheTailInThePlaneAndSaySo) {
  const FitProblem problem = boardProblem();
  ASSERT_TRUE(problem.planar());
  ASSERT_TRUE(problem.measuredCoplanar());
  // A linear tail across the plane is not determined: never offered, refused when asked.
  for (const auto& f : candidateFamilies(problem, ModelSpec{}))
    EXPECT_FALSE(f.form == ModelForm::Interpolant && f.base.poly == PolyTail::Linear && !f.base.tailInPlane)
        << familyName(f);
  ModelSpec across;
  across.tail.fix(PolyTail::Linear);
  across.r2.fix(400.0);
  across.method = R2Method::Fixed;
  try {
    recommendFit(problem, across);
    ADD_FAILURE() << "a linear tail across coplanar nodes was fitted";
  } catch (const FitError& e) {
    EXPECT_NE(std::string(e.what()).find("plane"), std::string::npos) << e.what();
  }
  // Without a selection (R^2 by LOOCV, the other parts default) the tail goes in the plane.
  ModelSpec loocv;
  loocv.method = R2Method::Loocv;
  const RecommendedFit r = recommendFit(problem, loocv);
  EXPECT_TRUE(r.spec.tailInPlane);
  EXPECT_NEAR(std::abs(r.spec.planeNormal.z()), 1.0, 1e-12);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.back().find("one plane"), std::string::npos);
  // The tail has no term along the normal.
  const Eigen::Vector3d along = r.fit.model.polyCoefficients.bottomRows<3>().transpose() * r.spec.planeNormal;
  EXPECT_LT(along.norm(), 1e-12);
  // The default fits too, and a reading off the board is flagged as outside the hull.
  const RecommendedFit d = recommendFit(problem, recommendedSpec());
  const Corrector corrector(d.fit.model);
  const TrustEstimator trust(corrector);
  const double above[3] = {60, 50, 15}, on[3] = {60, 50, 10}, beside[3] = {160, 50, 10};
  EXPECT_NEAR(trust.assess(above).outsideDistance, 5.0, 1e-9);
  EXPECT_EQ(trust.assess(on).outsideDistance, 0.0);
  EXPECT_NEAR(trust.assess(beside).outsideDistance, 160 - (120 + 3 * std::sin(50.0 / 40)), 3.5);
  EXPECT_EQ(roundTrip(d).spec, d.spec);
}

TEST(ModelSpecJson, RoundTripsEveryPart) {
  ModelSpec s;
  s.form.choose(ModelForm::Interpolant, "kfold_mean_error");
  s.kernel.fix(Kernel{KernelFamily::Multiquadric, 0.25});
  s.target.choose(Target::Position, "kfold_mean_error");
  s.tail.fix(PolyTail::Linear);
  s.tailInPlane = true;
  s.planeNormal = Eigen::Vector3d(0.1, 0.2, 0.9746794344808963);
  s.r2.choose(1234.5678901234567, "loocv_mean_error");
  s.smoothing.fix(0.1);
  s.method = R2Method::Auto;
  s.rule = SelectionRule::OneStandardError;
  s.folds = 7;
  s.foldSeed = 18446744073709551615ull;
  EXPECT_EQ(parseModelSpec(modelSpecToJson(s), "x"), s);
  EXPECT_EQ(parseModelSpec(modelSpecToJson(recommendedSpec()), "x"), recommendedSpec());
}

TEST(ModelSpecJson, RefusesBadFieldsByName) {
  const json good = json::parse(modelSpecToJson(recommendedSpec()));
  auto refuses = [&](const std::function<void(json&)>& edit, const std::string& field) {
    json j = good;
    edit(j);
    try {
      parseModelSpec(j.dump(), "spec.json");
      ADD_FAILURE() << "accepted a bad " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  refuses([](json& j) { j["kernel"]["value"] = "gauss"; }, "model_spec.kernel");
  refuses([](json& j) { j["kernel"]["mu"] = 0.3; }, "model_spec.kernel");
  refuses([](json& j) { j["form"]["origin"] = "someone"; }, "model_spec.form.origin");
  refuses([](json& j) { j["r2"]["value"] = -1; }, "model_spec.r2.value");
  refuses([](json& j) { j["smoothing"].erase("value"); }, "model_spec.smoothing.value");
  refuses([](json& j) { j["folds"] = -3; }, "model_spec.folds");
  refuses([](json& j) { j["fold_seed"] = 1.5; }, "model_spec.fold_seed");
  refuses([](json& j) { j["tail"]["plane_normal"] = json::array({1, 2}); }, "model_spec.tail.plane_normal");
  refuses([](json& j) { j["method"] = "magic"; }, "model_spec.method");
  refuses([](json& j) { j = json::array(); }, "model_spec");
}

TEST(CalibrationSpec, LoadingGivesTheSameSpecificationBack) {
  const FitProblem problem = latticeProblem();
  const RecommendedFit r = recommendFit(problem, recommendedSpec());
  const Calibration back = roundTrip(r);
  EXPECT_EQ(back.spec, r.spec);
  EXPECT_EQ(back.selection.candidates.size(), r.record.candidates.size());
  EXPECT_EQ(back.selection.chosen, r.record.chosen);
  EXPECT_EQ(back.selection.folds, r.record.folds);
  EXPECT_EQ(back.selection.candidates[0].heldOutMean, r.record.candidates[0].heldOutMean);
}

TEST(CalibrationSpec, RefusesFilesEditedToPassForASimplerModel) {
  const FitProblem problem = latticeProblem();
  auto file = [&](ModelForm f) {
    ModelSpec request;
    request.form.fix(f);
    return json::parse(calibrationToJson(
        makeCalibration(recommendFit(problem, request), Unit::Centimetre, makeProvenance("s.csv", "x"))));
  };
  auto refused = [](const json& j, const std::string& why) {
    try {
      parseCalibration(j.dump(), "cal.json");
      ADD_FAILURE() << "loaded a file with " << why;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  json none = file(ModelForm::None);
  none["coefficients"][3] = json::array({1e-3, 0, 0});
  refused(none, "zero kernel coefficients");
  json rigid = file(ModelForm::Rigid);
  rigid["polynomial"]["coefficients"][1][0] = 0.5;  // a scale, not a rotation
  refused(rigid, "not a rotation");
  json spec = file(ModelForm::Affine);
  spec["model_spec"]["form"]["value"] = "rigid";
  refused(spec, "does not describe the model");
  json form = file(ModelForm::Affine);
  form["model_form"] = "magic";
  refused(form, "model_form");
}

TEST(Provenance, FileNameOnlyAndSourceDateEpoch) {
  ::setenv("SOURCE_DATE_EPOCH", "86410", 1);
  const Provenance p = makeProvenance("/some/dir/snapshot.csv", "ab12");
  ::unsetenv("SOURCE_DATE_EPOCH");
  EXPECT_EQ(p.sourceFile, "snapshot.csv");
  EXPECT_EQ(p.sourceSha256, "ab12");
  EXPECT_EQ(p.created, "1970-01-02T00:00:10Z");
  EXPECT_EQ(p.toolVersion.rfind("fieldcal ", 0), 0u);
  EXPECT_EQ(p.toolVersion, toolVersionString());
}

TEST(CalibrationSpec, TheCApiLoadsASimpleModelAndPassesReadingsThrough) {
  const FitProblem problem = latticeProblem();
  ModelSpec request;
  request.form.fix(ModelForm::None);
  const std::string path = ::testing::TempDir() + "/none_cal.json";
  writeCalibrationFile(makeCalibration(recommendFit(problem, request), Unit::Centimetre, makeProvenance("s.csv", "x")),
                       path);
  char err[256] = {0};
  fieldcal_corrector* c = fieldcal_open(path.c_str(), err, sizeof err);
  ASSERT_NE(c, nullptr) << err;
  const double in[3] = {100.5, 50.25, 80.125};
  double out[3];
  ASSERT_EQ(fieldcal_correct(c, in, out), 0);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(out[k], in[k]);
  double outside = -1, det = 0;
  int fold = -1;
  const double far[3] = {1000, 50, 80};
  ASSERT_EQ(fieldcal_quality(c, far, &outside, &det, &fold), 0);
  EXPECT_GT(outside, 700);  // the hull of the snapshot still says it is an extrapolation
  fieldcal_close(c);
}
