// Calibration files: bit-exact round trip, and a table of altered, hostile and foreign
// files that the loader must refuse with a clear message.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstring>

#include "fieldcal/io/calibration.h"
#include "fieldcal/model/fit.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/base/errors.h"
#include "synthetic.h"

using namespace fieldcal;
using nlohmann::json;

namespace {
Calibration sampleCalibration(FitOptions o = {}) {
  auto s = fieldcal::testing::latticeSnapshot(5, 4, 3, 0.3, 2);
  FitResult r = FitProblem(s.measuredPoints(), s.truePoints()).fit(o);
  SelectionInfo sel;
  sel.method = "fixed";
  sel.objectiveValue = std::nan("");
  sel.loocvRms = 1.25;
  return makeCalibration(r, Unit::Inch, sel, {"/some/dir/snap.csv", "abc123", "2026-01-01T00:00:00Z", "0.1.0"});
}

void expectRefused(const std::string& text, const std::string& fragment) {
  try {
    parseCalibration(text, "cal.json");
    ADD_FAILURE() << "accepted a bad file (expected: " << fragment << ")";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << "message was: " << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("cal.json", 0), 0u) << "message must name the file";
  }
}
}  // namespace

TEST(Calibration, RoundTripIsBitExact) {
  for (Kernel k : {Kernel::hmq(), Kernel::rmq(), Kernel::polyharmonic(3)}) {
    FitOptions o;
    o.kernel = k;
    o.r2 = 123.456789;
    Calibration c = sampleCalibration(o);
    std::string text = calibrationToJson(c);
    Calibration back = parseCalibration(text, "cal.json");
    ASSERT_EQ(back.model.centers.size(), c.model.centers.size());
    for (std::size_t i = 0; i < c.model.centers.size(); ++i) {
      for (int d = 0; d < 3; ++d) {
        EXPECT_EQ(std::memcmp(&back.model.centers[i][d], &c.model.centers[i][d], sizeof(double)), 0);
        EXPECT_EQ(std::memcmp(&back.model.coefficients[i][d], &c.model.coefficients[i][d], sizeof(double)), 0);
        EXPECT_EQ(back.nodeValues[i][d], c.nodeValues[i][d]);
      }
    }
    EXPECT_EQ(back.model.r2, c.model.r2);
    EXPECT_EQ(back.model.polyCoefficients, c.model.polyCoefficients);
    EXPECT_EQ(back.model.kernel.name(), c.model.kernel.name());
    EXPECT_EQ(back.unit, Unit::Inch);
    EXPECT_EQ(back.provenance.sourceFile, "snap.csv");  // no directories recorded
    EXPECT_EQ(back.selection.loocvRms, 1.25);
    EXPECT_TRUE(std::isnan(back.selection.objectiveValue));
    EXPECT_EQ(calibrationToJson(back), text);  // and writing again gives the same bytes
    Corrector a(c.model), b(back.model);
    Eigen::Vector3d p(33.3, 77.7, 111.1);
    EXPECT_EQ(a.correct(p), b.correct(p));
  }
}

TEST(Calibration, RefusesAlteredHostileAndForeignFiles) {
  const std::string good = calibrationToJson(sampleCalibration());
  auto mutate = [&](auto&& f) {
    json j = json::parse(good);
    f(j);
    return j.dump();
  };
  expectRefused(mutate([](json& j) { j["coefficients"][3][1] = j["coefficients"][3][1].get<double>() * 1.001; }),
                "does not reproduce");
  expectRefused(mutate([](json& j) { j["r2"] = j["r2"].get<double>() * 1.01; }), "does not reproduce");
  // Centre 0 is on the box's edge: moving it changes the centres' box, which the stated
  // bounds no longer match (checked before the node values).
  expectRefused(mutate([](json& j) { j["centers"][0][0] = j["centers"][0][0].get<double>() + 0.01; }),
                "are not the box of the centres");
  // The tolerance does not grow with the file's figures (issue 16).
  expectRefused(mutate([](json& j) {
                  j["coefficients"][3][1] = j["coefficients"][3][1].get<double>() * 50;
                  j["bounds"]["min"] = json::array({-1e300, -1e300, -1e300});
                  j["bounds"]["max"] = json::array({1e300, 1e300, 1e300});
                }),
                "'bounds'");
  expectRefused(mutate([](json& j) {
                  for (auto& c : j["coefficients"]) c = json::array({1e307, 1e307, 1e307});
                }),
                "'coefficients' are beyond what a fit can produce");
  expectRefused(mutate([](json& j) { j["r2"] = 1e30; }), "'r2' 1e+30");
  expectRefused(mutate([](json& j) { j["polynomial"]["coefficients"][1][1] = 0.5; }), "does not reproduce");
  expectRefused(mutate([](json& j) { j["kernel"] = "rmq"; j["mu"] = -0.5; }), "does not reproduce");
  expectRefused(mutate([](json& j) { j["version"] = 2; }), "unsupported calibration version");
  expectRefused(mutate([](json& j) { j["format"] = "something-else"; }), "not a fieldcal calibration");
  expectRefused(mutate([](json& j) { j.erase("format"); }), "not a fieldcal calibration");
  expectRefused(mutate([](json& j) { j.erase("coefficients"); }), "missing key 'coefficients'");
  expectRefused(mutate([](json& j) { j["node_count"] = 1000; }), "has 60 entries but node_count is 1000");
  expectRefused(mutate([](json& j) { j["node_count"] = 1000000000; }), "exceeds the limit");
  expectRefused(mutate([](json& j) { j["node_count"] = -3; }), "node_count");
  expectRefused(mutate([](json& j) { j["coefficients"][0][0] = nullptr; }), "not a number");
  expectRefused(mutate([](json& j) { j["coefficients"][0] = json::array({1, 2}); }), "array of 3 numbers");
  expectRefused(mutate([](json& j) { j["r2"] = "big"; }), "'r2' must be a number");
  expectRefused(mutate([](json& j) { j["r2"] = -5.0; }), "'r2' must be positive");
  expectRefused(mutate([](json& j) { j["kernel"] = "gaussian"; }), "unknown kernel");
  expectRefused(mutate([](json& j) { j["units"] = "furlong"; }), "unknown units");
  expectRefused(mutate([](json& j) { j["target"] = "sideways"; }), "'target'");
  expectRefused(mutate([](json& j) { j["polynomial"]["degree"] = "cubic"; }), "polynomial.degree");
  expectRefused(good.substr(0, good.size() / 2), "invalid JSON");
  expectRefused(std::string(4000, '[') + std::string(4000, ']'), "nesting deeper");
  expectRefused("[1,2,3]", "not a fieldcal calibration");
  expectRefused("", "invalid JSON");
  expectRefused(std::string("{\"format\":\0\"x\"}", 16), "binary data");
  // NaN written by a foreign tool as a bare token is not JSON.
  std::string nanText = good;
  auto pos = nanText.find("\"r2\": ");
  nanText.replace(pos, nanText.find(',', pos) - pos, "\"r2\": NaN");
  expectRefused(nanText, "invalid JSON");
}

TEST(Calibration, FileErrorsNameTheFile) {
  try {
    readCalibrationFile("/nonexistent/dir/cal.json");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/cal.json"), std::string::npos);
  }
  EXPECT_THROW(readCalibrationFile("/"), InputError);
}
