// Rendering tests (F3D style): the 3D view rendered under Xvfb at a fixed size is
// compared with a baseline PNG in tests/ui/baselines/. Tolerance: the mean absolute
// difference over all pixels and channels must stay below kMeanTolerance levels (of
// 255) and fewer than kOutlierFraction of pixels may differ by more than kOutlierLevel in
// any channel — enough for font hinting or driver noise, far too little for a missing
// actor. A failing run writes <name>_actual.png and <name>_diff.png into the build
// directory for review. FIELDCAL_UPDATE_BASELINES=1 rewrites the baselines.
#include <QtTest>

#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>

#include <vector>

#include "distortion_view.h"
#include "document.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;

namespace {

constexpr double kMeanTolerance = 2.0;
constexpr int kOutlierLevel = 48;
constexpr double kOutlierFraction = 0.005;
const QSize kSize(640, 480);

struct Difference {
  double mean = 0.0;
  double outliers = 0.0;  // fraction of pixels
  QImage image;
};

Difference compare(const QImage& a, const QImage& b) {
  Difference d;
  d.image = QImage(a.size(), QImage::Format_RGB32);
  double sum = 0.0;
  long outliers = 0;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      const QRgb p = a.pixel(x, y), q = b.pixel(x, y);
      const int dr = std::abs(qRed(p) - qRed(q)), dg = std::abs(qGreen(p) - qGreen(q)),
                db = std::abs(qBlue(p) - qBlue(q));
      sum += dr + dg + db;
      const int m = std::max({dr, dg, db});
      if (m > kOutlierLevel) ++outliers;
      const int v = std::min(255, m * 4);
      d.image.setPixel(x, y, qRgb(v, v, v));
    }
  }
  const double n = static_cast<double>(a.width()) * a.height();
  d.mean = sum / (3.0 * n);
  d.outliers = static_cast<double>(outliers) / n;
  return d;
}

}  // namespace

class TestRendering : public QObject {
  Q_OBJECT

  void checkAgainstBaseline(DistortionView& view, const QString& name) {
    const QImage actual = view.renderImage().convertToFormat(QImage::Format_RGB32);
    QCOMPARE(actual.size(), kSize * view.devicePixelRatioF());
    const QString baselinePath = QDir(QStringLiteral(FIELDCAL_UI_BASELINES)).absoluteFilePath(name + QStringLiteral(".png"));
    const QString actualPath = test::outputFile(name + QStringLiteral("_actual.png"));
    if (qEnvironmentVariableIntValue("FIELDCAL_UPDATE_BASELINES") == 1) {
      QDir().mkpath(QFileInfo(baselinePath).absolutePath());
      QVERIFY(actual.save(baselinePath));
      qInfo("baseline written: %s", qPrintable(baselinePath));
      return;
    }
    const QImage baseline = QImage(baselinePath).convertToFormat(QImage::Format_RGB32);
    if (baseline.isNull() || baseline.size() != actual.size()) {
      actual.save(actualPath);
      QFAIL(qPrintable(QStringLiteral("baseline %1 missing or of another size; actual image written to %2")
                           .arg(baselinePath, actualPath)));
    }
    const Difference d = compare(actual, baseline);
    qInfo("%s: mean abs difference %.3f levels, %.4f %% of pixels over %d", qPrintable(name), d.mean,
          100.0 * d.outliers, kOutlierLevel);
    if (d.mean >= kMeanTolerance || d.outliers >= kOutlierFraction) {
      actual.save(actualPath);
      d.image.save(test::outputFile(name + QStringLiteral("_diff.png")));
      QFAIL(qPrintable(QStringLiteral("%1 differs from its baseline (mean %2, outliers %3 %); see %4")
                           .arg(name).arg(d.mean).arg(100.0 * d.outliers).arg(actualPath)));
    }
  }

  static void load(Document& doc, bool compare) {
    QString error;
    QVERIFY(doc.openSnapshot(test::dataFile("snapshot.csv"), &error));
    QVERIFY(doc.openTracks(test::dataFile("tracks.csv"), &error));
    if (compare) QVERIFY(doc.openComparison(test::dataFile("repeat.csv"), &error));
    doc.setR2(1600.0, false);  // fixed, so the picture does not depend on the selection
    QVERIFY(doc.waitForIdle(20000));
  }

 private slots:
  void distortionView() {
    Document doc;
    load(doc, false);
    DistortionView view;
    view.setFixedSize(kSize);
    view.setDocument(&doc);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.resetCamera();
    checkAgainstBaseline(view, QStringLiteral("distortion_view"));
  }

  void compareView() {
    Document doc;
    load(doc, true);
    DistortionView view;
    view.setFixedSize(kSize);
    view.setDocument(&doc);
    view.setLayerVisible(DistortionView::ErrorVectors, false);
    view.setLayerVisible(DistortionView::Tracks, false);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.resetCamera();
    checkAgainstBaseline(view, QStringLiteral("compare_view"));
  }

  void trustMapView() {
    // The trust map on the z slice at 40 %: the slice coloured by the estimated error,
    // the hull boundary, its colour bar and legend entry; arrows and tracks hidden.
    Document doc;
    load(doc, false);
    DistortionView view;
    view.setFixedSize(kSize);
    view.setDocument(&doc);
    view.setLayerVisible(DistortionView::ErrorVectors, false);
    view.setLayerVisible(DistortionView::Tracks, false);
    doc.setTrustSlice(2, 0.4);
    view.setLayerVisible(DistortionView::TrustMap, true);
    QVERIFY(doc.waitForIdle(20000));
    QVERIFY(doc.trustMap() && doc.trustMap()->ok());
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.resetCamera();
    checkAgainstBaseline(view, QStringLiteral("trust_map_view"));
  }

  // A fit (the slider moving) is drawn without multisampling, and once more at the
  // window's setting when no fit follows; the setting itself stays (screenshots and the
  // baselines above use it).
  void aFitRendersInteractivelyThenStill() {
    Document doc;
    load(doc, false);
    DistortionView view;
    view.setFixedSize(kSize);
    view.setDocument(&doc);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    QTRY_VERIFY(!view.stillRenderPending());
    std::vector<int> samples;  // each render's multisamples, as it starts
    auto observer = vtkSmartPointer<vtkCallbackCommand>::New();
    observer->SetClientData(&samples);
    observer->SetCallback([](vtkObject* caller, unsigned long, void* log, void*) {
      static_cast<std::vector<int>*>(log)->push_back(static_cast<vtkRenderWindow*>(caller)->GetMultiSamples());
    });
    view.vtkWindow()->AddObserver(vtkCommand::StartEvent, observer);
    const int still = view.vtkWindow()->GetMultiSamples();
    doc.setR2(1700.0, false);
    QVERIFY(doc.waitForIdle(20000));
    QTRY_VERIFY(!samples.empty() && !view.stillRenderPending());
    QTRY_VERIFY(samples.size() >= 2);
    QCOMPARE(samples.front(), 0);
    QCOMPARE(samples.back(), still);
    QCOMPARE(view.vtkWindow()->GetMultiSamples(), still);
    view.vtkWindow()->RemoveObserver(observer);
  }

  void baselineComparisonDetectsAMissingLayer() {
    // The tolerance must not hide real changes: without the lattice the image fails.
    Document doc;
    load(doc, false);
    DistortionView view;
    view.setFixedSize(kSize);
    view.setDocument(&doc);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.resetCamera();
    const QImage full = view.renderImage().convertToFormat(QImage::Format_RGB32);
    view.setLayerVisible(DistortionView::MeasuredLattice, false);
    const QImage without = view.renderImage().convertToFormat(QImage::Format_RGB32);
    const Difference d = compare(full, without);
    QVERIFY2(d.mean >= kMeanTolerance || d.outliers >= kOutlierFraction,
             qPrintable(QStringLiteral("mean %1 outliers %2").arg(d.mean).arg(d.outliers)));
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  TestRendering t;
  return QTest::qExec(&t, argc, argv);
}
#include "test_rendering.moc"
