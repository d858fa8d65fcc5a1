// fieldcal — the desktop application.
//   fieldcal [SNAPSHOT.csv [TRACKS.csv]] [--compare B.csv] [model options] [--show/--hide LAYERS]
//            [--screenshot OUT.png | --export-calibration OUT.json]
// With no snapshot it restores the last session (else opens the bundled sample site). The
// model options are fieldcal-cli fit's (options.h, core model_options.h), applied on top
// of the model the app remembers. Two headless jobs (headless.h) write one file and exit:
// 0 on success, 1 when the file cannot be written, 2 when an input file or option cannot
// be used. --screenshot renders the window (run it under xvfb-run without a display) and
// neither reads nor writes the user's settings; --export-calibration writes the calibration
// File > Export Calibration would write, reading the settings and the last session as the
// app's start does but never writing them, and needs no display.
#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <optional>

#include "document.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/base/memory_policy.h"
#include "fieldcal/version.h"
#include "headless.h"
#include "main_window.h"
#include "options.h"
#include "sample_data.h"
#include "startup_model.h"

namespace {

using fieldcal::gui::Options;
using fieldcal::ui::MainWindow;

// How this run ends: the window's event loop, or one file written.
enum class Mode { Interactive, Screenshot, ExportCalibration };

bool hasArgument(int argc, char** argv, std::initializer_list<const char*> names) {
  for (int i = 1; i < argc; ++i)
    for (const char* n : names)
      if (std::strcmp(argv[i], n) == 0 ||
          (std::strncmp(argv[i], n, std::strlen(n)) == 0 && argv[i][std::strlen(n)] == '='))
        return true;
  return false;
}

bool wantsHelpOrVersion(int argc, char** argv) {
  return hasArgument(argc, argv, {"-h", "--help", "-?", "--help-all", "-v", "--version"});
}

bool haveDisplay() {
  return !qEnvironmentVariableIsEmpty("DISPLAY") || !qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY") ||
         !qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM");
}

// Every byte printed on stdout (the help, the version, the path a headless run wrote) must
// have arrived: a full disk or a closed stdout is exit status 1 with the reason, as in
// fieldcal-cli. A reader gone (EPIPE) is quiet.
int finishStdout(int code, int writeErrno = 0) {
  const int closed = fieldcal::closeStandardOutput();
  const int e = writeErrno ? writeErrno : closed;  // the first failure's reason, if known
  if (!e || e == EPIPE) return code;
  std::fprintf(stderr, "fieldcal: write error on standard output: %s\n", std::strerror(e));
  return code == 0 ? 1 : code;
}

// --help and --version need no display: a core application prints them and exits. They
// are printed here rather than by QCommandLineParser::process, which exits with status 0
// whether or not the text was written; --help-all (which adds Qt's own options, a text
// QCommandLineParser does not expose) is still left to it.
int printHelpOrVersion(int& argc, char** argv, const Options& o) {
  QCoreApplication app(argc, argv);
  QCoreApplication::setApplicationName(QStringLiteral("fieldcal"));
  QCoreApplication::setApplicationVersion(QString::fromLatin1(fieldcal::kVersion));
  QCommandLineParser parser;
  fieldcal::gui::configure(parser, o);
  if (hasArgument(argc, argv, {"--help-all"})) parser.process(app);  // prints and exits
  if (!parser.parse(app.arguments())) {
    std::fprintf(stderr, "fieldcal: %s\n", parser.errorText().toLocal8Bit().constData());
    return 2;
  }
  errno = 0;
  const int put = parser.isSet(QStringLiteral("help"))
                      ? std::fputs(parser.helpText().toLocal8Bit().constData(), stdout)
                      : std::printf("fieldcal %s\n", fieldcal::kVersion);
  return finishStdout(0, put < 0 ? errno : 0);  // stdio may have flushed (and failed) midway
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

// Both headless jobs open no dialog and never write the user's settings; the export reads
// them (the model the app remembers, the last session) as the interactive start does.
void setUpWindow(MainWindow& window, Mode mode) {
  window.setInteractive(mode == Mode::Interactive);
  window.setPersistSettings(mode == Mode::Interactive);
  if (mode != Mode::Screenshot) window.restoreSettings();
}

// The files on the command line, else the last session (not for --screenshot), else a
// sample site; then --compare. False when one cannot be opened (it was reported).
bool openInitialFiles(const QStringList& args, const QCommandLineParser& parser, const Options& o,
                      MainWindow& window, Mode mode) {
  bool ok = true;
  if (!args.isEmpty()) {
    ok = window.openSnapshotFile(args[0], args.size() < 2);
    if (ok && args.size() == 2) ok = window.openTracksFile(args[1]);
  } else if (mode != Mode::Screenshot && !parser.isSet(o.sample) && window.restoreSession()) {
    // The last session (saved continuously, so also after a crash or kill).
  } else {
    const QString site = parser.isSet(o.sample) ? parser.value(o.sample) : QStringLiteral("ac");
    // Interactive without bundled data (a bare install): start empty rather than with an
    // error dialog; the status bar says how to open a snapshot.
    if (mode != Mode::Interactive || parser.isSet(o.sample) || !fieldcal::ui::findSampleSite(site).isEmpty())
      ok = window.openSample(site);
  }
  if (ok && parser.isSet(o.compare)) ok = window.openComparisonFile(parser.value(o.compare));
  return ok;
}

// --hide or --show (`name`): comma-separated layer keys.
bool applyLayers(const QCommandLineParser& parser, const QCommandLineOption& option, const char* name,
                 bool visible, MainWindow& window) {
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
bool applySlice(const QCommandLineParser& parser, const Options& o, MainWindow& window) {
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
bool applyPick(const QCommandLineParser& parser, const Options& o, MainWindow& window) {
  if (!parser.isSet(o.pick)) return true;
  bool isInt = false;
  const int node = parser.value(o.pick).toInt(&isInt);
  if (!isInt || !window.pickNode(node)) {
    std::fprintf(stderr, "fieldcal: --pick: no node '%s'\n", parser.value(o.pick).toLocal8Bit().constData());
    return false;
  }
  return true;
}

// --tab plots|nodes.
bool applyTab(const QCommandLineParser& parser, const Options& o, MainWindow& window) {
  if (!parser.isSet(o.tab)) return true;
  if (!window.showBottomTab(parser.value(o.tab))) {
    std::fprintf(stderr, "fieldcal: --tab expects plots or nodes (got '%s')\n", parser.value(o.tab).toLocal8Bit().constData());
    return false;
  }
  return true;
}

// The options that need the opened files, in this order; false at the first bad one.
bool applyOptionsAfterOpening(const QCommandLineParser& parser, const Options& o,
                              const fieldcal::gui::ModelRequest& model, MainWindow& window) {
  return fieldcal::gui::applyModelRequestAfterOpening(model, *window.document()) &&
         applyLayers(parser, o.hide, "--hide", false, window) && applyLayers(parser, o.show, "--show", true, window) &&
         applySlice(parser, o, window) && applyPick(parser, o, window) && applyTab(parser, o, window);
}

// The mode, or nullopt (after a message) for a command line that asks for two jobs.
std::optional<Mode> modeOf(const QCommandLineParser& parser, const Options& o) {
  const bool shot = parser.isSet(o.screenshot), cal = parser.isSet(o.exportCalibration);
  if (shot && cal) {
    std::fprintf(stderr, "fieldcal: --screenshot and --export-calibration are two runs: give one\n");
    return std::nullopt;
  }
  return shot ? Mode::Screenshot : cal ? Mode::ExportCalibration : Mode::Interactive;
}

}  // namespace

int main(int argc, char** argv) {
  fieldcal::keepFreedMemoryForReuse();  // fits reuse their big matrices (memory_policy.h)
  fieldcal::occupyClosedStandardDescriptors();  // before Qt opens its own descriptors
  // SIGINT, SIGTERM, SIGHUP remove an export's temporary file before the process dies, as
  // in fieldcal-cli (io_util.h); the app installs no handlers of its own for them.
  fieldcal::removeTemporariesOnSignal();
  const Options opt;
  if (wantsHelpOrVersion(argc, argv)) return printHelpOrVersion(argc, argv, opt);
  if (!haveDisplay()) {
    // The export shows no window: Qt's offscreen platform serves it without a display.
    if (!hasArgument(argc, argv, {"--export-calibration"})) return reportNoDisplay();
    qputenv("QT_QPA_PLATFORM", "offscreen");
  }

  // VTK needs its OpenGL format set before the QApplication exists.
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  nameApplication();
  QCommandLineParser parser;
  fieldcal::gui::configure(parser, opt);
  parser.process(app);
  const QStringList args = parser.positionalArguments();
  if (args.size() > 2) {
    std::fprintf(stderr, "fieldcal: too many files (expected SNAPSHOT.csv [TRACKS.csv])\n");
    return 2;
  }
  const std::optional<Mode> mode = modeOf(parser, opt);
  const fieldcal::gui::ModelRequest model = fieldcal::gui::modelRequest(parser, opt);
  if (!mode || !fieldcal::gui::checkModelRequest(model)) return 2;

  MainWindow window;
  setUpWindow(window, *mode);
  fieldcal::gui::applyModelRequestBeforeOpening(model, *window.document());
  const bool ok = openInitialFiles(args, parser, opt, window, *mode);
  // The options that need the files, once they opened; a bad one exits, interactive too.
  if (ok && !applyOptionsAfterOpening(parser, opt, model, window)) return 2;
  switch (*mode) {
    case Mode::Interactive:
      window.show();
      return app.exec();
    case Mode::Screenshot:
      return finishStdout(ok ? fieldcal::gui::writeScreenshot(window, parser.value(opt.size), parser.value(opt.screenshot)) : 2);
    case Mode::ExportCalibration:
      return finishStdout(ok ? fieldcal::gui::writeCalibration(window, parser.value(opt.exportCalibration)) : 2);
  }
  return 2;
}
