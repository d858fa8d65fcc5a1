// The desktop app and the command line make the same calibration: for the bundled AC
// site and the measured desk set, the default and each combination of fixed parts that
// `fieldcal-cli fit` offers is run through the real CLI and through the Document with the
// equivalent ModelSpec, and the two calibration files must be byte-identical
// (SOURCE_DATE_EPOCH makes the creation time the same).
#include <QtTest>

#include <QProcess>
#include <QTemporaryDir>

#include <functional>
#include <vector>

#include "document.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/model/model_spec.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;

namespace {

const char* const kEpoch = "1700000000";

struct CliCase {
  const char* name;
  const char* snapshot;  // below resources/samples
  QStringList args;      // fieldcal-cli fit options
  std::function<void(ModelSpec&)> edit;  // the same request, on recommendedSpec()
};

const std::vector<CliCase>& cases() {
  static const std::vector<CliCase> all = {
      {"ac default", "ac/snapshot.csv", {}, [](ModelSpec&) {}},
      {"ac --kernel hmq --r2 500", "ac/snapshot.csv", {"--kernel", "hmq", "--r2", "500"},
       [](ModelSpec& s) {
         s.kernel.fix(Kernel::hmq());
         s.r2.fix(500.0);
         s.method = R2Method::Fixed;
       }},
      {"ac --kernel r3", "ac/snapshot.csv", {"--kernel", "r3"}, [](ModelSpec& s) { s.kernel.fix(Kernel::polyharmonic(3)); }},
      {"ac --kernel hmq --target position --poly none --r2 loocv", "ac/snapshot.csv",
       {"--kernel", "hmq", "--target", "position", "--poly", "none", "--r2", "loocv"},
       [](ModelSpec& s) {
         s.kernel.fix(Kernel::hmq());
         s.target.fix(Target::Position);
         s.tail.fix(PolyTail::None);
         s.method = R2Method::Loocv;
       }},
      {"ac --r2 franke", "ac/snapshot.csv", {"--r2", "franke"}, [](ModelSpec& s) { s.method = R2Method::Franke; }},
      {"ac --model affine", "ac/snapshot.csv", {"--model", "affine"}, [](ModelSpec& s) { s.form.fix(ModelForm::Affine); }},
      {"ac --model none", "ac/snapshot.csv", {"--model", "none"}, [](ModelSpec& s) { s.form.fix(ModelForm::None); }},
      {"ac --smoothing 10", "ac/snapshot.csv", {"--smoothing", "10"}, [](ModelSpec& s) { s.smoothing.fix(10.0); }},
      {"ac --selection-rule 1se", "ac/snapshot.csv", {"--selection-rule", "1se"},
       [](ModelSpec& s) { s.rule = SelectionRule::OneStandardError; }},
      {"desk default", "measured/fob-desk-left/snapshot.csv", {}, [](ModelSpec&) {}},
      {"desk --poly plane", "measured/fob-desk-left/snapshot.csv", {"--poly", "plane"},
       [](ModelSpec& s) {
         s.tail.fix(PolyTail::Linear);
         s.tailInPlane = true;
       }},
      {"desk --kernel hmq --r2 500", "measured/fob-desk-left/snapshot.csv", {"--kernel", "hmq", "--r2", "500"},
       [](ModelSpec& s) {
         s.kernel.fix(Kernel::hmq());
         s.r2.fix(500.0);
         s.method = R2Method::Fixed;
       }},
      {"desk --kernel r3", "measured/fob-desk-left/snapshot.csv", {"--kernel", "r3"},
       [](ModelSpec& s) { s.kernel.fix(Kernel::polyharmonic(3)); }},
      {"desk --model affine", "measured/fob-desk-left/snapshot.csv", {"--model", "affine"},
       [](ModelSpec& s) { s.form.fix(ModelForm::Affine); }},
      {"desk --smoothing 10", "measured/fob-desk-left/snapshot.csv", {"--smoothing", "10"},
       [](ModelSpec& s) { s.smoothing.fix(10.0); }},
      {"freezer default (do no harm)", "measured/fob-freezer-right/snapshot.csv", {}, [](ModelSpec&) {}},
  };
  return all;
}

QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

// "line N: <cli> | <gui>" for the first line that differs.
QString firstDifference(const QByteArray& a, const QByteArray& b) {
  const QList<QByteArray> la = a.split('\n'), lb = b.split('\n');
  for (int i = 0; i < std::max(la.size(), lb.size()); ++i) {
    const QByteArray x = i < la.size() ? la[i] : QByteArray("<end of file>");
    const QByteArray y = i < lb.size() ? lb[i] : QByteArray("<end of file>");
    if (x != y)
      return QStringLiteral("line %1:\n  cli: %2\n  gui: %3").arg(i + 1).arg(QString::fromUtf8(x), QString::fromUtf8(y));
  }
  return QStringLiteral("no line differs");
}

}  // namespace

class TestCliIdentity : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    // The Document's provenance (core makeProvenance) reads it from this process.
    qputenv("SOURCE_DATE_EPOCH", kEpoch);
  }

  void calibrationIsByteIdenticalToTheCli_data() {
    QTest::addColumn<int>("index");
    for (std::size_t i = 0; i < cases().size(); ++i) QTest::newRow(cases()[i].name) << static_cast<int>(i);
  }

  void calibrationIsByteIdenticalToTheCli() {
    QFETCH(int, index);
    const CliCase& c = cases()[static_cast<std::size_t>(index)];
    const QString snapshot = test::sampleFile(c.snapshot);
    if (!QFileInfo::exists(snapshot)) QSKIP("bundled sample not present");
    QTemporaryDir dir;
    const QString cliOut = dir.filePath(QStringLiteral("cli.json"));
    const QString guiOut = dir.filePath(QStringLiteral("gui.json"));

    QProcess cli;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("SOURCE_DATE_EPOCH"), QString::fromLatin1(kEpoch));
    cli.setProcessEnvironment(env);
    cli.start(QStringLiteral(FIELDCAL_CLI_EXE),
              QStringList{QStringLiteral("fit"), snapshot, QStringLiteral("-o"), cliOut} + c.args);
    QVERIFY(cli.waitForFinished(60000));
    QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());

    ModelSpec spec = recommendedSpec();
    c.edit(spec);
    Document doc;
    doc.setSpec(spec, false);
    QString error;
    QVERIFY2(doc.openSnapshot(snapshot, &error), qPrintable(error));
    QVERIFY(doc.waitForIdle(60000));
    QCOMPARE(doc.spec(), spec);
    QVERIFY2(doc.fitState() && doc.fitState()->ok(), qPrintable(doc.fitState() ? doc.fitState()->error : QString()));
    QVERIFY2(doc.exportCalibration(guiOut, &error), qPrintable(error));

    const QByteArray a = readAll(cliOut), b = readAll(guiOut);
    QVERIFY(!a.isEmpty());
    if (a != b) qWarning("%s: the calibrations differ at %s", c.name, qPrintable(firstDifference(a, b)));
    QCOMPARE(b, a);
  }

  void previewThenExportIsTheCliFitToo() {
    // The R^2 slider's preview is a fixed model, written without the leave-one-out figure,
    // as the CLI writes `--kernel hmq --r2 777` without --loocv.
    const QString snapshot = test::sampleFile("ac/snapshot.csv");
    if (!QFileInfo::exists(snapshot)) QSKIP("bundled sample not present");
    QTemporaryDir dir;
    Document doc;
    QString error;
    QVERIFY2(doc.openSnapshot(snapshot, &error), qPrintable(error));
    QVERIFY(doc.waitForIdle(60000));
    ModelSpec spec = recommendedSpec();
    spec.kernel.fix(Kernel::hmq());
    spec.r2.fix(777.0);
    spec.method = R2Method::Fixed;
    doc.setSpec(spec);
    QVERIFY(doc.waitForIdle(60000));
    QVERIFY(!doc.fitState()->withLoocv);
    QVERIFY(std::isnan(doc.fitState()->recommended->record.loocvRms));
    const QString guiOut = dir.filePath(QStringLiteral("gui.json"));
    QVERIFY2(doc.exportCalibration(guiOut, &error), qPrintable(error));
    const QString cliOut = dir.filePath(QStringLiteral("cli.json"));
    QProcess cli;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("SOURCE_DATE_EPOCH"), QString::fromLatin1(kEpoch));
    cli.setProcessEnvironment(env);
    cli.start(QStringLiteral(FIELDCAL_CLI_EXE), {QStringLiteral("fit"), snapshot, QStringLiteral("-o"), cliOut,
                                                QStringLiteral("--kernel"), QStringLiteral("hmq"),
                                                QStringLiteral("--r2"), QStringLiteral("777")});
    QVERIFY(cli.waitForFinished(60000));
    QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
    const QByteArray a = readAll(cliOut), b = readAll(guiOut);
    if (a != b) qWarning("the calibrations differ at %s", qPrintable(firstDifference(a, b)));
    QCOMPARE(b, a);
    QVERIFY(std::isnan(readCalibrationFile(guiOut.toStdString()).selection.loocvRms));
  }
};

QTEST_GUILESS_MAIN(TestCliIdentity)
#include "test_cli_identity.moc"
