// The calibration loader's list of known keys against what the writer writes: every key of
// real calibrations of every kind is known (read) or listed as unread, so neither list drifts.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <set>
#include <string>

#include "fieldcal/base/rotation.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/io/snapshot_problem.h"
#include "fieldcal/model/local_fit.h"
#include "fieldcal/model/model_options.h"
#include "fieldcal/select/local_recommended.h"
#include "fieldcal/select/recommended_fit.h"
#include "io/calibration_reader.h"
#include "synthetic.h"

using namespace fieldcal;
using fieldcal::testing::latticeSnapshot;
using nlohmann::json;

namespace {

Snapshot withOrientations(Snapshot s) {
  for (auto& n : s.nodes) {
    n.measQuat = rotationExp(Eigen::Vector3d(0.1, -0.2, 0.3) + 0.001 * n.truePos);
    const Eigen::Quaterniond error =
        rotationExp(Eigen::Vector3d(0.05 * std::sin(n.measPos.x() / 90), 0.04 * std::cos(n.measPos.y() / 70), 0.03));
    n.trueQuat = (error * *n.measQuat).normalized();
  }
  return s;
}

ModelSpec specWith(const ModelOptions& options) {
  ModelSpec spec = recommendedSpec();
  EXPECT_EQ(applyModelOptions(options, spec), "");
  return spec;
}

// Every object key anywhere in `j`.
void collectKeys(const json& j, std::set<std::string>& keys) {
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) {
      keys.insert(it.key());
      collectKeys(it.value(), keys);
    }
  else if (j.is_array())
    for (const auto& e : j) collectKeys(e, keys);
}

bool listed(const char* const* begin, const char* const* end, const std::string& key) {
  for (auto p = begin; p != end; ++p)
    if (key == *p) return true;
  return false;
}

}  // namespace

TEST(CalibrationKeys, EveryWrittenKeyIsKnownOrListedAsUnread) {
  std::vector<std::pair<std::string, Calibration>> calibrations;
  const Provenance provenance = makeProvenance("dir/snap.csv", "abc");
  // A dense interpolant with orientation, its parts chosen (specification and selection
  // record with candidates).
  const Snapshot posed = withOrientations(latticeSnapshot(5, 5, 4, 0.3, 3));
  const RecommendedFit dense = recommendFit(makeFitProblem(posed), recommendedSpec());
  ASSERT_TRUE(dense.fit.model.orientation.has_value());
  ASSERT_FALSE(dense.record.candidates.empty());
  calibrations.emplace_back("dense interpolant", makeCalibration(dense, Unit::Centimetre, provenance));
  // A local model with orientation.
  ModelOptions fixedR2;
  fixedR2.r2 = "600";
  LocalFitOptions lo;
  lo.targetBoxNodes = 120;
  const RecommendedFit local =
      recommendLocalFit(localNodesOf(makeFitProblem(withOrientations(latticeSnapshot(8, 8, 6, 0.1, 4)))),
                        specWith(fixedR2), {}, lo);
  ASSERT_TRUE(local.fit.model.local.has_value());
  ASSERT_TRUE(local.fit.model.orientation.has_value());
  calibrations.emplace_back("local model", makeCalibration(local, Unit::Centimetre, provenance));
  // The simple models.
  const FitProblem plain = makeFitProblem(latticeSnapshot(5, 5, 4, 0.3, 5));
  for (const char* form : {"none", "rigid", "affine"}) {
    ModelOptions o;
    o.model = form;
    const RecommendedFit simple = recommendFit(plain, specWith(o));
    ASSERT_EQ(modelFormName(simple.fit.model.form), std::string(form));
    calibrations.emplace_back(form, makeCalibration(simple, Unit::Inch, provenance));
  }

  const char* const* knownBegin = std::begin(detail::kKnownCalibrationKeys);
  const char* const* knownEnd = std::end(detail::kKnownCalibrationKeys);
  const char* const* unreadBegin = std::begin(detail::kUnreadCalibrationKeys);
  const char* const* unreadEnd = std::end(detail::kUnreadCalibrationKeys);
  std::set<std::string> written;
  for (const auto& [kind, cal] : calibrations) {
    const std::string text = calibrationToJson(cal);
    std::set<std::string> keys;
    collectKeys(json::parse(text), keys);
    for (const std::string& k : keys)
      EXPECT_TRUE(listed(knownBegin, knownEnd, k) || listed(unreadBegin, unreadEnd, k))
          << "the " << kind << " calibration has the key '" << k
          << "', neither in kKnownCalibrationKeys nor in kUnreadCalibrationKeys";
    written.insert(keys.begin(), keys.end());
    EXPECT_NO_THROW(parseCalibration(text, "cal.json")) << kind;
  }
  // A key listed as unread is written (else the list is stale) and is not also known.
  for (auto p = unreadBegin; p != unreadEnd; ++p) {
    EXPECT_TRUE(written.count(*p)) << "'" << *p << "' is listed as unread but no calibration writes it";
    EXPECT_FALSE(listed(knownBegin, knownEnd, *p)) << "'" << *p << "' is listed as known and unread";
  }
}
