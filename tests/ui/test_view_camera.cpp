// The 3D view's camera presets and projection, its text at HiDPI scales, and the axes of
// a planar snapshot (what ParaView and Slicer users expect of a 3D view).
#include <QtTest>

#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCubeAxesActor.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkScalarsToColors.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <cmath>

#include "distortion_view.h"
#include "document.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;

namespace {
void open(Document& doc, const QString& path) {
  QString error;
  QVERIFY2(doc.openSnapshot(path, &error), qPrintable(error));
  QVERIFY(doc.waitForIdle(20000));
}

// The camera's direction of projection, to within rounding.
void expectLooking(DistortionView& view, double x, double y, double z) {
  double d[3];
  view.renderer()->GetActiveCamera()->GetDirectionOfProjection(d);
  const double n = std::sqrt(x * x + y * y + z * z);
  for (int i = 0; i < 3; ++i) QVERIFY2(std::abs(d[i] - (i == 0 ? x : i == 1 ? y : z) / n) < 1e-9,
                                       qPrintable(QStringLiteral("dop %1 %2 %3").arg(d[0]).arg(d[1]).arg(d[2])));
}
}  // namespace

class TestViewCamera : public QObject {
  Q_OBJECT

 private slots:
  void presetsLookAlongTheAxes() {
    Document doc;
    open(doc, test::dataFile("snapshot.csv"));
    DistortionView view;
    view.setFixedSize(400, 300);
    view.setDocument(&doc);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    using D = DistortionView::ViewDirection;
    view.viewFrom(D::PlusX);
    expectLooking(view, -1, 0, 0);
    view.viewFrom(D::MinusY);
    expectLooking(view, 0, 1, 0);
    view.viewFrom(D::PlusZ);
    expectLooking(view, 0, 0, -1);
    double up[3];
    view.renderer()->GetActiveCamera()->GetViewUp(up);
    QCOMPARE(up[1], 1.0);  // looking down z, y is up
    view.viewFrom(D::Isometric);
    expectLooking(view, -1, 1, -1);
  }

  void parallelProjectionToggles() {
    Document doc;
    open(doc, test::dataFile("snapshot.csv"));
    DistortionView view;
    view.setDocument(&doc);
    QVERIFY(!view.parallelProjection());
    view.setParallelProjection(true);
    QVERIFY(view.parallelProjection());
    QVERIFY(view.renderer()->GetActiveCamera()->GetParallelProjection() != 0);
    view.setParallelProjection(false);
    QVERIFY(!view.parallelProjection());
  }

  void errorColourRangeCanBeFixed() {
    Document doc;
    open(doc, test::dataFile("snapshot.csv"));
    DistortionView view;
    view.setDocument(&doc);
    const auto range = [&view](double out[2]) {
      const double* r = view.errorBar()->GetLookupTable()->GetRange();
      out[0] = r[0];
      out[1] = r[1];
    };
    double automatic[2];
    range(automatic);
    QVERIFY(automatic[1] > 0);
    view.setErrorColourMax(100.0);  // a common scale for two sites
    double fixed[2];
    range(fixed);
    QCOMPARE(fixed[0], 0.0);
    QCOMPARE(fixed[1], 100.0);
    view.setErrorColourMax(std::nullopt);
    double back[2];
    range(back);
    QCOMPARE(back[1], automatic[1]);
    view.setErrorColourMax(-1.0);  // not a range: automatic again
    QVERIFY(!view.errorColourMax());
  }

  void textFollowsTheScreensScale() {
    // Run once as is and once under QT_SCALE_FACTOR=2 (ctest ui.test_view_camera_hidpi):
    // VTK's text sizes are framebuffer pixels, so they must grow with the scale.
    DistortionView view;
    view.setFixedSize(400, 300);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    const double dpr = view.devicePixelRatioF();
    const QByteArray expected = qgetenv("FIELDCAL_EXPECT_TEXT_SCALE");
    if (!expected.isEmpty()) QCOMPARE(dpr, expected.toDouble());
    QCOMPARE(view.textScale(), std::max(1.0, dpr));
    // The 2D text (legend, colour bars) grows through the window's DPI; the cube axes'
    // 3D labels are sized in pixels and need their own scale.
    QCOMPARE(view.vtkWindow()->GetDPI(), static_cast<int>(std::lround(72 * view.textScale())));
    auto* legend = vtkTextActor::SafeDownCast(view.legendEntry(0));
    QVERIFY(legend);
    QCOMPARE(legend->GetTextProperty()->GetFontSize(), 13);
    QCOMPARE(view.axesActor()->GetScreenSize(), 12.0 * view.textScale());
    QCOMPARE(view.axesActor()->GetLabelOffset(), 12.0 * view.textScale());
  }

  void planarSnapshotGetsADeepEnoughAxesBox() {
    // A measured desk snapshot lies in one plane: without a box of some depth the cube
    // axes' labels across the plane pile up on one spot.
    Document doc;
    open(doc, test::sampleFile("measured/fob-desk-left/snapshot.csv"));
    DistortionView view;
    view.setDocument(&doc);
    double b[6];
    view.axesActor()->GetBounds(b);
    const double ex = b[1] - b[0], ey = b[3] - b[2], ez = b[5] - b[4];
    const double largest = std::max({ex, ey, ez});
    QVERIFY2(std::min({ex, ey, ez}) >= 0.0999 * largest,
             qPrintable(QStringLiteral("axes box %1 x %2 x %3").arg(ex).arg(ey).arg(ez)));
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  TestViewCamera t;
  return QTest::qExec(&t, argc, argv);
}
#include "test_view_camera.moc"
