// The model options of the command lines (`fieldcal-cli fit` and the desktop app
// `fieldcal`), as text, and what they do to a model specification. One translation for
// both tools, so that the same words give the same request, the same refusals and the same
// messages; the tools only collect the words (CLI11, QCommandLineParser) and print.
#pragma once

#include <optional>
#include <string>

#include "fieldcal/model/model_spec.h"

namespace fieldcal {

// Each option's value as the user typed it; nullopt when the option was not given.
struct ModelOptions {
  std::optional<std::string> model;      // --model auto|interpolant|none|rigid|affine
  std::optional<std::string> kernel;     // --kernel hmq|rmq|mq|r|r3
  std::optional<std::string> mu;         // --mu M (mq's exponent)
  std::optional<std::string> r2;         // --r2 VALUE|auto|franke|loocv|tracks
  std::optional<std::string> target;     // --target position|displacement
  std::optional<std::string> poly;       // --poly none|constant|linear|plane
  std::optional<std::string> smoothing;  // --smoothing L
  std::optional<std::string> rule;       // --selection-rule minimum|1se
  std::optional<std::string> folds;      // --folds K
  std::optional<std::string> foldSeed;   // --fold-seed S

  // Whether any option was given.
  bool any() const;
};

// Applies `options` to `spec` as the user's choices (origin user), with the meaning that
// `fieldcal-cli fit` documents (docs/FORMATS.md). On recommendedSpec() the result is
// exactly the CLI's request. On a specification that already has the user's parts (the
// desktop app's restored session) the options go on top, and what they make meaningless
// gives way, as the desktop app's controls do it:
//   - a kernel other than a kernel the user had fixed frees R^2 and lambda (their units
//     are the kernel's);
//   - --model with a simple form frees kernel, target, tail, R^2 and lambda (it has none);
//   - a kernel, target, tail, smoothing or R^2 (other than auto) without --model asks for
//     an interpolant: a simple form the user had fixed gives way; --model auto frees it;
//   - --r2 METHOD frees R^2 and chooses it by METHOD; without --r2, any option chooses the
//     rest again (method auto), and then every part that is not the user's is back at
//     its default, so the request says no more than the user did.
// With no option given, `spec` is left as it is.
// Returns "" on success. Otherwise the message of the first bad value or combination, in
// the CLI's words, naming the option ("invalid --poly 'x' (expected none, constant,
// linear or plane)"), and `spec` is unchanged. The checks that need the tool's other
// options (--tracks) are the tool's.
[[nodiscard]] std::string applyModelOptions(const ModelOptions& options, ModelSpec& spec);

// Every part of `spec` that is not the user's back to its default (the plane normal too,
// which the fit resolves from the nodes): what a request that chooses again (method auto)
// says, no more than the user did. The desktop app's edits and applyModelOptions share it.
void resetUnfixedParts(ModelSpec& spec);

}  // namespace fieldcal
