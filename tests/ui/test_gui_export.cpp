// Issue 13, "scriptable, so the app can be checked": the real `fieldcal` executable with
// --export-calibration and fieldcal-cli fit's model options writes what `fieldcal-cli fit`
// writes for the same options; a restart with no files exports the calibration of the last
// session; bad options and inputs exit 2 with the CLI's message, an unwritable output
// exits 1 and leaves no partial file. Every run of the app has its own XDG_CONFIG_HOME, so
// the settings it reads are the test's and the settings it must not write can be checked.
//
// Compared fields: every field of the calibration file. Only provenance.created (the time
// of the fit, FORMATS.md) legitimately differs between two runs; the comparisons without
// SOURCE_DATE_EPOCH exclude it and nothing else (both tools record the same source_file
// name, source_sha256 and tool_version "fieldcal X.Y.Z"), and with SOURCE_DATE_EPOCH set
// the files must be byte-identical.
#include <QtTest>

#include <QApplication>
#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QSettings>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QVTKOpenGLNativeWidget.h>
#include <sys/stat.h>

#include <vector>

#include "document.h"
#include "fieldcal/io/calibration.h"
#include "main_window.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;

namespace {

const char* const kEpoch = "1700000000";

QString sampleSnapshot() { return test::sampleFile("ac/snapshot.csv"); }

QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

struct Run {
  int exitCode = -1;
  QByteArray out, err;
};

// Runs `exe` with the settings in `configHome` (XDG_CONFIG_HOME); with `epoch` the
// creation time is SOURCE_DATE_EPOCH's, without it the clock's. `shellPrefix` runs it
// under sh with that prefix (e.g. a file-size limit).
Run run(const QString& exe, const QStringList& args, const QString& configHome, bool epoch,
        const QString& shellPrefix = QString()) {
  QProcess p;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert(QStringLiteral("XDG_CONFIG_HOME"), configHome);
  if (epoch) env.insert(QStringLiteral("SOURCE_DATE_EPOCH"), QString::fromLatin1(kEpoch));
  else env.remove(QStringLiteral("SOURCE_DATE_EPOCH"));
  p.setProcessEnvironment(env);
  if (shellPrefix.isEmpty()) {
    p.start(exe, args);
  } else {
    env.insert(QStringLiteral("FIELDCAL_TEST_EXE"), exe);
    p.setProcessEnvironment(env);
    p.start(QStringLiteral("/bin/sh"), QStringList{QStringLiteral("-c"), shellPrefix + QStringLiteral(" exec \"$FIELDCAL_TEST_EXE\" \"$@\""),
                                                   QStringLiteral("sh")} + args);
  }
  Run r;
  if (!p.waitForFinished(120000)) {
    p.kill();
    p.waitForFinished();
    return r;
  }
  r.exitCode = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  r.out = p.readAllStandardOutput();
  r.err = p.readAllStandardError();
  return r;
}

// `fieldcal ARGS --export-calibration OUT` with its own settings.
Run exportFromApp(const QStringList& args, const QString& out, const QString& configHome, bool epoch) {
  return run(QStringLiteral(FIELDCAL_GUI_EXE), args + QStringList{QStringLiteral("--export-calibration"), out},
             configHome, epoch);
}

// `fieldcal-cli fit SNAPSHOT -o OUT ARGS`.
Run fitWithCli(const QString& snapshot, const QStringList& args, const QString& out, const QString& configHome, bool epoch) {
  return run(QStringLiteral(FIELDCAL_CLI_EXE), QStringList{QStringLiteral("fit"), snapshot, QStringLiteral("-o"), out} + args,
             configHome, epoch);
}

// The calibration file as JSON without the fields that legitimately differ between two
// runs (see the top of this file).
QJsonObject comparable(const QString& path) {
  QJsonObject cal = QJsonDocument::fromJson(readAll(path)).object();
  QJsonObject provenance = cal.value(QStringLiteral("provenance")).toObject();
  provenance.remove(QStringLiteral("created"));
  cal.insert(QStringLiteral("provenance"), provenance);
  return cal;
}

// The keys of two JSON objects whose values differ (for the failure message).
QStringList differingKeys(const QJsonObject& a, const QJsonObject& b) {
  QStringList keys;
  for (const QString& k : a.keys() + b.keys())
    if (a.value(k) != b.value(k) && !keys.contains(k)) keys << k;
  return keys;
}

// The app's settings file below `configHome` (QSettings, organisation and application
// "fieldcal"), as the real app reads and writes it.
QString settingsFile(const QString& configHome) { return configHome + QStringLiteral("/fieldcal/fieldcal.conf"); }

struct ExportCase {
  const char* name;
  QStringList appArgs;  // fieldcal's options
  QStringList cliArgs;  // the same request to fieldcal-cli fit
};

std::vector<ExportCase> exportCases() {
  const QString tracks = test::sampleFile("ac/tracks.csv");
  return {
      {"default", {}, {}},
      {"--kernel hmq", {"--kernel", "hmq"}, {"--kernel", "hmq"}},
      {"--kernel hmq --r2 loocv --poly constant", {"--kernel", "hmq", "--r2", "loocv", "--poly", "constant"},
       {"--kernel", "hmq", "--r2", "loocv", "--poly", "constant"}},
      {"--smoothing 10", {"--smoothing", "10"}, {"--smoothing", "10"}},
      {"--kernel mq --mu 1.5 --target position --r2 900", {"--kernel", "mq", "--mu", "1.5", "--target", "position", "--r2", "900"},
       {"--kernel", "mq", "--mu", "1.5", "--target", "position", "--r2", "900"}},
      {"--model affine", {"--model", "affine"}, {"--model", "affine"}},
      {"--selection-rule 1se --folds 5 --fold-seed 7", {"--selection-rule", "1se", "--folds", "5", "--fold-seed", "7"},
       {"--selection-rule", "1se", "--folds", "5", "--fold-seed", "7"}},
      // The app opens tracks.csv beside the snapshot; the CLI is given it.
      {"--r2 tracks", {"--r2", "tracks"}, {"--r2", "tracks", "--tracks", tracks}},
  };
}

}  // namespace

class TestGuiExport : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    if (!QFileInfo::exists(sampleSnapshot())) QSKIP("bundled sample not present");
  }

  // 1. The default export is the CLI's default fit, and the run writes no settings.
  void defaultExportIsTheClisFit() {
    QTemporaryDir dir, appConfig, cliConfig;
    const QString a = dir.filePath(QStringLiteral("a.json")), b = dir.filePath(QStringLiteral("b.json"));
    const Run app = exportFromApp({sampleSnapshot()}, a, appConfig.path(), false);
    QVERIFY2(app.exitCode == 0, app.err.constData());
    QCOMPARE(app.out.trimmed(), a.toLocal8Bit());
    const Run cli = fitWithCli(sampleSnapshot(), {}, b, cliConfig.path(), false);
    QVERIFY2(cli.exitCode == 0, cli.err.constData());
    const QJsonObject ja = comparable(a), jb = comparable(b);
    QVERIFY(!ja.isEmpty());
    QVERIFY2(ja == jb, qPrintable(differingKeys(ja, jb).join(QStringLiteral(", "))));
    // What was left out is there in both: the time of each fit.
    for (const QString& f : {a, b})
      QVERIFY(!QJsonDocument::fromJson(readAll(f))["provenance"]["created"].toString().isEmpty());
    // Read, never written.
    QVERIFY2(QDir(appConfig.path()).isEmpty(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden),
             qPrintable(QDir(appConfig.path()).entryList(QDir::AllEntries | QDir::NoDotAndDotDot).join(QLatin1Char(' '))));
  }

  // 2. Each model option means what it means to fieldcal-cli fit: the same file, byte for
  // byte with SOURCE_DATE_EPOCH.
  void modelOptionsExportTheClisFit_data() {
    QTest::addColumn<int>("index");
    const std::vector<ExportCase> cases = exportCases();
    for (std::size_t i = 0; i < cases.size(); ++i) QTest::newRow(cases[i].name) << static_cast<int>(i);
  }

  void modelOptionsExportTheClisFit() {
    QFETCH(int, index);
    const ExportCase c = exportCases()[static_cast<std::size_t>(index)];
    QTemporaryDir dir, appConfig, cliConfig;
    const QString a = dir.filePath(QStringLiteral("a.json")), b = dir.filePath(QStringLiteral("b.json"));
    const Run app = exportFromApp(QStringList{sampleSnapshot()} + c.appArgs, a, appConfig.path(), true);
    QVERIFY2(app.exitCode == 0, app.err.constData());
    const Run cli = fitWithCli(sampleSnapshot(), c.cliArgs, b, cliConfig.path(), true);
    QVERIFY2(cli.exitCode == 0, cli.err.constData());
    const QJsonObject ja = comparable(a), jb = comparable(b);
    QVERIFY(!ja.isEmpty());
    QVERIFY2(ja == jb, qPrintable(differingKeys(ja, jb).join(QStringLiteral(", "))));
    QCOMPARE(readAll(a), readAll(b));
  }

  // 3. A restart exports the same calibration: a session run in this process (settings
  // persisted, R^2 set by hand, exported, closed), then `fieldcal --export-calibration`
  // with no files and the same settings restores it; and reads the settings without
  // writing them.
  void restartExportsTheSameCalibration() {
    QTemporaryDir dir, config;
    useSettingsIn(config.path());
    const QString first = dir.filePath(QStringLiteral("first.json")), again = dir.filePath(QStringLiteral("again.json"));
    {
      MainWindow w;
      w.setInteractive(false);
      w.setPersistSettings(true);
      w.restoreSettings();
      w.show();
      QVERIFY(w.openSnapshotFile(sampleSnapshot(), true));
      QVERIFY(w.document()->waitForIdle(60000));
      // As the user would: the kernel in the model box, then R^2 on the slider.
      w.document()->setKernel(Kernel::hmq());
      QVERIFY(w.document()->waitForIdle(60000));
      w.document()->setR2(1234.5);
      QVERIFY(w.document()->waitForIdle(60000));
      QString error;
      QVERIFY2(w.document()->exportCalibration(first, &error), qPrintable(error));
      QVERIFY(w.close());  // saves the settings and the session
    }
    const QByteArray settings = readAll(settingsFile(config.path()));
    QVERIFY(!settings.isEmpty());
    const Run app = exportFromApp({}, again, config.path(), true);
    QVERIFY2(app.exitCode == 0, app.err.constData());
    QCOMPARE(readAll(again), readAll(first));
    QCOMPARE(readCalibrationFile(again.toStdString()).spec.r2.value, 1234.5);
    QVERIFY(readCalibrationFile(again.toStdString()).spec.r2.fixed());
    QCOMPARE(readAll(settingsFile(config.path())), settings);

    // The model options go on top of the restored session, as the app's controls edit it:
    // `--poly constant` is the tail fixed in the model box of that session.
    const QString onTop = dir.filePath(QStringLiteral("on-top.json")), edited = dir.filePath(QStringLiteral("edited.json"));
    const Run poly = exportFromApp({QStringLiteral("--poly"), QStringLiteral("constant")}, onTop, config.path(), true);
    QVERIFY2(poly.exitCode == 0, poly.err.constData());
    QCOMPARE(readAll(settingsFile(config.path())), settings);
    {
      MainWindow w;
      w.setInteractive(false);
      w.setPersistSettings(false);
      w.restoreSettings();
      QVERIFY(w.restoreSession());
      QVERIFY(w.document()->waitForIdle(60000));
      w.document()->setTail(PolyTail::Constant);
      QVERIFY(w.document()->waitForIdle(60000));
      QString error;
      QVERIFY2(w.document()->exportCalibration(edited, &error), qPrintable(error));
    }
    const Calibration cal = readCalibrationFile(onTop.toStdString());
    QCOMPARE(cal.spec.tail.value, PolyTail::Constant);
    QVERIFY(cal.spec.tail.fixed());
    QVERIFY(cal.spec.kernel.fixed() && cal.spec.r2.fixed());  // the session's, kept
    QCOMPARE(cal.spec.r2.value, 1234.5);
    QCOMPARE(readAll(onTop), readAll(edited));
  }

  // 3'. After a crash (the window destroyed without closing), the last session's
  // unexported choice is what the menu would export: --export-calibration writes it too.
  void aCrashedSessionExportsItsUnsavedChoice() {
    QTemporaryDir dir, config;
    useSettingsIn(config.path());
    const QString expected = dir.filePath(QStringLiteral("expected.json")), again = dir.filePath(QStringLiteral("again.json"));
    {
      MainWindow w;
      w.setInteractive(false);
      w.setPersistSettings(true);
      w.restoreSettings();
      w.show();
      QVERIFY(w.openSnapshotFile(sampleSnapshot(), true));
      QVERIFY(w.document()->waitForIdle(60000));
      w.document()->setR2(2345.5);
      QVERIFY(w.document()->waitForIdle(60000));
      QVERIFY(w.document()->isModified());
      // What File > Export Calibration would write now, without exporting (which would
      // commit the choice).
      QString error;
      const std::optional<Calibration> cal = w.document()->makeCurrentCalibration(&error);
      QVERIFY2(cal, qPrintable(error));
      writeCalibrationFile(*cal, expected.toStdString());
      QTest::qWait(1500);  // the debounced save of the session
    }
    const Run app = exportFromApp({}, again, config.path(), true);
    QVERIFY2(app.exitCode == 0, app.err.constData());
    QCOMPARE(readAll(again), readAll(expected));
  }

  // 4. Bad options exit 2 with the CLI's message and write nothing.
  void badOptionsExitTwoWithTheClisMessage_data() {
    QTest::addColumn<QStringList>("args");
    QTest::newRow("--kernel gauss") << QStringList{"--kernel", "gauss"};
    QTest::newRow("--poly cubic") << QStringList{"--poly", "cubic"};
    QTest::newRow("--r2 -5") << QStringList{"--r2", "-5"};
    QTest::newRow("--mu x") << QStringList{"--mu", "x"};
    QTest::newRow("--smoothing -1") << QStringList{"--smoothing", "-1"};
    QTest::newRow("--target true") << QStringList{"--target", "true"};
    QTest::newRow("--model none --kernel hmq") << QStringList{"--model", "none", "--kernel", "hmq"};
    QTest::newRow("--folds 1") << QStringList{"--folds", "1"};
  }

  void badOptionsExitTwoWithTheClisMessage() {
    QFETCH(QStringList, args);
    QTemporaryDir dir, config;
    const QString out = dir.filePath(QStringLiteral("out.json"));
    const Run cli = fitWithCli(sampleSnapshot(), args, out, config.path(), false);
    QCOMPARE(cli.exitCode, 2);
    // "fieldcal-cli fit: MESSAGE" then the usage text.
    const QByteArray message = cli.err.split('\n').first().mid(int(qstrlen("fieldcal-cli fit: ")));
    QVERIFY(!message.isEmpty());
    const Run app = exportFromApp(QStringList{sampleSnapshot()} + args, out, config.path(), false);
    QCOMPARE(app.exitCode, 2);
    // The same words, as the app's one line on stderr (Qt may add its own warnings).
    QVERIFY2(app.err.split('\n').contains(QByteArray("fieldcal: ") + message), app.err.constData());
    QVERIFY(!QFileInfo::exists(out));
  }

  void badInputsExitTwo() {
    QTemporaryDir dir, config;
    const QString out = dir.filePath(QStringLiteral("out.json"));
    // A snapshot that does not parse: the message names file and line.
    Run r = exportFromApp({test::dataFile("bad.csv")}, out, config.path(), false);
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("bad.csv:4"), r.err.constData());
    // --r2 tracks without tracks (the measured desk set has none).
    r = exportFromApp({test::sampleFile("measured/fob-desk-left/snapshot.csv"), QStringLiteral("--r2"), QStringLiteral("tracks")},
                      out, config.path(), false);
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("--r2 tracks needs a tracks file"), r.err.constData());
    // Two jobs at once.
    r = exportFromApp({sampleSnapshot(), QStringLiteral("--screenshot"), dir.filePath(QStringLiteral("x.png"))}, out,
                      config.path(), false);
    QCOMPARE(r.exitCode, 2);
    QVERIFY(!QFileInfo::exists(out));
    QVERIFY(QDir(config.path()).isEmpty(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden));
  }

  // 4'. An output that cannot be written exits 1 and leaves no partial file. (/dev/full
  // does not apply: the file is written beside its target and renamed over it, so the
  // target's directory decides, not the target.)
  void unwritableOutputExitsOne() {
    QTemporaryDir dir, config;
    // In a missing directory, and below a regular file.
    const QString missing = dir.filePath(QStringLiteral("no/such/dir/cal.json"));
    Run r = exportFromApp({sampleSnapshot()}, missing, config.path(), false);
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("cannot export the calibration"), r.err.constData());
    QVERIFY(!QFileInfo::exists(QFileInfo(missing).absolutePath()));
    QFile plain(dir.filePath(QStringLiteral("plain")));
    QVERIFY(plain.open(QIODevice::WriteOnly));
    plain.close();
    r = exportFromApp({sampleSnapshot()}, plain.fileName() + QStringLiteral("/cal.json"), config.path(), false);
    QCOMPARE(r.exitCode, 1);

    // A full disk (a file-size limit below the calibration's size, SIGXFSZ ignored so that
    // the write fails with EFBIG): the existing file is left as it was, no temporary stays.
    const QString existing = dir.filePath(QStringLiteral("cal.json"));
    QFile old(existing);
    QVERIFY(old.open(QIODevice::WriteOnly));
    old.write("previous calibration\n");
    old.close();
    r = run(QStringLiteral(FIELDCAL_GUI_EXE), {sampleSnapshot(), QStringLiteral("--export-calibration"), existing},
            config.path(), false, QStringLiteral("trap '' XFSZ; ulimit -f 16;"));
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("cannot export the calibration"), r.err.constData());
    QCOMPARE(readAll(existing), QByteArray("previous calibration\n"));
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden), (QStringList{QStringLiteral("cal.json"), QStringLiteral("plain")}));
  }

  // 4'''. What the app prints on stdout must arrive: --help, --version and the path a
  // headless export wrote, to a full disk or a closed stdout, exit 1 with the reason (they
  // exited 0: QCommandLineParser and printf ignored the failure).
  void stdoutWriteErrorsExitOne() {
    QTemporaryDir dir, config;
    const QString out = dir.filePath(QStringLiteral("cal.json"));
    struct Case {
      QStringList args;
      QString shell;
      QByteArray says;
    };
    const Case cases[] = {
        {{QStringLiteral("--help")}, QStringLiteral("exec >/dev/full;"), "write error on standard output: No space left on device"},
        {{QStringLiteral("--version")}, QStringLiteral("exec >/dev/full;"), "write error on standard output: No space left on device"},
        {{QStringLiteral("--version")}, QStringLiteral("exec >&-;"), "write error on standard output: Bad file descriptor"},
        {{sampleSnapshot(), QStringLiteral("--export-calibration"), out}, QStringLiteral("exec >/dev/full;"),
         "write error on standard output: No space left on device"},
    };
    for (const Case& c : cases) {
      const Run r = run(QStringLiteral(FIELDCAL_GUI_EXE), c.args, config.path(), false, c.shell);
      QCOMPARE(r.exitCode, 1);
      QVERIFY2(r.err.contains(c.says), (c.args.join(QLatin1Char(' ')) + QStringLiteral(": ") + QString::fromUtf8(r.err)).toUtf8().constData());
    }
    const Run ok = run(QStringLiteral(FIELDCAL_GUI_EXE), {QStringLiteral("--version")}, config.path(), false);
    QCOMPARE(ok.exitCode, 0);
    QVERIFY2(ok.out.startsWith("fieldcal "), ok.out.constData());
  }

  // 4''. A FIFO, a device or a symbolic link as the output is refused, not replaced: the
  // calibration export and the screenshot both go through core's atomic writer (the
  // screenshot went through QSaveFile, which renamed its temporary over a FIFO).
  void specialOutputsAreRefused() {
    QTemporaryDir dir, config;
    const QString fifo = dir.filePath(QStringLiteral("fifo"));
    QVERIFY(::mkfifo(QFile::encodeName(fifo).constData(), 0644) == 0);
    const QString target = dir.filePath(QStringLiteral("target.png"));
    QFile t(target);
    QVERIFY(t.open(QIODevice::WriteOnly));
    t.write("keep\n");
    t.close();
    const QString link = dir.filePath(QStringLiteral("link.png"));
    QVERIFY(QFile::link(target, link));
    struct Case {
      QString option, path;
      QByteArray says;
    };
    const Case cases[] = {
        {QStringLiteral("--export-calibration"), fifo, "is a FIFO (named pipe), not a regular file"},
        {QStringLiteral("--screenshot"), fifo, "is a FIFO (named pipe), not a regular file"},
        {QStringLiteral("--screenshot"), link, "is a symbolic link to"},
        {QStringLiteral("--screenshot"), QStringLiteral("/dev/null"), "is a character device"},
    };
    for (const Case& c : cases) {
      const Run r = run(QStringLiteral(FIELDCAL_GUI_EXE), {sampleSnapshot(), c.option, c.path}, config.path(), false);
      QCOMPARE(r.exitCode, 1);
      QVERIFY2(r.err.contains(c.says), (c.option + QLatin1Char(' ') + c.path + QStringLiteral(": ") + QString::fromUtf8(r.err)).toUtf8().constData());
    }
    struct stat st {};
    QVERIFY(::stat(QFile::encodeName(fifo).constData(), &st) == 0 && S_ISFIFO(st.st_mode));
    QCOMPARE(readAll(target), QByteArray("keep\n"));
    QVERIFY(QFileInfo(link).isSymLink());
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::System | QDir::Hidden),
             (QStringList{QStringLiteral("fifo"), QStringLiteral("link.png"), QStringLiteral("target.png")}));
  }

 private:
  // The settings of this process's windows in `configHome`, where the app run with
  // XDG_CONFIG_HOME=configHome finds them.
  static void useSettingsIn(const QString& configHome) {
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, configHome);
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, configHome);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  // The real app's names: the in-process session and the app share one settings file.
  QApplication::setOrganizationName(QStringLiteral("fieldcal"));
  QApplication::setApplicationName(QStringLiteral("fieldcal"));
  // The Document's provenance (core makeProvenance) reads it from this process.
  qputenv("SOURCE_DATE_EPOCH", kEpoch);
  TestGuiExport t;
  return QTest::qExec(&t, argc, argv);
}
#include "test_gui_export.moc"
