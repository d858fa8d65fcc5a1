// The slider is alive for every model (issue 13, item 1), under Xvfb: it drives R^2 for
// the multiquadrics and lambda for r^3, with its name, unit and R/h or lambda/phi(h);
// its range is where the objective scan's fits succeed; the objective plot is over the
// same parameter, with labelled axes, the current value and the automatic choice marked,
// failed fits marked, and a click on it sets the parameter. Before the fix the slider was
// disabled on r^3 (the sample's chosen model) and the plot showed two flat lines.
#include <QtTest>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QSlider>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>

#include <cmath>

#include "control_panel.h"
#include "document.h"
#include "main_window.h"
#include "plot_panel.h"
#include "plot_widget.h"
#include "test_sessions.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;

namespace {

// The r^3 model the document fits when lambda is fixed at `lambda` and nothing is chosen.
void useR3(MainWindow& w) {
  ControlPanel* panel = w.controlPanel();
  panel->kernelBox()->setCurrentIndex(panel->kernelBox()->findData(QStringLiteral("r3")));
  QVERIFY(w.document()->waitForIdle(60000));
  QCOMPARE(w.document()->options().kernel, Kernel::polyharmonic(3));
}

double overallMax(const Document& doc) { return doc.fitState()->evaluation->after.max; }

// Lets the plot paint so that its mapping (positionOf, clicks) is current.
void paint(QWidget* widget) {
  widget->repaint();
  QCoreApplication::processEvents();
}

}  // namespace

class TestParameterSlider : public QObject {
  Q_OBJECT

 private slots:
  void lambdaSliderDrivesR3() {
    MainWindow w;
    w.setInteractive(false);
    w.resize(1280, 860);
    w.show();
    test::openTestSite(w);
    useR3(w);
    ControlPanel* panel = w.controlPanel();
    Document* doc = w.document();
    // Enabled, named, in the kernel's units, with lambda/phi(h).
    QVERIFY(panel->r2Slider()->isEnabled());
    QCOMPARE(panel->sliderParameter(), FreeParameter::Smoothing);
    QCOMPARE(panel->parameterNameLabel()->text(), QStringLiteral("λ"));
    QCOMPARE(panel->parameterUnitLabel()->text(), QStringLiteral("cm³"));
    QVERIFY2(panel->parameterRatioLabel()->text().startsWith(QStringLiteral("λ/φ(h) = ")),
             qPrintable(panel->parameterRatioLabel()->text()));
    // Position 0 is lambda = 0; the rest is log-spaced over core's range (1e-3..1e2 phi(h)).
    QCOMPARE(panel->sliderToR2(0), 0.0);
    const double scale = doc->parameterScale();
    QVERIFY(scale > 0.0);
    const auto range = panel->sliderRange();
    QVERIFY(range.first <= 1e-3 * scale * (1 + 1e-9));
    QVERIFY(range.second >= 1e2 * scale * (1 - 1e-9));
    // Moving it fixes lambda, chooses nothing, keeps the kernel, and moves the tracks.
    double lowMax = 0.0, highMax = 0.0;
    for (int pos : {ControlPanel::kSliderSteps / 2, 0, ControlPanel::kSliderSteps}) {
      panel->r2Slider()->setValue(pos);
      QVERIFY(doc->waitForIdle(20000));
      QVERIFY2(doc->fitState()->ok(), qPrintable(doc->fitState()->error));
      QCOMPARE(doc->spec().smoothing.origin, PartOrigin::User);
      QCOMPARE(doc->spec().method, R2Method::Fixed);
      QCOMPARE(doc->options().kernel, Kernel::polyharmonic(3));
      QCOMPARE(doc->options().smoothing, panel->sliderToR2(pos));
      if (pos == 0) lowMax = overallMax(*doc);
      if (pos == ControlPanel::kSliderSteps) highMax = overallMax(*doc);
    }
    // Not the "13.13 to 13.16 cm" of the report: lambda changes the correction.
    QVERIFY2(std::abs(highMax - lowMax) > 0.1, qPrintable(QStringLiteral("%1 vs %2").arg(lowMax).arg(highMax)));
    // The spin box shows the slider's value.
    QCOMPARE(panel->r2SpinBox()->value(), std::round(doc->options().smoothing * 1e4) / 1e4);
  }

  void objectivePlotIsOverLambdaAndAClickSetsIt() {
    MainWindow w;
    w.setInteractive(false);
    w.resize(1280, 860);
    w.show();
    test::openTestSite(w);
    useR3(w);
    Document* doc = w.document();
    PlotWidget* plot = w.plotPanel()->objectivePlot();
    QVERIFY(doc->waitForIdle(60000));
    const CurvesOutcome& c = doc->curves();
    QCOMPARE(c.parameter, FreeParameter::Smoothing);
    QVERIFY(plot->title().contains(QStringLiteral("λ")));
    QVERIFY2(plot->xLabel().contains(QStringLiteral("λ (cm³)")), qPrintable(plot->xLabel()));
    QVERIFY(plot->yLabel().contains(QStringLiteral("cm")));
    QCOMPARE(plot->series().size(), 2);  // leave-one-out and the tracks
    // Not flat: the leave-one-out error moves by more than 1 % over the range.
    double lo = INFINITY, hi = 0.0;
    for (double v : c.loocv.objective) if (std::isfinite(v)) { lo = std::min(lo, v); hi = std::max(hi, v); }
    QVERIFY2(hi > 1.01 * lo, qPrintable(QStringLiteral("%1..%2").arg(lo).arg(hi)));
    // The marker is the current lambda; the leave-one-out minimum is a guide.
    QVERIFY(plot->marker());
    QCOMPARE(*plot->marker(), doc->options().smoothing);
    bool hasLooGuide = false;
    for (const auto& g : plot->guides()) hasLooGuide |= g.x == c.loocvBest;
    QVERIFY(hasLooGuide);
    // A click at a scanned value sets lambda there (to the pixel's resolution).
    paint(plot);
    const double target = c.loocv.r2[c.loocv.r2.size() / 3];
    const auto at = plot->positionOf(target);
    QVERIFY(at);
    QTest::mouseClick(plot, Qt::LeftButton, Qt::NoModifier, *at);
    QVERIFY(doc->waitForIdle(20000));
    QCOMPARE(doc->spec().smoothing.origin, PartOrigin::User);
    const double got = doc->options().smoothing;
    QVERIFY2(std::abs(std::log(got / target)) < 0.05, qPrintable(QStringLiteral("%1 vs %2").arg(got).arg(target)));
  }

  void hmqSliderRangeIsWhereFitsSucceed() {
    // The bundled AC sample, where the old top of the slider (R^2 = (10 h)^2 = 1.3e5 cm^2)
    // failed: "node residual 0.00039".
    MainWindow w;
    w.setInteractive(false);
    w.resize(1280, 860);
    w.show();
    QVERIFY(w.openSnapshotFile(test::sampleFile("ac/snapshot.csv"), true));
    QVERIFY(w.document()->waitForIdle(60000));
    ControlPanel* panel = w.controlPanel();
    Document* doc = w.document();
    panel->kernelBox()->setCurrentIndex(panel->kernelBox()->findData(QStringLiteral("hmq")));
    QVERIFY(doc->waitForIdle(60000));
    QCOMPARE(panel->sliderParameter(), FreeParameter::R2);
    QCOMPARE(panel->parameterNameLabel()->text(), QStringLiteral("R²"));
    QCOMPARE(panel->parameterUnitLabel()->text(), QStringLiteral("cm²"));
    QVERIFY(panel->parameterRatioLabel()->text().startsWith(QStringLiteral("R/h = ")));
    // The kernel started at its own values: lambda 0 (not r^3's), R^2 positive.
    QCOMPARE(doc->options().smoothing, 0.0);
    QVERIFY(doc->options().r2 > 0.0);
    // Once the scan is in, the range is where its fits succeeded, and every position of
    // the slider fits (the report: the top of the slider failed).
    QVERIFY(doc->curves().usable);
    // The scan's top failed here, so the range was narrowed below core's search range.
    QVERIFY(panel->sliderRange().second < doc->r2Range().second);
    PlotWidget* plot = w.plotPanel()->objectivePlot();
    QCOMPARE(plot->failedX().isEmpty(), doc->curves().usable->second >= doc->curves().loocv.r2.back() &&
                                             doc->curves().usable->first <= doc->curves().loocv.r2.front());
    for (int pos : {0, ControlPanel::kSliderSteps / 2, ControlPanel::kSliderSteps}) {
      panel->r2Slider()->setValue(pos);
      QVERIFY(doc->waitForIdle(20000));
      QVERIFY2(doc->fitState()->ok(), qPrintable(QStringLiteral("position %1: %2").arg(pos).arg(doc->fitState()->error)));
      QCOMPARE(doc->spec().method, R2Method::Fixed);
      QCOMPARE(doc->options().r2, panel->sliderToR2(pos));
    }
  }

  void failedFitsAreMarked() {
    // The plot's crosses are exactly the scanned values whose objective is +inf.
    MainWindow w;
    w.setInteractive(false);
    w.show();
    test::openTestSite(w);
    ControlPanel* panel = w.controlPanel();
    Document* doc = w.document();
    panel->kernelBox()->setCurrentIndex(panel->kernelBox()->findData(QStringLiteral("hmq")));
    QVERIFY(doc->waitForIdle(60000));
    QVector<double> failed;
    for (const R2Curve* curve : {&doc->curves().loocv, &doc->curves().tracks})
      for (std::size_t k = 0; k < curve->r2.size(); ++k)
        if (!std::isfinite(curve->objective[k])) failed.push_back(curve->r2[k]);
    QCOMPARE(w.plotPanel()->objectivePlot()->failedX(), failed);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("fieldcal-test"));
  QApplication::setApplicationName(QStringLiteral("fieldcal-test-parameter-slider"));
  TestParameterSlider t;
  return QTest::qExec(&t, argc, argv);
}
#include "test_parameter_slider.moc"
