// Nothing heavy on the GUI thread (issue 13, item 4), under Xvfb: File > Export
// Calibration and the close's Save export in the background (when the shown fit does not
// answer the model yet, the export fits it, O(N^3)), with the status bar's progress and Cancel; a cancelled
// export writes nothing; Best model can be cancelled back to the shown model. Before the
// change Document::makeCurrentCalibration ran on the GUI thread and nothing could be
// cancelled.
#include <QtTest>

#include <QFile>
#include <QLabel>
#include <QSurfaceFormat>
#include <QToolButton>
#include <QVTKOpenGLNativeWidget.h>

#include "busy_indicator.h"
#include "document.h"
#include "main_window.h"
#include "test_sessions.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;

namespace {

QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

// The file without its creation time (the one field two exports of one model differ in).
QByteArray withoutCreated(QByteArray json) {
  const int at = json.indexOf("\"created\"");
  if (at < 0) return json;
  const int end = json.indexOf('\n', at);
  return json.remove(at, end - at);
}

// Sets R^2 by hand (the slider's path) and waits for its fit.
void setR2ByHand(Document& doc) {
  doc.setR2(doc.nodeSpacing() * doc.nodeSpacing());  // R = h
  QVERIFY(doc.waitForIdle(20000));
  QVERIFY(!doc.fitState()->withLoocv);
}

// Moves R^2 again without waiting: the shown fit no longer answers the specification, so
// an export started now has to fit in the background (its result comes through the event
// loop, which the test does not run until it waits).
void moveR2(Document& doc) {
  doc.setR2(1.5 * doc.nodeSpacing() * doc.nodeSpacing());
  QVERIFY(!doc.fitIsCurrent());
}

void waitForExport(Document& doc) {
  QTRY_VERIFY_WITH_TIMEOUT(!doc.exportRunning(), 30000);
  QCoreApplication::processEvents();
}

}  // namespace

class TestBackgroundJobs : public QObject {
  Q_OBJECT

 private slots:
  void exportRunsInTheBackgroundAndWritesWhatTheSyncExportWrites() {
    MainWindow w;
    w.setInteractive(false);
    w.show();
    test::openTestSite(w);
    Document* doc = w.document();
    doc->setKernel(Kernel::hmq());
    QVERIFY(doc->waitForIdle(60000));
    setR2ByHand(*doc);
    const QString sync = test::outputFile(QStringLiteral("bg_sync.json"));
    const QString bg = test::outputFile(QStringLiteral("bg_async.json"));
    QFile::remove(bg);
    moveR2(*doc);
    QSignalSpy finished(doc, &Document::exportFinished);
    QVERIFY(w.exportCalibrationInBackground(bg));
    // It returned before anything was written: the refit runs on the pool, the file is
    // written on the GUI thread when it is done.
    QVERIFY(doc->exportRunning());
    QVERIFY(!QFile::exists(bg));
    QCOMPARE(w.busyIndicator()->activity(), QStringLiteral("Exporting the calibration…"));
    waitForExport(*doc);
    QCOMPARE(finished.count(), 1);
    QVERIFY(finished[0][0].toBool());
    QVERIFY(!doc->isModified());
    // What the synchronous export writes for the same model, once its fit is shown.
    QVERIFY(doc->waitForIdle(20000));
    QVERIFY(w.exportCalibration(sync));
    QCOMPARE(withoutCreated(readAll(bg)), withoutCreated(readAll(sync)));
    QVERIFY(w.busyIndicator()->activity().isEmpty());
  }

  void cancelledExportWritesNothing() {
    MainWindow w;
    w.setInteractive(false);
    w.show();
    test::openTestSite(w);
    Document* doc = w.document();
    setR2ByHand(*doc);
    const QString path = test::outputFile(QStringLiteral("bg_cancelled.json"));
    QFile::remove(path);
    {
      QFile old(path);
      QVERIFY(old.open(QIODevice::WriteOnly));
      old.write("the old file\n");
    }
    moveR2(*doc);
    QVERIFY(w.exportCalibrationInBackground(path));
    QVERIFY(doc->exportRunning());
    // The status bar's Cancel, as a user would click it.
    QTest::mouseClick(w.busyIndicator()->cancelButton(), Qt::LeftButton);
    waitForExport(*doc);
    QVERIFY(doc->lastExportCancelled());
    QCOMPARE(readAll(path), QByteArray("the old file\n"));
    QVERIFY(doc->isModified());  // nothing was exported
  }

  void closeWaitsForTheExportThenCloses() {
    MainWindow w;
    w.setInteractive(false);
    w.show();
    test::openTestSite(w);
    Document* doc = w.document();
    setR2ByHand(*doc);
    const QString path = test::outputFile(QStringLiteral("bg_close.json"));
    QFile::remove(path);
    moveR2(*doc);
    QVERIFY(w.exportCalibrationInBackground(path));
    // Closing while it runs does not block and does not close yet.
    QVERIFY(!w.close());
    QVERIFY(w.isVisible());
    waitForExport(*doc);
    QTRY_VERIFY_WITH_TIMEOUT(!w.isVisible(), 5000);
    QVERIFY(QFile::exists(path));
  }

  void bestModelCanBeCancelledBackToTheShownModel() {
    MainWindow w;
    w.setInteractive(false);
    w.show();
    test::openTestSite(w);
    Document* doc = w.document();
    doc->setKernel(Kernel::hmq());
    QVERIFY(doc->waitForIdle(60000));
    setR2ByHand(*doc);
    const ModelSpec before = doc->spec();
    const bool modifiedBefore = doc->isModified();
    const auto shown = doc->fitState();
    doc->selectModel();  // Best model: a cross-validated choice over every family
    QVERIFY(doc->choosing());
    QCOMPARE(w.busyIndicator()->activity(), QStringLiteral("Choosing the model…"));
    QVERIFY(doc->cancelFit());
    QCOMPARE(doc->spec(), before);
    QCOMPARE(doc->isModified(), modifiedBefore);
    QVERIFY(doc->waitForIdle(60000));
    // The shown model is the one from before, not the choice that was running.
    QCOMPARE(doc->fitState()->request, before);
    QCOMPARE(doc->options().r2, shown->options.r2);
    QCOMPARE(doc->options().kernel, Kernel::hmq());
    QVERIFY(!doc->cancelFit());  // nothing runs now
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("fieldcal-test"));
  QApplication::setApplicationName(QStringLiteral("fieldcal-test-background-jobs"));
  TestBackgroundJobs t;
  return QTest::qExec(&t, argc, argv);
}
#include "test_background_jobs.moc"
