// The Document's model specification: opening fits recommendedSpec() as `fieldcal-cli
// fit` does (the same model and record as core recommendFit); an R^2 edit keeps what was
// chosen, a part edit fixes that part and chooses the rest again, Best model frees every
// part; the specification outlives the snapshot; the measured freezer set falls back to
// no correction and says so.
#include <QtTest>

#include <cmath>

#include "document.h"
#include "fieldcal/select/recommended_fit.h"
#include "fieldcal/select/trust_map.h"
#include "test_sessions.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;
using test::expected;
using test::load;
using test::sameModel;
using test::shown;

class TestDocumentSpec : public QObject {
  Q_OBJECT



 private slots:
  void r2EditKeepsTheChosenModel() {
    // After the automatic choice, moving R^2 fixes it and keeps what was chosen (kernel,
    // target, tail with their origin "chosen"); nothing is chosen again (method fixed).
    Document doc;
    QVERIFY(load(doc, false));
    const ModelSpec chosen = shown(doc).spec;
    QVERIFY(chosen.kernel.value.usesR2());  // the test site chooses a multiquadric
    doc.setR2(2000.0);
    QVERIFY(doc.waitForIdle());
    const ModelSpec request = doc.spec();
    QCOMPARE(request.method, R2Method::Fixed);
    QCOMPARE(request.r2.origin, PartOrigin::User);
    QCOMPARE(request.r2.value, 2000.0);
    for (auto [part, was] : {std::pair{request.kernel.origin, chosen.kernel.origin},
                             std::pair{request.target.origin, chosen.target.origin},
                             std::pair{request.tail.origin, chosen.tail.origin}})
      QCOMPARE(part, was);
    QCOMPARE(request.kernel.value, chosen.kernel.value);
    QCOMPARE(request.target.value, chosen.target.value);
    QCOMPARE(request.tail.value, chosen.tail.value);
    const RecommendedFit core = expected(doc, request);
    QCOMPARE(shown(doc).spec, core.spec);
    QCOMPARE(doc.fitState()->options.r2, 2000.0);
    QVERIFY(!doc.fitState()->withLoocv);  // the live preview skips the leave-one-out figure
    QVERIFY(doc.modelSelectionStale());   // the table shows what cross-validation chose
  }

  void partEditsFixOnePartAndChooseTheRest() {
    Document doc;
    QVERIFY(load(doc, false));
    // A kernel from the controls: exactly `fieldcal-cli fit --kernel r3`.
    doc.setKernel(Kernel::polyharmonic(3));
    ModelSpec cli = recommendedSpec();
    cli.kernel.fix(Kernel::polyharmonic(3));
    QCOMPARE(doc.spec(), cli);
    QVERIFY(doc.waitForIdle(20000));
    QCOMPARE(shown(doc).spec, expected(doc, cli).spec);
    QCOMPARE(doc.resolvedSpec().kernel.origin, PartOrigin::User);
    // Then lambda: both are the user's now, the rest is chosen again.
    doc.setSmoothing(10.0);
    cli.smoothing.fix(10.0);
    QCOMPARE(doc.spec(), cli);
    QVERIFY(doc.waitForIdle(20000));
    QCOMPARE(doc.options().smoothing, 10.0);
    // A simple form frees what it does not have; auto chooses the form again.
    doc.setForm(ModelForm::Affine);
    ModelSpec affine = recommendedSpec();
    affine.form.fix(ModelForm::Affine);
    QCOMPARE(doc.spec(), affine);
    QVERIFY(doc.waitForIdle(20000));
    QCOMPARE(doc.resolvedSpec().form.value, ModelForm::Affine);
    QCOMPARE(doc.fitState()->fit->model.form, ModelForm::Affine);
    doc.setForm(std::nullopt);
    QCOMPARE(doc.spec(), recommendedSpec());
    // A tail fixed below what a kernel needs is raised to it (r^3: linear).
    doc.setTail(PolyTail::None);
    doc.setKernel(Kernel::polyharmonic(3));
    QCOMPARE(doc.spec().tail.value, PolyTail::Linear);
    QVERIFY(doc.waitForIdle(20000));
    QVERIFY(doc.fitState()->ok());
    // Best model: every part free again, the rule kept.
    doc.setSelectionRule(SelectionRule::OneStandardError);
    doc.selectModel();
    ModelSpec best = recommendedSpec();
    best.rule = SelectionRule::OneStandardError;
    QCOMPARE(doc.spec(), best);
    QVERIFY(doc.waitForIdle(20000));
    QCOMPARE(shown(doc).spec, expected(doc, best).spec);
  }

  void selectsTheWholeModelLikeTheCli() {
    Document doc;
    QVERIFY(load(doc));
    doc.setKernel(Kernel::polyharmonic(1));  // something of the user's, which Best model frees
    QVERIFY(doc.waitForIdle(30000));
    doc.setModified(false);
    QSignalSpy done(&doc, &Document::fitFinished);
    doc.selectModel();
    QVERIFY(doc.waitForIdle(30000));
    QCOMPARE(done.count(), 1);
    QCOMPARE(doc.spec(), recommendedSpec());
    const RecommendedFit core = expected(doc, recommendedSpec());
    QCOMPARE(shown(doc).spec, core.spec);
    QCOMPARE(doc.options().r2, core.spec.r2.value);
    QCOMPARE(doc.options().smoothing, core.spec.smoothing.value);
    QVERIFY(doc.modelSelection());
    QCOMPARE(doc.modelSelection()->chosen, core.selection->chosen);
    // The exported calibration records the choice as the CLI does: the criterion and each
    // candidate's parameters and held-out figures.
    QString error;
    const auto cal = doc.makeCurrentCalibration(&error);
    QVERIFY2(cal, qPrintable(error));
    QCOMPARE(cal->selection.criterion, core.record.criterion);
    QCOMPARE(cal->selection.candidates.size(), core.record.candidates.size());
    for (std::size_t i = 0; i < core.record.candidates.size(); ++i) {
      QCOMPARE(cal->selection.candidates[i].model, core.record.candidates[i].model);
      QCOMPARE(cal->selection.candidates[i].smoothing, core.record.candidates[i].smoothing);
      QCOMPARE(cal->selection.candidates[i].heldOutMean, core.record.candidates[i].heldOutMean);
    }
    QCOMPARE(cal->spec, core.spec);
    QVERIFY(doc.fitState()->ok());
    QVERIFY(doc.isModified());
  }

  void openingChoosesTheWholeModelLikeTheCli() {
    Document doc;
    QSignalSpy changed(&doc, &Document::modelSelectionChanged);
    QVERIFY(load(doc));
    QVERIFY(doc.modelSelection());
    QVERIFY(!doc.modelSelectionStale());
    QVERIFY(!doc.isModified());  // an automatic choice, not the user's
    const RecommendedFit core = expected(doc, recommendedSpec());
    const ModelSelection& got = *doc.modelSelection();
    QCOMPARE(shown(doc).spec, core.spec);
    QVERIFY(sameModel(doc.resolvedSpec(), core.spec));
    QCOMPARE(got.candidates.size(), core.selection->candidates.size());
    for (std::size_t i = 0; i < got.candidates.size(); ++i) {
      QCOMPARE(got.candidates[i].name, core.selection->candidates[i].name);
      QCOMPARE(got.candidates[i].heldOut.mean, core.selection->candidates[i].heldOut.mean);
    }
    // Opening the tracks (beside it) evaluates the same fit: nothing is chosen again.
    const auto before = doc.fitState()->recommended;
    QString error;
    QVERIFY(doc.openTracks(test::dataFile("tracks.csv"), &error));
    QVERIFY(doc.waitForIdle());
    QCOMPARE(doc.fitState()->recommended, before);
    QVERIFY(doc.fitState()->evaluation);

    // Fixing a part chooses again among the candidates that agree with it (none does here:
    // one made of the fixed tail and the defaults), and the table shows that choice.
    int count = changed.count();
    doc.setTail(PolyTail::Constant);
    QVERIFY(doc.waitForIdle());
    QVERIFY(!doc.modelSelectionStale());
    QVERIFY(changed.count() > count);
    QCOMPARE(doc.modelSelection()->candidates.size(), std::size_t(1));
    QCOMPARE(doc.modelSelection()->chosenCandidate().name, std::string("hmq/displacement/constant"));
    // Moving R^2 makes it stale; choosing the whole model again makes it current.
    count = changed.count();
    doc.setR2(1000.0);
    QVERIFY(doc.waitForIdle());
    QVERIFY(doc.modelSelectionStale());
    QVERIFY(changed.count() > count);
    doc.selectModel();
    QVERIFY(doc.waitForIdle(30000));
    QVERIFY(!doc.modelSelectionStale());
    QCOMPARE(shown(doc).spec, core.spec);

    // A new snapshot clears it until its own selection arrives.
    QVERIFY(doc.openSnapshot(test::dataFile("repeat.csv"), &error));
    QVERIFY(!doc.modelSelection());
    QVERIFY(doc.waitForIdle(30000));
    QVERIFY(doc.modelSelection());
  }

  void theSpecificationOutlivesTheSnapshot() {
    // A specification set before opening (restored settings, --r2) is what opening fits.
    Document doc;
    ModelSpec spec = recommendedSpec();
    spec.target.fix(Target::Position);
    spec.tail.fix(PolyTail::None);
    doc.setSpec(spec, false);
    QVERIFY(load(doc, false));
    QCOMPARE(doc.spec(), spec);
    QCOMPARE(doc.resolvedSpec().target.value, Target::Position);  // kept
    QCOMPARE(doc.resolvedSpec().tail.value, PolyTail::None);
    QCOMPARE(shown(doc).spec, expected(doc, spec).spec);
    QCOMPARE(QString::fromStdString(shown(doc).record.method), QStringLiteral("auto"));
    QVERIFY(!doc.isModified());
    // And the next snapshot is fitted with it too.
    QString error;
    QVERIFY(doc.openSnapshot(test::dataFile("repeat.csv"), &error));
    QVERIFY(doc.waitForIdle(30000));
    QCOMPARE(doc.spec(), spec);
    QCOMPARE(doc.resolvedSpec().target.value, Target::Position);
  }

  void freezerFallsBackToNoCorrection() {
    // The measured freezer set: no interpolant predicts held-out nodes better than leaving
    // the readings alone, so the recommended fit applies no correction and says so.
    const QString sample = test::sampleFile("measured/fob-freezer-right/snapshot.csv");
    if (!QFileInfo::exists(sample)) QSKIP("bundled measured set not present");
    Document doc;
    QString error;
    QVERIFY2(doc.openSnapshot(sample, &error), qPrintable(error));
    QVERIFY(doc.waitForIdle(30000));
    const RecommendedFit& r = shown(doc);
    QCOMPARE(r.spec.form.value, ModelForm::None);
    QCOMPARE(QString::fromStdString(r.spec.form.criterion), QStringLiteral("do_no_harm"));
    QVERIFY(r.record.fellBack);
    QCOMPARE(doc.fitState()->fit->model.form, ModelForm::None);
    QVERIFY(!r.notes.empty());
    QVERIFY(QString::fromStdString(r.notes.front()).startsWith(QStringLiteral("do no harm")));
    // No correction: every reading comes back as it was.
    const Eigen::Vector3d p = doc.snapshot()->nodes[3].measPos;
    QCOMPARE(doc.fitState()->corrector->correct(p), p);
    // No R^2 to mark, nothing scanned; the trust map is that of no correction (each
    // node's error left alone: its distortion).
    QVERIFY(doc.curves().loocv.r2.empty());
    QCOMPARE(doc.curves().form, ModelForm::None);
    doc.setTrustMapEnabled(true);
    QVERIFY(doc.waitForIdle());
    QVERIFY2(doc.trustMap() && doc.trustMap()->ok(), qPrintable(doc.trustMap() ? doc.trustMap()->error : QString()));
    QCOMPARE(doc.trustMap()->errors->rms(), ErrorEstimate(*doc.problem(), r.spec).rms());
    // Moving R^2 asks for an interpolant (the default one, at that R^2).
    doc.setR2(400.0);
    QVERIFY(doc.waitForIdle());
    QCOMPARE(doc.fitState()->fit->model.form, ModelForm::Interpolant);
    QCOMPARE(doc.options().r2, 400.0);
  }
};

QTEST_GUILESS_MAIN(TestDocumentSpec)
#include "test_document_spec.moc"
