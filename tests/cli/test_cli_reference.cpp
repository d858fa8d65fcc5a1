// `fieldcal-cli fit` + `correct`, run as real processes, against an independent dense
// solve (full-pivoting LU on a matrix assembled from the equations) to 1e-9 relative, for
// every kernel / target / polynomial combination.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "dense_reference.h"
#include "fieldcal/bake/table.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/base/unit_names.h"
#include "fieldcal/import/import.h"
#include "fieldcal/model/model_names.h"
#include "fieldcal/io/snapshot.h"
#include "synthetic.h"

using namespace fieldcal;

namespace {
std::string run(const std::string& cmd, int* status) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  *status = ::pclose(p);
  return out;
}

struct Case {
  std::string kernel;
  double mu;
  bool polyharmonic;
  std::string target;
  std::string poly;
  int terms;
};
}  // namespace

TEST(CliReference, FitAndCorrectMatchDenseSolveForAllCombinations) {
  const std::string dir = ::testing::TempDir() + "cli_reference/";
  std::system(("mkdir -p " + dir).c_str());
  Snapshot s = fieldcal::testing::latticeSnapshot(6, 6, 4, 0.4, 21);
  writeSnapshotFile(s, dir + "snap.csv");
  auto queries = fieldcal::testing::queryPoints(300, 5);
  {
    std::ofstream in(dir + "in.csv");
    in << "id,x,y,z,note\n";
    for (std::size_t i = 0; i < queries.size(); ++i)
      in << i << "," << formatDouble(queries[i].x()) << "," << formatDouble(queries[i].y()) << ","
         << formatDouble(queries[i].z()) << ",q" << i << "\n";
  }
  const double r2 = 2000;  // about (0.9 h)^2: well conditioned
  std::vector<Case> cases;
  for (auto [k, mu, ph] : {std::tuple{"hmq", 0.5, false}, {"rmq", -0.5, false}, {"mq", 0.25, false},
                           {"r", 1.0, true}, {"r3", 3.0, true}})
    for (const char* t : {"position", "displacement"})
      for (auto [p, m] : {std::pair{"none", 0}, {"constant", 1}, {"linear", 4}}) {
        if (std::string(k) == "r3" && m != 4) continue;
        cases.push_back({k, mu, ph, t, p, m});
      }
  for (const auto& c : cases) {
    SCOPED_TRACE(c.kernel + " " + c.target + " " + c.poly);
    std::string cal = dir + "cal.json";
    std::string cmd = std::string(FIELDCAL_CLI) + " fit " + dir + "snap.csv -o " + cal +
                      " --kernel " + c.kernel + (c.kernel == "mq" ? " --mu 0.25" : "") +
                      " --target " + c.target + " --poly " + c.poly + " --r2 " + std::to_string(r2) +
                      " > /dev/null";
    int status = 0;
    run(cmd, &status);
    ASSERT_EQ(status, 0) << cmd;
    std::string out = run(std::string(FIELDCAL_CLI) + " correct " + cal + " " + dir + "in.csv", &status);
    ASSERT_EQ(status, 0);
    auto ref = fieldcal::testing::referenceFit(s.measuredPoints(), s.truePoints(), c.mu, r2,
                                               c.polyharmonic, c.terms, c.target == "displacement");
    std::istringstream lines(out);
    std::string line;
    std::getline(lines, line);
    EXPECT_EQ(line, "id,x,y,z,note");
    std::size_t i = 0;
    double worst = 0;
    while (std::getline(lines, line)) {
      ASSERT_LT(i, queries.size());
      std::vector<std::string> f;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) f.push_back(cell);
      ASSERT_EQ(f.size(), 5u) << line;
      EXPECT_EQ(f[0], std::to_string(i));
      EXPECT_EQ(f[4], "q" + std::to_string(i));
      Eigen::Vector3d got(std::stod(f[1]), std::stod(f[2]), std::stod(f[3]));
      Eigen::Vector3d want = ref(queries[i]);
      worst = std::max(worst, (got - want).norm() / want.norm());
      ++i;
    }
    EXPECT_EQ(i, queries.size());
    EXPECT_LT(worst, 1e-9);
  }
}

// The lists of names in the help texts and usage errors are the enums' tables
// (base/enum_names.h): a name added to or renamed in a table fails here until the help says so.
TEST(CliHelp, ListsOfNamesAreTheEnumsTables) {
  const std::string cli = FIELDCAL_CLI;
  auto help = [&](const std::string& sub) {
    int status = 0;
    const std::string out = run(cli + " " + sub + " --help 2>&1", &status);
    EXPECT_EQ(status, 0) << sub;
    return out;
  };
  auto usageError = [&](const std::string& args) {
    int status = 0;
    return run(cli + " " + args + " 2>&1 >/dev/null", &status);
  };
  const std::string fit = help("fit");
  EXPECT_NE(fit.find("--model auto|" + namesList(kModelFormNames, "|") + "\n"), std::string::npos) << fit;
  EXPECT_NE(fit.find("--target " + namesList(kTargetNames, "|") + "\n"), std::string::npos) << fit;
  EXPECT_NE(fit.find("--poly " + namesList(kPolyTailNames, "|") + "|plane\n"), std::string::npos) << fit;
  const std::string bake = help("bake");
  EXPECT_NE(bake.find("--format " + namesList(bake::kFormatNames, "|") + " "), std::string::npos) << bake;
  EXPECT_NE(bake.find("(" + namesList(kUnitNames, ", ") + ")"), std::string::npos) << bake;
  const std::string imp = help("import");
  EXPECT_NE(imp.find(namesList(import::kFormatNames, ", ", " or ") + " (default: detected)"), std::string::npos) << imp;
  EXPECT_NE(imp.find(namesList(kUnitNames, ", ", " or ") + ": the table's length unit"), std::string::npos) << imp;
  EXPECT_NE(usageError("import x.xml -o y.csv --format nope").find("--format must be vrjuggler, covise or fcsv (got 'nope')"),
            std::string::npos);
  EXPECT_NE(usageError("bake c.json --step 1 -o t --format nope").find("--format must be covise, vrjuggler or mha (got 'nope')"),
            std::string::npos);
  EXPECT_NE(usageError("bake c.json --step 1 -o t").find("missing --format covise|vrjuggler|mha"), std::string::npos);
}
