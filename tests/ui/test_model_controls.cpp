// The model's controls under Xvfb: each edits the document's specification (a part
// fixed, the rest chosen again by core recommendFit) and shows the choice: the form,
// kernel, target and tail boxes with where each part came from, the model table with
// the held-out figures and the chosen row, the do-no-harm note and status bar message of
// a fallback, the tail in the plane of planar nodes, the rule box; the specification
// survives a restart through QSettings.
#include <QtTest>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QSettings>
#include <QSlider>
#include <QStandardItemModel>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTableWidget>
#include <QVTKOpenGLNativeWidget.h>

#include "control_panel.h"
#include "document.h"
#include "fieldcal/select/recommended_fit.h"
#include "main_window.h"
#include "test_sessions.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;
using test::openTestSite;

namespace {

// Opens the test snapshot and waits for what opening starts (the recommended fit).
bool openAndSettle(Document& doc, QString* error) {
  return doc.openSnapshot(test::dataFile("snapshot.csv"), error) && doc.waitForIdle(20000);
}

}  // namespace

class TestModelControls : public QObject {
  Q_OBJECT


 private slots:
  void bestModelButtonAppliesTheCoreChoice() {
    Document doc;
    ControlPanel panel(&doc);
    panel.show();
    QString error;
    QVERIFY(openAndSettle(doc, &error));  // chooses the model
    // Picking a polyharmonic kernel fixes it; the slider then drives lambda (r^3 has no
    // R²; test_parameter_slider has the rest); the tail is chosen with it.
    panel.kernelBox()->setCurrentIndex(panel.kernelBox()->findData(QStringLiteral("r3")));
    QCOMPARE(doc.spec().kernel.value, Kernel::polyharmonic(3));
    QCOMPARE(doc.spec().kernel.origin, PartOrigin::User);
    QCOMPARE(doc.spec().method, R2Method::Auto);
    QVERIFY(doc.waitForIdle(20000));
    QCOMPARE(doc.options().kernel.family, KernelFamily::Polyharmonic);
    QCOMPARE(doc.options().poly, PolyTail::Linear);
    QVERIFY(panel.r2Slider()->isEnabled());
    QCOMPARE(panel.sliderParameter(), FreeParameter::Smoothing);
    QVERIFY(!panel.methodButton(R2Method::Franke)->isEnabled());
    QVERIFY(!panel.methodButton(R2Method::Loocv)->isEnabled());
    QVERIFY(doc.fitState()->ok());
    // Best model frees it again: the default request and the core's choice for it.
    QTest::mouseClick(panel.bestModelButton(), Qt::LeftButton);
    QCOMPARE(doc.spec(), recommendedSpec());
    QVERIFY(doc.waitForIdle(20000));
    const RecommendedFit core = recommendFit(*doc.problem(), recommendedSpec(), {});
    QCOMPARE(modelName(doc.options()), modelName(core.spec.fitOptions()));
    QVERIFY(panel.r2Slider()->isEnabled());  // R² or lambda, whichever the kernel has
    QCOMPARE(panel.methodButton(R2Method::Loocv)->isEnabled(), core.spec.kernel.value.usesR2());
    // The boxes show the chosen parts, and say they were chosen.
    QCOMPARE(panel.kernelBox()->currentData().toString(), QString::fromStdString(core.spec.kernel.value.name()));
    QCOMPARE(panel.formBox()->currentIndex(), 0);  // auto
    QVERIFY(panel.formBox()->currentText().contains(QStringLiteral("interpolant")));
  }

  void largeSmoothingSurvivesTheControls() {
    // r^3's automatic smoothing reaches 30 h^3: 3·10^9 for a site in mm. Editing another
    // control must not clamp a lambda the user fixed.
    Document doc;
    ControlPanel panel(&doc);
    QString error;
    QVERIFY(openAndSettle(doc, &error));  // chooses the model
    ModelSpec spec = recommendedSpec();
    spec.kernel.fix(Kernel::polyharmonic(3));
    spec.smoothing.fix(2.5e9);
    doc.setSpec(spec);
    QVERIFY(doc.waitForIdle());
    QCOMPARE(panel.smoothingBox()->value(), 2.5e9);
    QComboBox* target = panel.targetBox();
    target->setCurrentIndex(target->currentIndex() == 0 ? 1 : 0);
    QVERIFY(doc.waitForIdle());
    QCOMPARE(doc.spec().smoothing.value, 2.5e9);
    QCOMPARE(doc.spec().smoothing.origin, PartOrigin::User);
    QCOMPARE(doc.options().smoothing, 2.5e9);
    QCOMPARE(doc.spec().kernel.value, Kernel::polyharmonic(3));
  }

  void modelTableListsTheCandidates() {
    Document doc;
    ControlPanel panel(&doc);
    panel.show();
    QString error;
    QVERIFY(openAndSettle(doc, &error));  // chooses the model
    QVERIFY(doc.modelSelection());
    const ModelSelection& ms = *doc.modelSelection();
    QTableWidget* table = panel.modelTable();
    QCOMPARE(table->rowCount(), int(ms.candidates.size()));
    QCOMPARE(table->columnCount(), ControlPanel::kModelColumns);
    // Exactly one row is marked, and it is the one the rule chose: with the default rule
    // (minimum), the smallest held-out mean error.
    QCOMPARE(QString::fromStdString(ms.criterion), QStringLiteral("kfold_mean_error"));
    QCOMPARE(QString::fromStdString(ms.rule), QStringLiteral("minimum"));
    auto g = [](double v, int digits) { return QString::number(v, 'g', digits); };
    int marked = -1, smallest = 0;
    for (int r = 0; r < table->rowCount(); ++r) {
      const ModelCandidate& c = ms.candidates[std::size_t(r)];
      QCOMPARE(table->item(r, 0)->data(Qt::UserRole + 1).toString(), QString::fromStdString(c.name));
      QVERIFY(table->item(r, 0)->toolTip().startsWith(QString::fromStdString(c.name)));
      QCOMPARE(table->item(r, 3)->text(), g(c.heldOut.mean, 3) + QStringLiteral("\u2009±\u2009") + g(c.heldOut.se, 2));
      QCOMPARE(table->item(r, 4)->text(), g(c.heldOut.p95, 3));
      QCOMPARE(table->item(r, 5)->text(), g(c.heldOut.max, 3));
      QCOMPARE(table->item(r, 6)->text(), g(c.effectiveDof, 3));
      if (c.form != ModelForm::Interpolant) QCOMPARE(table->item(r, 1)->text(), QStringLiteral("—"));
      if (table->item(r, 0)->data(Qt::UserRole).toBool()) {
        QCOMPARE(marked, -1);
        marked = r;
        QVERIFY(table->item(r, 0)->text().startsWith(QStringLiteral("✔")));
        QVERIFY(table->item(r, 0)->font().bold());
      }
      if (c.score < ms.candidates[std::size_t(smallest)].score) smallest = r;
    }
    QCOMPARE(marked, int(ms.chosen));
    QCOMPARE(marked, smallest);
    QVERIFY(!table->isColumnHidden(6));
    QVERIFY(table->isColumnHidden(7));  // no candidate failed
    QVERIFY(panel.modelLabel()->text().contains(QString::fromStdString(modelName(doc.fitState()->recommended->spec))));
    QVERIFY(!panel.modelLabel()->text().contains(QStringLiteral("Stale")));
    QVERIFY(!panel.modelNoteLabel()->isVisible());  // an interpolant: no fallback to report
    // Moving R² keeps the table but marks it stale.
    panel.r2SpinBox()->setValue(1000.0);
    QVERIFY(doc.waitForIdle());
    QVERIFY(doc.modelSelectionStale());
    QCOMPARE(table->rowCount(), int(ms.candidates.size()));
    QVERIFY2(panel.modelLabel()->text().contains(QStringLiteral("Stale")), qPrintable(panel.modelLabel()->text()));
  }

  void selectionRuleBoxRerunsTheChoiceWithThatRule() {
    Document doc;
    ControlPanel panel(&doc);
    panel.show();
    QString error;
    QVERIFY(openAndSettle(doc, &error));  // chooses the model
    QCOMPARE(QString::fromStdString(doc.modelSelection()->rule), QStringLiteral("minimum"));
    QCOMPARE(panel.selectionRuleBox()->currentData().toInt(), int(SelectionRule::Minimum));
    panel.selectionRuleBox()->setCurrentIndex(panel.selectionRuleBox()->findData(int(SelectionRule::OneStandardError)));
    QVERIFY(doc.waitForIdle(20000));
    QCOMPARE(doc.selectionRule(), SelectionRule::OneStandardError);
    const ModelSelection& ms = *doc.modelSelection();
    QCOMPARE(QString::fromStdString(ms.rule), QStringLiteral("one_standard_error"));
    // The core's choice with that rule: fit --selection-rule 1se.
    ModelSpec spec = recommendedSpec();
    spec.rule = SelectionRule::OneStandardError;
    QCOMPARE(doc.spec(), spec);
    const RecommendedFit core = recommendFit(*doc.problem(), spec, {});
    QCOMPARE(ms.chosen, core.selection->chosen);
    QCOMPARE(doc.fitState()->recommended->spec, core.spec);
    // The exported calibration records the rule.
    const auto cal = doc.makeCurrentCalibration(&error);
    QVERIFY2(cal, qPrintable(error));
    QCOMPARE(QString::fromStdString(cal->selection.rule), QStringLiteral("one_standard_error"));
    QCOMPARE(cal->spec.rule, SelectionRule::OneStandardError);
  }

  void fallbackToNoCorrectionIsShown() {
    // The measured freezer set: cross-validation keeps no correction (do no harm); the
    // status bar, the model table and the form box say so.
    MainWindow w;
    w.setInteractive(false);
    w.setPersistSettings(false);
    w.show();
    QVERIFY2(w.openSample(QStringLiteral("fob-freezer-right")), qPrintable(w.lastError()));
    QVERIFY(w.document()->waitForIdle(30000));
    QVERIFY(!w.document()->tracks());  // a measured set has none
    const RecommendedFit& r = *w.document()->fitState()->recommended;
    QVERIFY(r.record.fellBack);
    QCOMPARE(r.spec.form.value, ModelForm::None);
    QVERIFY2(w.fitNotes().startsWith(QStringLiteral("do no harm")), qPrintable(w.fitNotes()));
    QVERIFY2(w.statusBar()->currentMessage().startsWith(QStringLiteral("do no harm")),
             qPrintable(w.statusBar()->currentMessage()));
    ControlPanel* panel = w.controlPanel();
    QTableWidget* table = panel->modelTable();
    const ModelSelection& ms = *w.document()->modelSelection();
    QVERIFY(ms.fellBack);
    const int row = int(ms.chosen);
    QCOMPARE(table->item(row, 0)->data(Qt::UserRole + 1).toString(), QStringLiteral("none"));
    QVERIFY(table->item(row, 0)->data(Qt::UserRole).toBool());
    QVERIFY(table->item(row, 0)->font().bold());
    QVERIFY(panel->modelNoteLabel()->isVisible());
    QVERIFY2(panel->modelNoteLabel()->text().contains(QStringLiteral("do no harm")), qPrintable(panel->modelNoteLabel()->text()));
    QVERIFY(panel->modelLabel()->text().contains(QStringLiteral("none")));
    QCOMPARE(panel->formBox()->currentIndex(), 0);
    QVERIFY2(panel->formBox()->currentText().contains(QStringLiteral("none")), qPrintable(panel->formBox()->currentText()));
    QCOMPARE(panel->kernelBox()->currentIndex(), -1);  // no correction has no kernel
    QVERIFY(!panel->r2Slider()->isEnabled());
    // Asking for an interpolant: the form is the user's, the rest chosen among interpolants.
    panel->formBox()->setCurrentIndex(panel->formBox()->findData(int(ModelForm::Interpolant)));
    QVERIFY(w.document()->waitForIdle(30000));
    QCOMPARE(w.document()->spec().form.origin, PartOrigin::User);
    QCOMPARE(w.document()->fitState()->fit->model.form, ModelForm::Interpolant);
    QVERIFY(!panel->modelNoteLabel()->isVisible());
    QVERIFY(!w.statusBar()->currentMessage().startsWith(QStringLiteral("do no harm")));
    QVERIFY(panel->kernelBox()->currentIndex() >= 0);
    // And back to a simple form chosen by hand.
    panel->formBox()->setCurrentIndex(panel->formBox()->findData(int(ModelForm::Affine)));
    QVERIFY(w.document()->waitForIdle(30000));
    QCOMPARE(w.document()->fitState()->fit->model.form, ModelForm::Affine);
    QCOMPARE(panel->formBox()->currentData().toInt(), int(ModelForm::Affine));
  }

  void planarSetsOfferTheTailInThePlane() {
    MainWindow w;
    w.setInteractive(false);
    w.setPersistSettings(false);
    w.show();
    QVERIFY2(w.openSample(QStringLiteral("fob-desk-left")), qPrintable(w.lastError()));
    QVERIFY(w.document()->waitForIdle(30000));
    QVERIFY(w.document()->problem()->planar());
    // The planar note in the status bar.
    QVERIFY2(w.fitNotes().contains(QStringLiteral("one plane")), qPrintable(w.fitNotes()));
    QComboBox* tail = w.controlPanel()->tailBox();
    const int plane = tail->findData(QStringLiteral("plane"));
    auto* items = qobject_cast<QStandardItemModel*>(tail->model());
    QVERIFY(items && items->item(plane)->isEnabled());
    tail->setCurrentIndex(plane);  // fit --poly plane
    QVERIFY(w.document()->waitForIdle(30000));
    QVERIFY(w.document()->spec().tailInPlane);
    QCOMPARE(w.document()->spec().tail.origin, PartOrigin::User);
    QVERIFY(w.document()->options().tailInPlane);
    QCOMPARE(tail->currentIndex(), plane);
    QVERIFY2(w.fitNotes().contains(QStringLiteral("fitted in the plane")), qPrintable(w.fitNotes()));
    // Not for a lattice (the specification outlives the snapshot: free the tail first).
    w.document()->selectModel();
    QVERIFY(w.openSample(QStringLiteral("ac")));
    QVERIFY(w.document()->waitForIdle(30000));
    QVERIFY(!w.document()->problem()->planar());
    QVERIFY(!items->item(plane)->isEnabled());
  }

  void specificationSurvivesARestart() {
    // Every part with its origin, lambda and a fixed R^2 included, through QSettings (the
    // tests' own settings scope: organisation fieldcal-test, XDG_CONFIG_HOME in the build).
    QSettings().clear();
    ModelSpec spec = recommendedSpec();
    spec.kernel.fix(Kernel::rmq());
    spec.r2.fix(777.25);
    spec.smoothing.fix(0.125);
    spec.rule = SelectionRule::OneStandardError;
    spec.folds = 5;
    spec.foldSeed = 42;
    spec.method = R2Method::Fixed;
    {
      MainWindow w;
      w.setInteractive(false);
      w.show();
      w.document()->setSpec(spec);
      w.document()->setModified(false);
      QVERIFY(w.close());
    }
    {
      MainWindow w2;
      w2.setInteractive(false);
      w2.restoreSettings();
      QCOMPARE(w2.document()->spec(), spec);
      QCOMPARE(w2.document()->spec().smoothing.value, 0.125);
      // And the restored session fits with it.
      openTestSite(w2);
      QCOMPARE(w2.document()->options().smoothing, 0.125);
      QCOMPARE(w2.document()->options().r2, 777.25);
      w2.document()->setModified(false);
    }
    // A stored value that does not parse is ignored: the recommended default, no crash.
    for (const QString& bad : {QStringLiteral("{not json"), QStringLiteral("{\"method\": \"auto\"}"), QString()}) {
      QSettings().setValue(QStringLiteral("fit/spec"), bad);
      MainWindow w3;
      w3.setInteractive(false);
      w3.document()->setSpec(spec, false);
      w3.restoreSettings();
      QCOMPARE(w3.document()->spec(), recommendedSpec());
    }
    QSettings().clear();
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("fieldcal-test"));
  QApplication::setApplicationName(QStringLiteral("fieldcal-test-model-controls"));
  TestModelControls t;
  return QTest::qExec(&t, argc, argv);
}
#include "test_model_controls.moc"
