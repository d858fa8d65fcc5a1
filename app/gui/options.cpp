#include "options.h"

#include <QStringList>

namespace fieldcal::gui {

namespace {
QCommandLineOption option(const char* name, const char* help, const char* valueName = nullptr,
                          const char* defaultValue = nullptr) {
  const QString n = QString::fromLatin1(name), h = QString::fromUtf8(help);
  if (!valueName) return QCommandLineOption(n, h);
  return QCommandLineOption(n, h, QString::fromLatin1(valueName), QString::fromLatin1(defaultValue));
}
}  // namespace

Options::Options()
    : compare(option("compare", "Compare with a second snapshot of the same site.", "B.csv")),
      screenshot(option("screenshot", "Render the whole window to a PNG and exit (use xvfb-run without a display).", "OUT.png")),
      exportCalibration(option("export-calibration",
                               "Write the calibration File > Export Calibration would write and exit, without "
                               "opening the window (no display needed). With no files, of the last session.",
                               "OUT.json")),
      size(option("size", "Window size for --screenshot (default 1280x860).", "WxH", "1280x860")),
      sample(option("sample", "Open bundled sample site NAME (ac, dc, ac-repeat; measured: fob-desk-left, anser-duplo-standard, fob-freezer-right).", "NAME")),
      pick(option("pick", "Pick node INDEX (0-based, file order) as a click would.", "INDEX")),
      hide(option("hide", "Hide layers: comma-separated measured, true, vectors, tracks, comparison, axes, transmitter, orientation, trust.", "LAYERS")),
      show(option("show", "Show layers: comma-separated, the same names as --hide (orientation and trust are off by default).", "LAYERS")),
      slice(option("slice", "Trust map slice: AXIS[:FRACTION], e.g. z:0.5 (axis x, y or z; fraction 0..1 of the padded node box).", "AXIS[:F]")),
      tab(option("tab", "The tab shown below the 3D view: plots (the default) or nodes (the node table).", "TAB")),
      model(option("model", "The model's form: auto (chosen, the default), interpolant, none, rigid or affine.", "FORM")),
      kernel(option("kernel", "Basis function: hmq (the default), rmq, mq (with --mu), r or r3.", "KERNEL")),
      mu(option("mu", "Multiquadric exponent M: phi = (r^2 + R^2)^M (--kernel mq).", "M")),
      r2(option("r2", "R² in the file's units², or how to choose it: auto (the default: every part not fixed, "
                      "by cross-validation), franke, loocv, tracks, or model (every part afresh, the remembered "
                      "ones too).", "R2")),
      target(option("target", "What is fitted: position (the true points) or displacement (the default).", "TARGET")),
      poly(option("poly", "Polynomial tail: none, constant, linear (the default) or plane (linear in the plane of "
                          "planar nodes).", "TAIL")),
      smoothing(option("smoothing", "Lambda >= 0 for noisy snapshots (default: tuned for r and r3 by auto, else 0).", "L")),
      selectionRule(option("selection-rule", "How auto chooses among the scored models: minimum (the default) or 1se "
                                             "(the simplest within one standard error).", "RULE")),
      folds(option("folds", "Folds of the cross-validation (default 10).", "K")),
      foldSeed(option("fold-seed", "Seed of the fold assignment (default 1997).", "S")) {}

void configure(QCommandLineParser& parser, const Options& o) {
  parser.setApplicationDescription(QStringLiteral(
      "Inspect an electromagnetic tracker's distortion, choose R² and export a calibration.\n"
      "With no snapshot the last session is restored (with --screenshot, or without a\n"
      "session, the bundled sample site opens).\n"
      "--model, --kernel, --mu, --r2, --target, --poly, --smoothing, --selection-rule,\n"
      "--folds and --fold-seed are fieldcal-cli fit's options, with its values and messages:\n"
      "they fix those parts of the model the app remembers, and the rest is chosen.\n"
      "--screenshot and --export-calibration write one file and exit: 0 written, 1 not\n"
      "written, 2 a bad file or option. See docs/USER_GUIDE.md."));
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument(QStringLiteral("snapshot"), QStringLiteral("Snapshot CSV (default: the last session, else the bundled sample site)"), QStringLiteral("[SNAPSHOT.csv"));
  parser.addPositionalArgument(QStringLiteral("tracks"), QStringLiteral("Straight-line tracks CSV (default: tracks.csv beside the snapshot)"), QStringLiteral("[TRACKS.csv]]"));
  parser.addOptions({o.compare, o.screenshot, o.exportCalibration, o.size, o.sample, o.model, o.kernel, o.mu, o.r2,
                     o.target, o.poly, o.smoothing, o.selectionRule, o.folds, o.foldSeed, o.pick, o.hide, o.show,
                     o.slice, o.tab});
}

ModelRequest modelRequest(const QCommandLineParser& parser, const Options& o) {
  auto text = [&](const QCommandLineOption& opt) -> std::optional<std::string> {
    if (!parser.isSet(opt)) return std::nullopt;
    return parser.value(opt).toStdString();  // the last one given, as the CLI's
  };
  ModelRequest r;
  r.options.model = text(o.model);
  r.options.kernel = text(o.kernel);
  r.options.mu = text(o.mu);
  r.options.r2 = text(o.r2);
  r.options.target = text(o.target);
  r.options.poly = text(o.poly);
  r.options.smoothing = text(o.smoothing);
  r.options.rule = text(o.selectionRule);
  r.options.folds = text(o.folds);
  r.options.foldSeed = text(o.foldSeed);
  if (r.options.r2 == std::optional<std::string>("model")) {
    r.wholeModel = true;
    r.options.r2.reset();
  }
  return r;
}

}  // namespace fieldcal::gui
