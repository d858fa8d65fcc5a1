// fieldcal — the desktop application.
//   fieldcal [SNAPSHOT.csv [TRACKS.csv]] [--compare B.csv] [--show/--hide LAYERS] [--screenshot OUT.png]
// With no snapshot it opens the bundled sample site. --screenshot renders the whole
// window (3D view and plots) once every fit and scan has finished, writes the PNG
// atomically and exits: 0 on success, 1 when the image cannot be written, 2 when an
// input file cannot be used. Headless: run it under xvfb-run (see docs/USER_GUIDE.md).
#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include <cstdio>

#include "document.h"
#include "fieldcal/version.h"
#include "main_window.h"
#include "sample_data.h"

namespace {

struct Options {
  QCommandLineOption compare{QStringLiteral("compare"), QStringLiteral("Compare with a second snapshot of the same site."), QStringLiteral("B.csv")};
  QCommandLineOption screenshot{QStringLiteral("screenshot"), QStringLiteral("Render the whole window to a PNG and exit (use xvfb-run without a display)."), QStringLiteral("OUT.png")};
  QCommandLineOption size{QStringLiteral("size"), QStringLiteral("Window size for --screenshot (default 1280x860)."), QStringLiteral("WxH"), QStringLiteral("1280x860")};
  QCommandLineOption sample{QStringLiteral("sample"), QStringLiteral("Open bundled sample site NAME (ac, dc, ac-repeat; measured: fob-desk-left, anser-duplo-standard, fob-freezer-right)."), QStringLiteral("NAME")};
  QCommandLineOption pick{QStringLiteral("pick"), QStringLiteral("Pick node INDEX (0-based, file order) as a click would."), QStringLiteral("INDEX")};
  QCommandLineOption hide{QStringLiteral("hide"), QStringLiteral("Hide layers: comma-separated measured, true, vectors, tracks, comparison, axes, transmitter, orientation, trust."), QStringLiteral("LAYERS")};
  QCommandLineOption show{QStringLiteral("show"), QStringLiteral("Show layers: comma-separated, the same names as --hide (orientation and trust are off by default)."), QStringLiteral("LAYERS")};
  QCommandLineOption slice{QStringLiteral("slice"), QStringLiteral("Trust map slice: AXIS[:FRACTION], e.g. z:0.5 (axis x, y or z; fraction 0..1 of the padded node box)."), QStringLiteral("AXIS[:F]")};
  QCommandLineOption r2{QStringLiteral("r2"), QStringLiteral("Start with this R² (a number in the file's units², or franke, loocv, tracks; auto or model choose the whole model, the default), as fieldcal-cli fit --r2."), QStringLiteral("VALUE")};
};

void configure(QCommandLineParser& parser, const Options& o) {
  parser.setApplicationDescription(QStringLiteral(
      "Inspect an electromagnetic tracker's distortion, choose R² and export a calibration.\n"
      "With no snapshot the bundled sample site opens. See docs/USER_GUIDE.md."));
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument(QStringLiteral("snapshot"), QStringLiteral("Snapshot CSV (default: the bundled sample site)"), QStringLiteral("[SNAPSHOT.csv"));
  parser.addPositionalArgument(QStringLiteral("tracks"), QStringLiteral("Straight-line tracks CSV (default: tracks.csv beside the snapshot)"), QStringLiteral("[TRACKS.csv]]"));
  parser.addOptions({o.compare, o.screenshot, o.size, o.sample, o.r2, o.pick, o.hide, o.show, o.slice});
}

bool wantsHelpOrVersion(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const QByteArray a(argv[i]);
    if (a == "-h" || a == "--help" || a == "-?" || a == "--help-all" || a == "-v" || a == "--version") return true;
  }
  return false;
}

bool haveDisplay() {
  return !qEnvironmentVariableIsEmpty("DISPLAY") || !qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY") ||
         !qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM");
}

// --help and --version need no display: a core application prints them and exits.
int printHelpOrVersion(int& argc, char** argv, const Options& o) {
  QCoreApplication app(argc, argv);
  QCoreApplication::setApplicationName(QStringLiteral("fieldcal"));
  QCoreApplication::setApplicationVersion(QString::fromLatin1(fieldcal::kVersion));
  QCommandLineParser parser;
  configure(parser, o);
  parser.process(app);
  return 0;
}

int reportNoDisplay() {
  std::fprintf(stderr,
               "fieldcal: no display. To render headless, run it under Xvfb:\n"
               "  xvfb-run -a -s \"-screen 0 1280x1024x24\" fieldcal [FILES] --screenshot OUT.png\n");
  return 2;
}

void nameApplication() {
  QApplication::setApplicationName(QStringLiteral("fieldcal"));
  QApplication::setOrganizationName(QStringLiteral("fieldcal"));
  QApplication::setApplicationVersion(QString::fromLatin1(fieldcal::kVersion));
}

// --screenshot runs headless: no dialogs, and the user's settings neither read nor written.
void setUpWindow(fieldcal::ui::MainWindow& window, bool headless) {
  window.setInteractive(!headless);
  window.setPersistSettings(!headless);
  if (!headless) window.restoreSettings();
}

// Opening a snapshot fits the document's model specification: the default is the
// recommended fit, as `fieldcal-cli fit` runs it; --r2 edits it before anything opens.
// False (after a message) on a bad value.
bool applyR2(const QCommandLineParser& parser, const Options& o, fieldcal::ui::MainWindow& window) {
  if (!parser.isSet(o.r2)) return true;
  const QString v = parser.value(o.r2);
  bool isNumber = false;
  const double r2 = v.toDouble(&isNumber);
  fieldcal::ui::Document* doc = window.document();
  if (isNumber && r2 > 0.0) {
    doc->setR2(r2, false);
  } else if (v == QLatin1String("model")) {
    doc->selectModel(false);
  } else if (auto m = fieldcal::parseR2Method(v.toStdString())) {
    // R^2 by tracks needs the tracks, which open with the snapshot: chosen after it.
    if (*m != fieldcal::R2Method::Tracks) doc->selectR2(*m, false);
  } else {
    std::fprintf(stderr, "fieldcal: --r2 expects a positive number or franke, loocv, tracks, auto, model (got '%s')\n",
                 v.toLocal8Bit().constData());
    return false;
  }
  return true;
}

// The files on the command line, else the last session (interactive only), else a sample
// site; then --compare. False when one cannot be opened (it was reported).
bool openInitialFiles(const QStringList& args, const QCommandLineParser& parser, const Options& o,
                      fieldcal::ui::MainWindow& window, bool headless) {
  bool ok = true;
  if (!args.isEmpty()) {
    ok = window.openSnapshotFile(args[0], args.size() < 2);
    if (ok && args.size() == 2) ok = window.openTracksFile(args[1]);
  } else if (!headless && !parser.isSet(o.sample) && window.restoreSession()) {
    // The last session (saved continuously, so also after a crash or kill).
  } else {
    const QString site = parser.isSet(o.sample) ? parser.value(o.sample) : QStringLiteral("ac");
    // Interactive without bundled data (a bare install): start empty rather than with an
    // error dialog; the status bar says how to open a snapshot.
    if (headless || parser.isSet(o.sample) || !fieldcal::ui::findSampleSite(site).isEmpty())
      ok = window.openSample(site);
  }
  if (ok && parser.isSet(o.compare)) ok = window.openComparisonFile(parser.value(o.compare));
  return ok;
}

// --r2 tracks, once the tracks are open.
bool applyTracksR2(const QCommandLineParser& parser, const Options& o, fieldcal::ui::MainWindow& window) {
  if (!parser.isSet(o.r2) || parser.value(o.r2) != QLatin1String("tracks")) return true;
  if (!window.document()->tracks()) {
    std::fprintf(stderr, "fieldcal: --r2 tracks needs a tracks file (TRACKS.csv or tracks.csv beside the snapshot)\n");
    return false;
  }
  window.document()->selectR2(fieldcal::R2Method::Tracks, false);
  return true;
}

// --hide or --show (`name`): comma-separated layer keys.
bool applyLayers(const QCommandLineParser& parser, const QCommandLineOption& option, const char* name,
                 bool visible, fieldcal::ui::MainWindow& window) {
  if (!parser.isSet(option)) return true;
  for (const QString& layer : parser.value(option).split(QLatin1Char(','), Qt::SkipEmptyParts)) {
    if (!window.setLayerByName(layer.trimmed(), visible)) {
      std::fprintf(stderr, "fieldcal: %s: unknown layer '%s'\n", name, layer.toLocal8Bit().constData());
      return false;
    }
  }
  return true;
}

// --slice AXIS[:FRACTION].
bool applySlice(const QCommandLineParser& parser, const Options& o, fieldcal::ui::MainWindow& window) {
  if (!parser.isSet(o.slice)) return true;
  const QStringList parts = parser.value(o.slice).split(QLatin1Char(':'));
  const int axis = QStringLiteral("xyz").indexOf(parts[0].trimmed().toLower());
  bool isNumber = parts.size() < 2;
  const double fraction = parts.size() < 2 ? 0.5 : parts[1].toDouble(&isNumber);
  if (parts[0].trimmed().size() != 1 || axis < 0 || parts.size() > 2 || !isNumber || !(fraction >= 0.0 && fraction <= 1.0)) {
    std::fprintf(stderr, "fieldcal: --slice expects AXIS[:FRACTION] with AXIS x, y or z and FRACTION in 0..1 (got '%s')\n",
                 parser.value(o.slice).toLocal8Bit().constData());
    return false;
  }
  window.document()->setTrustSlice(axis, fraction);
  return true;
}

// --pick INDEX.
bool applyPick(const QCommandLineParser& parser, const Options& o, fieldcal::ui::MainWindow& window) {
  if (!parser.isSet(o.pick)) return true;
  bool isInt = false;
  const int node = parser.value(o.pick).toInt(&isInt);
  if (!isInt || !window.pickNode(node)) {
    std::fprintf(stderr, "fieldcal: --pick: no node '%s'\n", parser.value(o.pick).toLocal8Bit().constData());
    return false;
  }
  return true;
}

// The options that need the opened files, in this order; false at the first bad one.
bool applyOptionsAfterOpening(const QCommandLineParser& parser, const Options& o, fieldcal::ui::MainWindow& window) {
  return applyTracksR2(parser, o, window) && applyLayers(parser, o.hide, "--hide", false, window) &&
         applyLayers(parser, o.show, "--show", true, window) && applySlice(parser, o, window) &&
         applyPick(parser, o, window);
}

// --screenshot: the whole window at --size once every fit and scan has finished; 0 when
// written, 1 when not.
int writeScreenshot(fieldcal::ui::MainWindow& window, const QCommandLineParser& parser, const Options& o) {
  const QStringList wh = parser.value(o.size).split(QLatin1Char('x'));
  const int w = wh.size() == 2 ? wh[0].toInt() : 1280, h = wh.size() == 2 ? wh[1].toInt() : 860;
  window.resize(w > 0 ? w : 1280, h > 0 ? h : 860);
  window.show();
  window.document()->waitForIdle(60000);
  // Let layouts settle and the GL view paint once at its final size.
  for (int i = 0; i < 5; ++i) {
    QApplication::processEvents();
    QTimer t;
    t.start(20);
    while (t.isActive() && t.remainingTime() > 0) QApplication::processEvents(QEventLoop::AllEvents, 5);
  }
  if (!window.exportWindowScreenshot(parser.value(o.screenshot))) return 1;
  std::printf("%s\n", parser.value(o.screenshot).toLocal8Bit().constData());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt;
  if (wantsHelpOrVersion(argc, argv)) return printHelpOrVersion(argc, argv, opt);
  if (!haveDisplay()) return reportNoDisplay();

  // VTK needs its OpenGL format set before the QApplication exists.
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  nameApplication();
  QCommandLineParser parser;
  configure(parser, opt);
  parser.process(app);
  const QStringList args = parser.positionalArguments();
  if (args.size() > 2) {
    std::fprintf(stderr, "fieldcal: too many files (expected SNAPSHOT.csv [TRACKS.csv])\n");
    return 2;
  }
  const bool headless = parser.isSet(opt.screenshot);

  fieldcal::ui::MainWindow window;
  setUpWindow(window, headless);
  if (!applyR2(parser, opt, window)) return 2;
  const bool ok = openInitialFiles(args, parser, opt, window, headless);
  // The options that need the files, once they opened; a bad one exits, interactive too.
  if (ok && !applyOptionsAfterOpening(parser, opt, window)) return 2;
  if (!headless) {
    window.show();
    return app.exec();
  }
  if (!ok) return 2;
  return writeScreenshot(window, parser, opt);
}
