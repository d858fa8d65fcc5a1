// The model options of the command lines (model_options.h): on the recommended request
// each gives exactly what `fieldcal-cli fit` documents, every refusal has the CLI's
// message and leaves the specification untouched, and on a request that already has the
// user's parts (the desktop app's restored session) the options go on top, freeing what
// they make meaningless.
#include <gtest/gtest.h>

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "fieldcal/model/model_options.h"

namespace fieldcal {

// A failed comparison prints the two specifications as JSON (found by gtest through ADL).
void PrintTo(const ModelSpec& spec, std::ostream* os) { *os << modelSpecToJson(spec); }

namespace {

// A ModelOptions from "--name value" pairs, as a command line gives them.
ModelOptions options(const std::vector<std::pair<std::string, std::string>>& given) {
  ModelOptions o;
  for (const auto& [name, value] : given) {
    if (name == "--model") o.model = value;
    else if (name == "--kernel") o.kernel = value;
    else if (name == "--mu") o.mu = value;
    else if (name == "--r2") o.r2 = value;
    else if (name == "--target") o.target = value;
    else if (name == "--poly") o.poly = value;
    else if (name == "--smoothing") o.smoothing = value;
    else if (name == "--selection-rule") o.rule = value;
    else if (name == "--folds") o.folds = value;
    else if (name == "--fold-seed") o.foldSeed = value;
    else ADD_FAILURE() << "no such option " << name;
  }
  return o;
}

// The specification the options make of the recommended request (fails the test on a
// refusal).
ModelSpec applied(const std::vector<std::pair<std::string, std::string>>& given, ModelSpec spec = recommendedSpec()) {
  const std::string refused = applyModelOptions(options(given), spec);
  EXPECT_EQ(refused, "");
  return spec;
}

// The refusal's message; the specification must be unchanged by it.
std::string refusal(const std::vector<std::pair<std::string, std::string>>& given, const ModelSpec& start = recommendedSpec()) {
  ModelSpec spec = start;
  const std::string message = applyModelOptions(options(given), spec);
  EXPECT_EQ(spec, start) << message;
  return message;
}

TEST(ModelOptions, NoOptionLeavesTheRequestAsItIs) {
  EXPECT_FALSE(ModelOptions{}.any());
  EXPECT_EQ(applied({}), recommendedSpec());
  ModelSpec session = recommendedSpec();
  session.r2.fix(1234.5);
  session.method = R2Method::Fixed;
  session.kernel.choose(Kernel::polyharmonic(3), "kfold_mean_error");
  EXPECT_EQ(applied({}, session), session);
}

// The requests `fieldcal-cli fit` documents for its options (docs/FORMATS.md), built by
// hand from the recommended one.
struct CliCase {
  std::vector<std::pair<std::string, std::string>> given;
  std::function<void(ModelSpec&)> edit;
};

TEST(ModelOptions, OnTheRecommendedRequestTheyAreTheCliRequest) {
  const std::vector<CliCase> cases = {
      {{{"--kernel", "hmq"}, {"--r2", "500"}},
       [](ModelSpec& s) {
         s.kernel.fix(Kernel::hmq());
         s.r2.fix(500.0);
         s.method = R2Method::Fixed;
       }},
      {{{"--kernel", "r3"}}, [](ModelSpec& s) { s.kernel.fix(Kernel::polyharmonic(3)); }},
      {{{"--kernel", "hmq"}, {"--target", "position"}, {"--poly", "none"}, {"--r2", "loocv"}},
       [](ModelSpec& s) {
         s.kernel.fix(Kernel::hmq());
         s.target.fix(Target::Position);
         s.tail.fix(PolyTail::None);
         s.method = R2Method::Loocv;
       }},
      {{{"--r2", "franke"}}, [](ModelSpec& s) { s.method = R2Method::Franke; }},
      {{{"--r2", "tracks"}}, [](ModelSpec& s) { s.method = R2Method::Tracks; }},
      {{{"--r2", "auto"}}, [](ModelSpec&) {}},
      {{{"--model", "auto"}}, [](ModelSpec&) {}},
      {{{"--model", "affine"}}, [](ModelSpec& s) { s.form.fix(ModelForm::Affine); }},
      {{{"--model", "none"}, {"--smoothing", "5"}},
       [](ModelSpec& s) {
         s.form.fix(ModelForm::None);
         s.smoothing.fix(5.0);
       }},
      {{{"--model", "interpolant"}, {"--r2", "2e3"}},
       [](ModelSpec& s) {
         s.form.fix(ModelForm::Interpolant);
         s.r2.fix(2000.0);
         s.method = R2Method::Fixed;
       }},
      {{{"--smoothing", "10"}}, [](ModelSpec& s) { s.smoothing.fix(10.0); }},
      {{{"--poly", "plane"}},
       [](ModelSpec& s) {
         s.tail.fix(PolyTail::Linear);
         s.tailInPlane = true;
       }},
      {{{"--poly", "constant"}}, [](ModelSpec& s) { s.tail.fix(PolyTail::Constant); }},
      {{{"--mu", "1.5"}}, [](ModelSpec& s) { s.kernel.fix(*Kernel::parse("mq", 1.5)); }},
      {{{"--kernel", "mq"}, {"--mu", "-1.5"}}, [](ModelSpec& s) { s.kernel.fix(*Kernel::parse("mq", -1.5)); }},
      {{{"--selection-rule", "1se"}, {"--folds", "5"}, {"--fold-seed", "7"}},
       [](ModelSpec& s) {
         s.rule = SelectionRule::OneStandardError;
         s.folds = 5;
         s.foldSeed = 7;
       }},
  };
  for (const CliCase& c : cases) {
    ModelSpec expected = recommendedSpec();
    c.edit(expected);
    std::string words;
    for (const auto& [n, v] : c.given) words += n + " " + v + " ";
    EXPECT_EQ(applied(c.given), expected) << words;
  }
}

TEST(ModelOptions, RefusalsHaveTheCliMessages) {
  EXPECT_EQ(refusal({{"--poly", "cubic"}}), "invalid --poly 'cubic' (expected none, constant, linear or plane)");
  EXPECT_EQ(refusal({{"--kernel", "gauss"}}), "invalid --kernel 'gauss' (expected hmq, rmq, mq with --mu, r or r3)");
  EXPECT_EQ(refusal({{"--kernel", "hmq"}, {"--mu", "2"}}),
            "invalid --kernel 'hmq' with --mu 2 (hmq is mu=0.5, rmq mu=-0.5; integer mu >= 0 is not allowed)");
  EXPECT_EQ(refusal({{"--mu", "two"}}), "--mu needs a finite number, got 'two'");
  EXPECT_EQ(refusal({{"--model", "spline"}}), "invalid --model 'spline' (expected auto, interpolant, none, rigid or affine)");
  EXPECT_EQ(refusal({{"--target", "true"}}), "invalid --target 'true' (expected position or displacement)");
  EXPECT_EQ(refusal({{"--smoothing", "-1"}}), "--smoothing must be >= 0");
  EXPECT_EQ(refusal({{"--smoothing", "nan"}}), "--smoothing needs a finite number, got 'nan'");
  EXPECT_EQ(refusal({{"--selection-rule", "max"}}), "invalid --selection-rule 'max' (expected minimum or 1se)");
  EXPECT_EQ(refusal({{"--folds", "1"}}), "--folds must be from 2 to 1000");
  EXPECT_EQ(refusal({{"--folds", "ten"}}), "--folds needs an integer, got 'ten'");
  EXPECT_EQ(refusal({{"--fold-seed", "0"}}), "--fold-seed must be a positive integer");
  EXPECT_EQ(refusal({{"--fold-seed", "-3"}}), "--fold-seed must be a positive integer");
  for (const char* bad : {"-5", "0", "inf", "x", "model"})
    EXPECT_EQ(refusal({{"--r2", bad}}), std::string("invalid --r2 '") + bad + "' (a positive number, auto, franke, loocv or tracks)");
  EXPECT_EQ(refusal({{"--model", "none"}, {"--kernel", "hmq"}}), "--model none has no kernel, target, tail or R^2 to set");
  EXPECT_EQ(refusal({{"--model", "rigid"}, {"--r2", "auto"}}), "--model rigid has no kernel, target, tail or R^2 to set");
  EXPECT_EQ(refusal({{"--model", "affine"}, {"--poly", "none"}}), "--model affine has no kernel, target, tail or R^2 to set");
  // The first bad option in the CLI's order is the one named.
  EXPECT_EQ(refusal({{"--poly", "cubic"}, {"--kernel", "gauss"}}),
            "invalid --kernel 'gauss' (expected hmq, rmq, mq with --mu, r or r3)");
  EXPECT_EQ(refusal({{"--r2", "-1"}, {"--folds", "1"}}), "--folds must be from 2 to 1000");
}

TEST(ModelOptions, ARefusalLeavesASessionUntouched) {
  ModelSpec session = recommendedSpec();
  session.kernel.fix(Kernel::polyharmonic(3));
  session.smoothing.fix(10.0);
  EXPECT_NE(refusal({{"--kernel", "hmq"}, {"--poly", "cubic"}}, session), "");
}

// On top of a restored session (the desktop app).

TEST(ModelOptions, AnotherKernelFreesRSquaredAndLambda) {
  ModelSpec session = recommendedSpec();
  session.kernel.fix(Kernel::polyharmonic(3));
  session.smoothing.fix(14052.0);
  const ModelSpec s = applied({{"--kernel", "hmq"}}, session);
  EXPECT_EQ(s.kernel.value, Kernel::hmq());
  EXPECT_TRUE(s.kernel.fixed());
  EXPECT_EQ(s.smoothing, recommendedSpec().smoothing);
  EXPECT_EQ(s.method, R2Method::Auto);

  // R^2 fixed by hand while the kernel was only chosen: it was for that kernel.
  ModelSpec slider = recommendedSpec();
  slider.r2.fix(1234.5);
  slider.method = R2Method::Fixed;
  EXPECT_EQ(applied({{"--kernel", "hmq"}}, slider).r2, recommendedSpec().r2);
  // Unless given on the same command line.
  EXPECT_EQ(applied({{"--kernel", "hmq"}, {"--r2", "900"}}, slider).r2.value, 900.0);
}

TEST(ModelOptions, TheSameKernelKeepsTheUsersRSquared) {
  ModelSpec session = recommendedSpec();
  session.kernel.fix(Kernel::hmq());
  session.r2.fix(500.0);
  session.method = R2Method::Fixed;
  const ModelSpec s = applied({{"--kernel", "hmq"}, {"--poly", "constant"}}, session);
  EXPECT_TRUE(s.r2.fixed());
  EXPECT_EQ(s.r2.value, 500.0);
  EXPECT_EQ(s.tail.value, PolyTail::Constant);
  // The rest is chosen again around what the user fixed, as `fit` without --r2 does.
  EXPECT_EQ(s.method, R2Method::Auto);
}

TEST(ModelOptions, ASimpleFormGivesWayToAnInterpolantPart) {
  ModelSpec session = recommendedSpec();
  session.form.fix(ModelForm::None);
  for (const auto& given : std::vector<std::vector<std::pair<std::string, std::string>>>{
           {{"--kernel", "r3"}}, {{"--target", "position"}}, {{"--poly", "none"}}, {{"--smoothing", "3"}},
           {{"--r2", "800"}}, {{"--r2", "franke"}}, {{"--model", "auto"}}}) {
    const ModelSpec s = applied(given, session);
    EXPECT_EQ(s.form, recommendedSpec().form) << given[0].first << " " << given[0].second;
  }
  // --r2 auto chooses the whole model around the user's parts: the form stays.
  EXPECT_EQ(applied({{"--r2", "auto"}}, session).form, session.form);
}

TEST(ModelOptions, ASimpleFormFreesTheInterpolantsParts) {
  ModelSpec session = recommendedSpec();
  session.kernel.fix(Kernel::polyharmonic(3));
  session.target.fix(Target::Position);
  session.tail.fix(PolyTail::Linear);
  session.tailInPlane = true;
  session.smoothing.fix(10.0);
  ModelSpec expected = recommendedSpec();
  expected.form.fix(ModelForm::Rigid);
  EXPECT_EQ(applied({{"--model", "rigid"}}, session), expected);
}

TEST(ModelOptions, ChoosingAgainFreesWhatTheLastFitChose) {
  // What the slider leaves: the last fit's chosen parts, R^2 fixed, nothing chosen.
  ModelSpec session = recommendedSpec();
  session.kernel.choose(Kernel::polyharmonic(3), "kfold_mean_error");
  session.smoothing.choose(14052.0, "loocv_mean_error");
  session.planeNormal = Eigen::Vector3d(0, 0, 1);
  session.r2.fix(700.0);
  session.method = R2Method::Fixed;
  ModelSpec expected = recommendedSpec();
  expected.target.fix(Target::Position);
  expected.r2.fix(700.0);
  EXPECT_EQ(applied({{"--target", "position"}}, session), expected);
}

TEST(ModelOptions, AnRSquaredMethodFreesRSquaredAndKeepsTheRest) {
  ModelSpec session = recommendedSpec();
  session.kernel.fix(Kernel::hmq());
  session.target.fix(Target::Position);
  session.r2.fix(500.0);
  session.method = R2Method::Fixed;
  ModelSpec expected = session;
  expected.r2 = recommendedSpec().r2;
  expected.method = R2Method::Loocv;
  EXPECT_EQ(applied({{"--r2", "loocv"}}, session), expected);
}

}  // namespace
}  // namespace fieldcal
