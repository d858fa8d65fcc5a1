// The desktop app's command line: its options, the --help text, and the model options in
// the core's words (ModelOptions), the same as `fieldcal-cli fit` takes.
#pragma once

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QString>

#include "fieldcal/model/model_options.h"

namespace fieldcal::gui {

struct Options {
  Options();

  QCommandLineOption compare, screenshot, exportCalibration, size, sample, pick, hide, show, slice, tab;
  // The model: fieldcal-cli fit's options, with its value names.
  QCommandLineOption model, kernel, mu, r2, target, poly, smoothing, selectionRule, folds, foldSeed;
};

// Adds every option, the positional files and the description to `parser`.
void configure(QCommandLineParser& parser, const Options& o);

// What the model options ask of the model.
struct ModelRequest {
  ModelOptions options;     // as fieldcal-cli fit takes them
  bool wholeModel = false;  // --r2 model (the app's own): every part chosen afresh
  bool any() const { return wholeModel || options.any(); }
  bool byTracks() const { return options.r2 && *options.r2 == "tracks"; }
};
ModelRequest modelRequest(const QCommandLineParser& parser, const Options& o);

}  // namespace fieldcal::gui
