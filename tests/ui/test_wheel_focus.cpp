// The mouse wheel over the Calibration panel's controls edits them only once they have
// focus (issue 27): over an unfocused combo box, spin box or slider it changes nothing, so
// scrolling the dock never refits the model by accident. Focused, the wheel works as usual.
#include <QtTest>

#include <QAbstractSpinBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QSlider>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>
#include <QWheelEvent>

#include "control_panel.h"
#include "document.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;

namespace {
// One notch of the wheel (down) over the middle of `w`, delivered as QApplication would.
void wheel(QWidget* w) {
  const QPointF at(w->width() / 2.0, w->height() / 2.0);
  QWheelEvent e(at, w->mapToGlobal(at.toPoint()), QPoint(), QPoint(0, -120), Qt::NoButton, Qt::NoModifier,
                Qt::NoScrollPhase, false);
  QApplication::sendEvent(w, &e);
}
}  // namespace

class TestWheelFocus : public QObject {
  Q_OBJECT

 private slots:
  void wheelOverUnfocusedControlsChangesNothing() {
    Document doc;
    QString error;
    QVERIFY2(doc.openSnapshot(test::dataFile("snapshot.csv"), &error), qPrintable(error));
    ControlPanel panel(&doc);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    QComboBox* kernel = panel.kernelBox();
    QDoubleSpinBox* smoothing = panel.smoothingBox();
    QVERIFY(kernel && smoothing);
    kernel->setEnabled(true);
    smoothing->setEnabled(true);
    const int kernelBefore = kernel->currentIndex();
    const double smoothingBefore = smoothing->value();
    const ModelSpec specBefore = doc.spec();
    panel.setFocus();
    for (int i = 0; i < 3; ++i) {
      wheel(kernel);
      wheel(smoothing);
    }
    QCOMPARE(kernel->currentIndex(), kernelBefore);
    QCOMPARE(smoothing->value(), smoothingBefore);
    QCOMPARE(doc.spec(), specBefore);
    for (QWidget* w : panel.findChildren<QComboBox*>()) QCOMPARE(w->focusPolicy(), Qt::StrongFocus);
    for (QWidget* w : panel.findChildren<QAbstractSpinBox*>()) QCOMPARE(w->focusPolicy(), Qt::StrongFocus);
    for (QWidget* w : panel.findChildren<QSlider*>()) QCOMPARE(w->focusPolicy(), Qt::StrongFocus);
  }

  void wheelOverAFocusedControlStillEditsIt() {
    Document doc;
    QString error;
    QVERIFY2(doc.openSnapshot(test::dataFile("snapshot.csv"), &error), qPrintable(error));
    ControlPanel panel(&doc);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    QComboBox* rule = panel.selectionRuleBox();
    QVERIFY(rule && rule->count() > 1);
    rule->setEnabled(true);
    rule->setCurrentIndex(0);
    // Under Xvfb there is no window manager to activate the window: Qt is told directly.
    QApplication::setActiveWindow(&panel);
    rule->setFocus(Qt::MouseFocusReason);
    QTRY_VERIFY(rule->hasFocus());
    wheel(rule);
    QCOMPARE(rule->currentIndex(), 1);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  TestWheelFocus t;
  return QTest::qExec(&t, argc, argv);
}
#include "test_wheel_focus.moc"
