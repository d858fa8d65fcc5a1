// Issue 13, "the desktop app tells the truth" (the session and the model): a restart
// gives the same calibration, Discard discards, the calibration's provenance names what
// the user did, a kernel change does not carry R^2 or lambda across kernels whose units
// differ, a fit error is told in the GUI's words (not a CLI flag), and a tracks file
// opened as the comparison snapshot is named as such.
#include <QtTest>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QMessageBox>
#include <QPushButton>
#include <QTimer>
#include <QSettings>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QVTKOpenGLNativeWidget.h>

#include <functional>

#include "control_panel.h"
#include "document.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/model/model_spec.h"
#include "main_window.h"
#include "test_sessions.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;

namespace {

const char* const kEpoch = "1700000000";

QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

QString sampleSnapshot() { return test::sampleFile("ac/snapshot.csv"); }

// The calibration the window's document would export now.
QByteArray exported(MainWindow& w, const QString& path) {
  QString error;
  if (!w.document()->exportCalibration(path, &error)) {
    qWarning("export failed: %s", qPrintable(error));
    return {};
  }
  return readAll(path);
}

// The last session's settings restored, the window shown and the sample site opened and
// fitted: how every restart check begins. False (with the failing step) when any fails.
bool openSampleSession(MainWindow& w) {
  w.restoreSettings();
  w.show();
  if (!w.openSnapshotFile(sampleSnapshot(), true)) {
    qWarning("cannot open %s", qPrintable(sampleSnapshot()));
    return false;
  }
  if (!w.document()->waitForIdle(60000)) {
    qWarning("the fit did not finish");
    return false;
  }
  return true;
}

}  // namespace

class TestSessionTruth : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { qputenv("SOURCE_DATE_EPOCH", kEpoch); }
  void init() { QSettings().clear(); }
  void cleanup() { QSettings().clear(); }

  // 1. A restart does not change the calibration (nor lambda).
  void restartKeepsTheCalibration() {
    if (!QFileInfo::exists(sampleSnapshot())) QSKIP("bundled sample not present");
    QTemporaryDir dir;
    QByteArray before;
    double lambda = 0.0, r2 = 0.0;
    {
      MainWindow w;
      w.setInteractive(false);
      QVERIFY(openSampleSession(w));
      QVERIFY(w.document()->fitState()->ok());
      lambda = w.document()->options().smoothing;
      r2 = w.document()->options().r2;
      before = exported(w, dir.filePath(QStringLiteral("before.json")));
      QVERIFY(!before.isEmpty());
      QVERIFY(w.close());  // saves the settings and the session
    }
    {
      MainWindow w;
      w.setInteractive(false);
      w.restoreSettings();
      w.show();
      QVERIFY(w.restoreSession());
      QVERIFY(w.document()->waitForIdle(60000));
      QCOMPARE(w.document()->options().smoothing, lambda);
      QCOMPARE(w.document()->options().r2, r2);
      const QByteArray after = exported(w, dir.filePath(QStringLiteral("after.json")));
      QCOMPARE(after, before);
      QVERIFY(w.close());
    }
  }

  // 2. Discard discards: the R^2 the user moved and did not export does not come back.
  void discardDoesNotComeBack() {
    if (!QFileInfo::exists(sampleSnapshot())) QSKIP("bundled sample not present");
    ModelSpec opened;
    {
      MainWindow w;
      w.setInteractive(false);  // maybeSave() answers as Discard would
      QVERIFY(openSampleSession(w));
      QVERIFY(!w.document()->isModified());
      QVERIFY(!w.isWindowModified());
      opened = w.document()->spec();
      w.document()->setR2(1234.5);  // as the slider does
      QVERIFY(w.document()->waitForIdle(60000));
      QVERIFY(w.document()->isModified());
      QVERIFY(w.isWindowModified());
      // The session timer saves shortly after every change: let it run.
      QTest::qWait(1500);
      QVERIFY(w.close());
    }
    {
      MainWindow w;
      w.setInteractive(false);
      w.restoreSettings();
      QCOMPARE(w.document()->spec(), opened);
      QVERIFY(w.document()->spec().r2.value != 1234.5);
      QVERIFY(w.restoreSession());
      QVERIFY(w.document()->waitForIdle(60000));
      QVERIFY(w.document()->options().r2 != 1234.5);
      QVERIFY(!w.document()->isModified());
      QVERIFY(w.close());
    }
  }

  // 2'. The same through the real question: Unsaved calibration, answered Discard.
  void discardButtonDiscards() {
    if (!QFileInfo::exists(sampleSnapshot())) QSKIP("bundled sample not present");
    ModelSpec opened;
    {
      MainWindow w;
      QVERIFY(openSampleSession(w));
      opened = w.document()->spec();
      w.document()->setR2(1234.5);
      QVERIFY(w.document()->waitForIdle(60000));
      QTest::qWait(1000);  // the debounced save
      bool asked = false;
      std::function<void()> answer = [&] {
        auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
        if (!box) {
          QTimer::singleShot(50, answer);
          return;
        }
        asked = true;
        box->button(QMessageBox::Discard)->click();
      };
      QTimer::singleShot(50, answer);
      QVERIFY(w.close());
      QVERIFY(asked);
    }
    MainWindow w;
    w.setInteractive(false);
    w.restoreSettings();
    QCOMPARE(w.document()->spec(), opened);
    QVERIFY(w.restoreSession());
    QVERIFY(w.document()->waitForIdle(60000));
    QVERIFY(w.document()->options().r2 != 1234.5);
    QVERIFY(!w.document()->isModified());
  }

  // 2a. A crash or kill (no close, no answer to Discard) keeps the unexported choices, as
  // unsaved: the next session shows them with the unsaved mark.
  void killKeepsUnsavedChoicesUnsaved() {
    if (!QFileInfo::exists(sampleSnapshot())) QSKIP("bundled sample not present");
    ModelSpec opened;
    {
      MainWindow w;
      w.setInteractive(false);
      QVERIFY(openSampleSession(w));
      opened = w.document()->spec();
      w.document()->setR2(1234.5);
      QVERIFY(w.document()->waitForIdle(60000));
      QTest::qWait(1500);  // the debounced save
      // No close(): destroyed as by a crash.
    }
    MainWindow w;
    w.setInteractive(false);
    w.restoreSettings();
    QCOMPARE(w.document()->spec(), opened);
    QVERIFY(w.restoreSession());
    QVERIFY(w.document()->waitForIdle(60000));
    QCOMPARE(w.document()->options().r2, 1234.5);
    QVERIFY(w.document()->isModified());
    QVERIFY(w.isWindowModified());
    QCOMPARE(w.document()->committedSpec(), opened);
    w.document()->setModified(false);
  }

  // 2b. Exporting commits the change: it is what the next session restores.
  void exportedChangeComesBack() {
    if (!QFileInfo::exists(sampleSnapshot())) QSKIP("bundled sample not present");
    QTemporaryDir dir;
    {
      MainWindow w;
      w.setInteractive(false);
      QVERIFY(openSampleSession(w));
      w.document()->setR2(1234.5);
      QVERIFY(w.document()->waitForIdle(60000));
      QVERIFY(w.isWindowModified());
      QVERIFY(w.exportCalibration(dir.filePath(QStringLiteral("c.json"))));
      QVERIFY(!w.document()->isModified());
      QVERIFY(!w.isWindowModified());
      QVERIFY(w.close());
    }
    MainWindow w;
    w.setInteractive(false);
    w.restoreSettings();
    QCOMPARE(w.document()->spec().r2.value, 1234.5);
    QCOMPARE(w.document()->spec().method, R2Method::Fixed);
  }

  // 3. R^2 set by hand is recorded as set by hand.
  void handSetR2IsRecordedAsFixed() {
    Document doc;
    QString error;
    QVERIFY(test::load(doc, false));  // the test site chooses a multiquadric
    QVERIFY(doc.options().kernel.usesR2());
    doc.setR2(900.0);
    QVERIFY(doc.waitForIdle(60000));
    const auto cal = doc.makeCurrentCalibration(&error);
    QVERIFY2(cal, qPrintable(error));
    const QString method = QString::fromStdString(cal->selection.method);
    QVERIFY2(method != QLatin1String("franke") && method != QLatin1String("auto"), qPrintable(method));
    QCOMPARE(method, QStringLiteral("fixed"));
    QCOMPARE(cal->spec.r2.origin, PartOrigin::User);
    QCOMPARE(cal->spec.r2.value, 900.0);
  }

  // 4. A kernel change starts the new kernel at its own recommended R^2 and lambda.
  void kernelChangeDoesNotCarryRegularisation() {
    if (!QFileInfo::exists(sampleSnapshot())) QSKIP("bundled sample not present");
    Document doc;
    QString error;
    QVERIFY2(doc.openSnapshot(sampleSnapshot(), &error), qPrintable(error));
    QVERIFY(doc.waitForIdle(60000));
    doc.setKernel(Kernel::polyharmonic(3));
    QVERIFY(doc.waitForIdle(60000));
    doc.setSmoothing(468419.0);  // lambda in r^3's units
    QVERIFY(doc.waitForIdle(60000));
    QCOMPARE(doc.options().smoothing, 468419.0);
    doc.setKernel(Kernel::hmq());
    QVERIFY(doc.waitForIdle(60000));
    QVERIFY2(doc.fitState()->ok(), qPrintable(doc.fitState()->error));
    QVERIFY(!doc.spec().smoothing.fixed());
    QVERIFY(!doc.spec().r2.fixed());
    QVERIFY(doc.options().smoothing != 468419.0);
    ModelSpec cli = recommendedSpec();
    cli.kernel.fix(Kernel::hmq());
    QCOMPARE(doc.spec(), cli);  // `fieldcal-cli fit --kernel hmq`
    QCOMPARE(test::shown(doc).spec, test::expected(doc, cli).spec);
    QVERIFY(doc.options().r2 > 0.0);
    QVERIFY(doc.makeCurrentCalibration(&error));
    // A chosen kernel with lambda set by hand: the same (the request's kernel is then the
    // default, hmq, but the shown one is r^3).
    doc.selectModel();
    QVERIFY(doc.waitForIdle(60000));
    if (doc.resolvedSpec().kernel.value == Kernel::polyharmonic(3)) {
      doc.setSmoothing(468419.0);
      QVERIFY(doc.waitForIdle(60000));
      if (doc.resolvedSpec().kernel.value == Kernel::polyharmonic(3)) {
        doc.setKernel(Kernel::hmq());
        QVERIFY(doc.waitForIdle(60000));
        QCOMPARE(doc.spec(), cli);
      }
    }
    // HMQ's R^2 (set by hand) is not carried to r^3 either.
    doc.setR2(777.0);
    QVERIFY(doc.waitForIdle(60000));
    doc.setKernel(Kernel::polyharmonic(3));
    QVERIFY(doc.waitForIdle(60000));
    QVERIFY2(doc.fitState()->ok(), qPrintable(doc.fitState()->error));
    QVERIFY(!doc.spec().r2.fixed());
    ModelSpec r3 = recommendedSpec();
    r3.kernel.fix(Kernel::polyharmonic(3));
    QCOMPARE(doc.spec(), r3);
    QVERIFY(doc.makeCurrentCalibration(&error));
  }

  // 4b. The same through the window's controls: after the switch the fit succeeds and the
  // calibration can be exported.
  void kernelBoxSwitchLeavesExportEnabled() {
    if (!QFileInfo::exists(sampleSnapshot())) QSKIP("bundled sample not present");
    MainWindow w;
    w.setInteractive(false);
    w.setPersistSettings(false);
    w.show();
    QVERIFY(w.openSnapshotFile(sampleSnapshot(), true));
    QVERIFY(w.document()->waitForIdle(60000));
    QComboBox* kernel = w.controlPanel()->kernelBox();
    // The sample site chooses r^3; picking it fixes it (from the box's other entry).
    kernel->setCurrentIndex(kernel->findData(QStringLiteral("r")));
    QVERIFY(w.document()->waitForIdle(60000));
    kernel->setCurrentIndex(kernel->findData(QStringLiteral("r3")));
    QVERIFY(w.document()->waitForIdle(60000));
    QCOMPARE(w.document()->spec().kernel.value, Kernel::polyharmonic(3));
    w.controlPanel()->smoothingBox()->setValue(468419.0);
    QVERIFY(w.document()->waitForIdle(60000));
    QCOMPARE(w.document()->options().smoothing, 468419.0);
    kernel->setCurrentIndex(kernel->findData(QStringLiteral("hmq")));
    QVERIFY(w.document()->waitForIdle(60000));
    QVERIFY2(w.document()->fitState()->ok(), qPrintable(w.document()->fitState()->error));
    QVERIFY(w.document()->options().smoothing != 468419.0);
    QVERIFY(w.document()->options().r2 > 0.0);
    QAction* exportAct = nullptr;
    for (QAction* a : w.findChildren<QAction*>())
      if (a->text().startsWith(QStringLiteral("&Export Calibration"))) exportAct = a;
    QVERIFY(exportAct);
    QVERIFY(exportAct->isEnabled());
    w.document()->setModified(false);
  }

  // 5. A fit error shown in the GUI names the GUI's control, not a CLI flag.
  void fitErrorSpeaksTheGuisWords() {
    // The bottom layer of the test site, measured exactly in one plane.
    QTemporaryDir dir;
    const QString planar = dir.filePath(QStringLiteral("planar.csv"));
    {
      QFile in(test::dataFile("snapshot.csv")), out(planar);
      QVERIFY(in.open(QIODevice::ReadOnly | QIODevice::Text));
      QVERIFY(out.open(QIODevice::WriteOnly | QIODevice::Text));
      while (!in.atEnd()) {
        QByteArray line = in.readLine();
        if (line.startsWith('#') || line.startsWith("i,")) {
          out.write(line);
          continue;
        }
        QList<QByteArray> f = line.trimmed().split(',');
        if (f.size() != 9 || f[2] != "0") continue;
        f[8] = "0";
        out.write(f.join(',') + '\n');
      }
    }
    Document doc;
    QString error;
    QVERIFY2(doc.openSnapshot(planar, &error), qPrintable(error));
    QVERIFY(doc.waitForIdle(60000));
    QVERIFY(doc.problem()->planar());
    doc.setTail(PolyTail::Linear, false);  // across the plane of coplanar nodes
    doc.setR2(500.0);                      // one model, fitted as it is (nothing chosen)
    QVERIFY(doc.waitForIdle(60000));
    QVERIFY(!doc.fitState()->ok());
    const QString shownError = doc.fitState()->error;
    QVERIFY2(!shownError.contains(QLatin1String("--")), qPrintable(shownError));
    QVERIFY2(shownError.contains(QLatin1String("Tail: linear in plane")), qPrintable(shownError));
    QVERIFY(!doc.makeCurrentCalibration(&error));
    QVERIFY2(!error.contains(QLatin1String("--")), qPrintable(error));
  }

  // 6. A tracks file opened as the comparison snapshot is named as a tracks file.
  void tracksFileAsComparisonIsNamed() {
    Document doc;
    QVERIFY(test::load(doc, false));
    QString error;
    QVERIFY(!doc.openComparison(test::dataFile("tracks.csv"), &error));
    QVERIFY2(error.contains(QLatin1String("tracks file")), qPrintable(error));
    QVERIFY2(error.contains(QLatin1String("Open Tracks")), qPrintable(error));
    QVERIFY2(error.contains(QLatin1String("tracks.csv")), qPrintable(error));
    QVERIFY2(!error.contains(QLatin1String("no node matches")), qPrintable(error));
    QVERIFY(!doc.comparison());
    // A real snapshot still opens.
    QVERIFY2(doc.openComparison(test::dataFile("repeat.csv"), &error), qPrintable(error));
  }

  // 7. The same as the main snapshot (it used to say "missing column"): named, and the
  // session stays as it was.
  void tracksFileAsSnapshotIsNamed() {
    Document doc;
    QVERIFY(test::load(doc, false));
    const std::size_t nodes = doc.snapshot()->nodes.size();
    QString error;
    QVERIFY(!doc.openSnapshot(test::dataFile("tracks.csv"), &error));
    QVERIFY2(error.contains(QLatin1String("is a tracks file")), qPrintable(error));
    QVERIFY2(error.contains(QLatin1String("File > Open Tracks")), qPrintable(error));
    QCOMPARE(doc.snapshot()->nodes.size(), nodes);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("fieldcal-test"));
  QApplication::setApplicationName(QStringLiteral("fieldcal-test-session-truth"));
  TestSessionTruth t;
  return QTest::qExec(&t, argc, argv);
}
#include "test_session_truth.moc"
