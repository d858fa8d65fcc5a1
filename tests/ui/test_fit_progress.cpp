// The status bar's progress and Cancel for a long choice (issue 14, item 2): Best model
// on 1000 nodes reports core's progress up to its total and the busy bar becomes
// determinate; Cancel stops the choice itself at core's next unit of work (before, it only
// dropped the result when the choice had run to its end). Checked by counting progress
// reports, not by timing.
#include <QtTest>

#include <QApplication>
#include <QElapsedTimer>
#include <QProcess>
#include <QProgressBar>
#include <QTemporaryDir>
#include <QThread>
#include <QThreadPool>
#include <QToolButton>

#include "busy_indicator.h"
#include "document.h"
#include "fieldcal/select/model_select.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;

namespace {
// Waits (without the event loop: the result cannot be taken in meanwhile, so the document's
// fitProgress() stays the running fit's) for its first progress report; false after a
// minute without one.
bool firstReport(const Document& doc) {
  QElapsedTimer clock;
  clock.start();
  while (doc.fitProgress().reports == 0) {
    if (clock.elapsed() > 60000) return false;
    QThread::usleep(500);
  }
  return true;
}

// The running fit's progress once it has ended: waits for the pool without the event loop,
// so that its result is not taken in (and the next fit not started) before it is read.
bool endState(const Document& doc, JobProgress::State* end) {
  if (!QThreadPool::globalInstance()->waitForDone(120000)) return false;
  *end = doc.fitProgress();
  return true;
}
}  // namespace

class TestFitProgress : public QObject {
  Q_OBJECT

  QTemporaryDir dir_;
  QString snapshot_;

  // A document showing R^2 by Franke's rule (one fit, no choice) on the 1000 nodes.
  bool open(Document& doc) {
    ModelSpec franke = recommendedSpec();
    franke.method = R2Method::Franke;
    doc.setSpec(franke, false);
    QString error;
    if (!doc.openSnapshot(snapshot_, &error)) {
      qWarning("%s", qPrintable(error));
      return false;
    }
    return doc.waitForIdle(120000) && doc.fitState() && doc.fitState()->ok();
  }

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    QProcess sim;
    sim.start(QStringLiteral(FIELDCAL_CLI_EXE),
              {QStringLiteral("simulate"), QStringLiteral("--profile"), QStringLiteral("ac"), QStringLiteral("--seed"),
               QStringLiteral("1"), QStringLiteral("--lattice"), QStringLiteral("10x10x10"), QStringLiteral("-o"),
               dir_.path()});
    QVERIFY(sim.waitForFinished(60000));
    QVERIFY2(sim.exitCode() == 0, sim.readAllStandardError().constData());
    snapshot_ = dir_.filePath(QStringLiteral("snapshot.csv"));
  }

  void bestModelReportsProgressUpToItsTotal() {
    Document doc;
    QVERIFY(open(doc));
    BusyIndicator busy(&doc);
    QCOMPARE(busy.bar()->maximum(), 0);  // nothing runs: busy, no fraction
    doc.selectModel();
    QVERIFY(doc.choosing());
    // Determinate once core has said how much there is (the indicator polls the job).
    QTRY_VERIFY_WITH_TIMEOUT(busy.bar()->maximum() > 0, 60000);
    QVERIFY(doc.choosing());
    QVERIFY(!busy.bar()->toolTip().isEmpty());
    QVERIFY(doc.waitForIdle(120000));
    const JobProgress::State end = doc.fitProgress();  // the choice's: no fit came after it
    // Every candidate's grid value, every simple model, and the final fit: one report each.
    ModelSpec request = recommendedSpec();
    request.rule = doc.spec().rule;
    const std::size_t units = selectionUnits(candidateFamilies(*doc.problem(), request)) + 1;
    QCOMPARE(end.total, units);
    QCOMPARE(end.done, end.total);
    QCOMPARE(end.reports, units);
    QVERIFY(doc.fitState()->ok());
    QVERIFY(doc.modelSelection());
    QCOMPARE(busy.bar()->maximum(), 0);  // back to idle
  }

  void cancelStopsTheChoiceEarly() {
    Document doc;
    QVERIFY(open(doc));
    BusyIndicator busy(&doc);
    const ModelSpec before = doc.spec();
    doc.selectModel();
    QVERIFY(doc.choosing());
    // The choice's first report, then Cancel as a user would.
    QVERIFY(firstReport(doc));
    const std::size_t atCancel = doc.fitProgress().reports;
    busy.cancelButton()->click();
    QCOMPARE(doc.spec(), before);
    JobProgress::State end;
    QVERIFY(endState(doc, &end));
    QVERIFY(doc.waitForIdle(120000));
    // At most the units already started on the worker threads finish after the cancel;
    // the uncancelled choice reports `total` times.
    QVERIFY2(end.reports <= atCancel + 2, qPrintable(QStringLiteral("%1 then %2").arg(atCancel).arg(end.reports)));
    QVERIFY2(end.reports < end.total / 2, qPrintable(QStringLiteral("%1 of %2").arg(end.reports).arg(end.total)));
    // The shown model is the one from before.
    QCOMPARE(doc.fitState()->request, before);
    QVERIFY(doc.fitState()->ok());
  }

  void aNewRequestStopsTheChoiceItMakesUseless() {
    Document doc;
    QVERIFY(open(doc));
    doc.selectModel();
    QVERIFY(firstReport(doc));
    doc.setR2(doc.nodeSpacing() * doc.nodeSpacing());  // the slider moved meanwhile
    JobProgress::State end;
    QVERIFY(endState(doc, &end));
    QVERIFY(end.reports < end.total / 2);
    QVERIFY(doc.waitForIdle(120000));
    QVERIFY(doc.fitState()->ok());
    QCOMPARE(doc.fitState()->request, doc.spec());
  }
};

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  TestFitProgress t;
  return QTest::qExec(&t, argc, argv);
}
#include "test_fit_progress.moc"
