// The document/controller: loading (and refusing bad files without touching the
// session), off-thread refits with stale results dropped, R^2 choices and the trust map
// (each fit is core recommendFit of the document's ModelSpec; its edits are in
// test_document_spec), compare mode, and exports — the calibration is checked against the core, the C API and
// fieldcal-cli (test_cli_identity compares whole files).
#include <QtTest>

#include <QProcess>
#include <QTemporaryDir>

#include <cmath>
#include <fstream>

#include "document.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/fieldcal.h"
#include "fieldcal/quality/reading_quality.h"
#include "fieldcal/select/trust_map.h"
#include "test_sessions.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;
using test::expected;
using test::load;
using test::sameModel;
using test::shown;

class TestDocument : public QObject {
  Q_OBJECT



  // A few readings inside and around the lattice.
  static std::vector<Eigen::Vector3d> probes() {
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i < 9; ++i) p.emplace_back(3.0 + 14.7 * i, 7.5 + 11.1 * i, 2.0 + 9.3 * i);
    p.emplace_back(-20.0, 140.0, 95.0);
    return p;
  }

 private slots:
  void opensSnapshotAndFits() {
    Document doc;
    QSignalSpy fits(&doc, &Document::fitFinished);
    QSignalSpy changed(&doc, &Document::snapshotChanged);
    QVERIFY(load(doc, false));
    QCOMPARE(changed.count(), 1);
    QVERIFY(fits.count() >= 1);
    QVERIFY(doc.snapshot()->hasLattice());
    QCOMPARE(doc.snapshot()->nodes.size(), std::size_t(48));
    QCOMPARE(doc.unitName(), QStringLiteral("cm"));
    auto state = doc.fitState();
    QVERIFY(state && state->ok());
    QCOMPARE(state->generation, doc.generation());
    QCOMPARE(state->options.r2, doc.options().r2);
    QVERIFY(doc.nodeSpacing() > 30.0 && doc.nodeSpacing() < 50.0);
    QVERIFY(!doc.isModified());  // the automatic choice at load is not a user choice
    // The default request, `fieldcal-cli fit` with no options.
    QCOMPARE(doc.spec(), recommendedSpec());
    QVERIFY(doc.fitIsCurrent());
    QCOMPARE(QString::fromStdString(shown(doc).record.method), QStringLiteral("auto"));
    QVERIFY(sameModel(doc.resolvedSpec(), shown(doc).spec));
  }

  void badSnapshotLeavesSessionUnchanged() {
    Document doc;
    QVERIFY(load(doc));
    const auto before = doc.fitState();
    const QString path = doc.snapshotPath();
    QSignalSpy changed(&doc, &Document::snapshotChanged);
    QString error;
    QVERIFY(!doc.openSnapshot(test::dataFile("bad.csv"), &error));
    QVERIFY2(error.contains(QStringLiteral("bad.csv:4")), qPrintable(error));
    QVERIFY(!doc.openSnapshot(test::dataFile("does-not-exist.csv"), &error));
    QVERIFY(error.contains(QStringLiteral("does-not-exist.csv")));
    QVERIFY(!doc.openTracks(test::dataFile("bad.csv"), &error));
    // Parses, but two nodes share a measured position: refused, naming the file.
    QTemporaryDir dir;
    const QString dup = dir.filePath(QStringLiteral("duplicate.csv"));
    {
      QFile f(dup);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("true_x,true_y,true_z,meas_x,meas_y,meas_z\n0,0,0,1,1,1\n10,0,0,1,1,1\n0,10,0,0,11,0\n");
    }
    QVERIFY(!doc.openSnapshot(dup, &error));
    QVERIFY2(error.contains(QStringLiteral("duplicate.csv")), qPrintable(error));
    QCOMPARE(changed.count(), 0);
    QCOMPARE(doc.snapshotPath(), path);
    QVERIFY(doc.tracks() != nullptr);
    QCOMPARE(doc.fitState(), before);
    QVERIFY(!doc.busy());
  }

  void rapidRefitsKeepOnlyTheLatest() {
    Document doc;
    QVERIFY(load(doc));
    QSignalSpy started(&doc, &Document::fitStarted);
    QSignalSpy finished(&doc, &Document::fitFinished);
    const auto range = doc.r2Range();
    double last = 0.0;
    for (int i = 0; i < 200; ++i) {  // a fast slider drag, no event processing in between
      last = range.first * std::pow(range.second / range.first, i / 199.0);
      doc.setR2(last);
    }
    QVERIFY(doc.busy());
    QVERIFY(doc.waitForIdle(20000));
    // Requests that arrived while a fit ran were coalesced: the first fit's result was
    // stale when it arrived and was dropped, and exactly one more fit ran, for the latest.
    QCOMPARE(started.count(), 2);
    QVERIFY(doc.droppedResults() >= 1);
    QVERIFY(finished.count() >= 1);
    auto state = doc.fitState();
    QVERIFY(state && state->ok());
    QCOMPARE(state->options.r2, last);
    QCOMPARE(state->generation, doc.generation());
    QVERIFY(doc.isModified());
    QCOMPARE(QString::fromStdString(shown(doc).record.method), QStringLiteral("fixed"));
  }

  void tracksAreCorrected() {
    Document doc;
    QVERIFY(load(doc));
    auto state = doc.fitState();
    QVERIFY(state->evaluation.has_value());
    QCOMPARE(state->evaluation->lines.size(), doc.tracks()->tracks.size());
    QCOMPARE(state->correctedTracks.size(), doc.tracks()->tracks.size());
    QVERIFY(state->evaluation->after.max < 0.25 * state->evaluation->before.max);
    // The corrected samples are the corrector's output.
    const TrackSample& s = doc.tracks()->tracks[1].samples[3];
    QCOMPARE(state->correctedTracks[1][3], state->corrector->correct(s.meas));
    QVERIFY(!doc.curves().loocv.r2.empty());
    QVERIFY(!doc.curves().tracks.r2.empty());
  }

  void tracksInOtherUnitsAreConverted() {
    Document doc;
    QVERIFY(load(doc, false));
    // The test tracks rewritten in inches: the document converts them to the snapshot's cm.
    const TrackSet cm = readTracksFile(test::dataFile("tracks.csv").toStdString());
    TrackSet in = cm;
    in.unit = Unit::Inch;
    for (Track& t : in.tracks)
      for (TrackSample& s : t.samples) {
        s.meas /= 2.54;
        s.truth /= 2.54;
      }
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("tracks-in.csv"));
    writeTracksFile(in, path.toStdString());
    QString error;
    QVERIFY2(doc.openTracks(path, &error), qPrintable(error));
    QCOMPARE(doc.tracks()->unit, Unit::Centimetre);
    const Eigen::Vector3d a = doc.tracks()->tracks[2].samples[4].meas;
    const Eigen::Vector3d b = cm.tracks[2].samples[4].meas;
    QVERIFY((a - b).norm() < 1e-9);
    QVERIFY(doc.waitForIdle());
    QVERIFY(doc.fitState()->evaluation->after.max < 1.0);
  }

  void flagsExtrapolatedReadings() {
    Document doc;
    QVERIFY(load(doc));
    QVERIFY(doc.fitState()->tracksOutside == 0 || doc.fitState()->maxOutside < 20.0);
    // The same tracks plus one reading 150 cm beyond the lattice: flagged as extrapolated.
    TrackSet t = readTracksFile(test::dataFile("tracks.csv").toStdString());
    TrackSample far = t.tracks[0].samples.back();
    far.meas.x() += 150.0;
    far.truth.x() += 150.0;
    t.tracks[0].samples.push_back(far);
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("tracks-far.csv"));
    writeTracksFile(t, path.toStdString());
    QString error;
    QVERIFY2(doc.openTracks(path, &error), qPrintable(error));
    QVERIFY(doc.waitForIdle());
    auto state = doc.fitState();
    QVERIFY(state->tracksOutside >= 1);
    QVERIFY(state->maxOutside > 100.0);
    QCOMPARE(state->trackQuality.size(), t.tracks.size());
    QVERIFY(state->trackQuality[0].back().outsideDistance > 100.0);
    QCOMPARE(state->nodesInFold, std::size_t(0));
  }

  void selectsR2OffThread() {
    Document doc;
    QVERIFY(load(doc));
    const ModelSpec chosen = shown(doc).spec;
    doc.setR2(doc.r2Range().first);  // start from an extreme
    QVERIFY(doc.waitForIdle());
    QSignalSpy done(&doc, &Document::fitFinished);
    doc.selectR2(R2Method::Loocv);
    QVERIFY(doc.busy());
    QVERIFY(done.wait(20000) || done.count() == 1);
    QVERIFY(doc.waitForIdle());
    // R^2 back to the choice, the chosen model kept: what the core does with that request.
    QCOMPARE(doc.spec().method, R2Method::Loocv);
    QCOMPARE(doc.spec().r2.origin, PartOrigin::Default);
    QCOMPARE(doc.spec().kernel, chosen.kernel);
    QCOMPARE(doc.spec().target, chosen.target);
    const RecommendedFit core = expected(doc, doc.spec());
    QCOMPARE(doc.options().r2, core.spec.r2.value);
    QCOMPARE(doc.fitState()->options.r2, core.spec.r2.value);
    QCOMPARE(QString::fromStdString(shown(doc).record.method), QStringLiteral("loocv"));
    QCOMPARE(QString::fromStdString(shown(doc).record.objective), QStringLiteral("loocv_rms"));
    QCOMPARE(QString::fromStdString(shown(doc).spec.r2.criterion), QStringLiteral("loocv_rms"));

    // A choice overtaken by a user change is dropped: the user's R^2 stays.
    const int dropped = doc.droppedResults();
    doc.selectR2(R2Method::Franke);
    doc.setR2(123.0);
    QVERIFY(doc.waitForIdle());
    QCOMPARE(doc.options().r2, 123.0);
    QCOMPARE(doc.fitState()->options.r2, 123.0);
    QVERIFY(doc.droppedResults() > dropped);
    // R^2 by tracks needs tracks.
    doc.closeTracks();
    const ModelSpec before = doc.spec();
    doc.selectR2(R2Method::Tracks);
    QCOMPARE(doc.spec(), before);
  }

  void guiThreadStaysResponsiveDuringSelection() {
    // The bundled 144-node site: selection and scans take long enough to notice a block.
    const QString sample = test::sampleFile("ac/snapshot.csv");
    if (!QFileInfo::exists(sample)) QSKIP("bundled sample site not present");
    Document doc;
    QString error;
    QVERIFY2(doc.openSnapshot(sample, &error), qPrintable(error));  // starts the recommended fit
    doc.selectR2(R2Method::Loocv);
    QElapsedTimer clock;
    clock.start();
    qint64 last = 0, worst = 0;
    int ticks = 0;
    QTimer timer;
    connect(&timer, &QTimer::timeout, [&] {
      const qint64 now = clock.elapsed();
      worst = std::max(worst, now - last);
      last = now;
      ++ticks;
    });
    timer.start(5);
    while (doc.busy() && clock.elapsed() < 30000) QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 50);
    const qint64 total = clock.elapsed();
    qInfo("busy for %lld ms, %d timer ticks, longest gap %lld ms", total, ticks, worst);
    QVERIFY(!doc.busy());
    QVERIFY2(worst < 200, qPrintable(QString::number(worst)));
  }

  void orientationsAreCalibratedWhenPresent() {
    const QString sample = test::sampleFile("ac/snapshot.csv");
    if (!QFileInfo::exists(sample)) QSKIP("bundled sample site not present");
    Document doc;
    QString error;
    QVERIFY2(doc.openSnapshot(sample, &error), qPrintable(error));
    if (!doc.snapshot()->hasOrientation()) QSKIP("sample without orientations");
    QVERIFY(doc.problem()->hasOrientations());
    QVERIFY(doc.waitForIdle(30000));
    QVERIFY(doc.fitState()->fit->model.orientation.has_value());
    QTemporaryDir dir;
    const QString cal = dir.filePath(QStringLiteral("cal.json"));
    QVERIFY2(doc.exportCalibration(cal, &error), qPrintable(error));
    QVERIFY(readCalibrationFile(cal.toStdString()).model.orientation.has_value());
  }

  void comparesSnapshots() {
    Document doc;
    QVERIFY(load(doc));
    QSignalSpy spy(&doc, &Document::comparisonChanged);
    QString error;
    QVERIFY(!doc.openComparison(test::dataFile("bad.csv"), &error));
    QVERIFY(doc.comparison() == nullptr);
    QVERIFY2(doc.openComparison(test::dataFile("repeat.csv"), &error), qPrintable(error));
    QCOMPARE(spy.count(), 1);
    const SnapshotComparison* c = doc.comparison();
    QVERIFY(c);
    QCOMPARE(c->pairs.size(), std::size_t(48));
    QCOMPARE(QString::fromStdString(c->matchedBy), QStringLiteral("ijk"));
    QVERIFY(c->stats.max > 0.0 && c->stats.max < 2.0);
    QVERIFY(c->stats.median <= c->stats.p95 && c->stats.p95 <= c->stats.max);
    doc.closeComparison();
    QVERIFY(doc.comparison() == nullptr);
  }

  void exportedCalibrationCorrectsLikeCoreCApiAndCli() {
    Document doc;
    QVERIFY(load(doc));
    ModelSpec spec = recommendedSpec();  // fieldcal-cli fit --kernel hmq --r2 2500
    spec.kernel.fix(Kernel::hmq());
    spec.r2.fix(2500.0);
    spec.method = R2Method::Fixed;
    doc.setSpec(spec);
    QVERIFY(doc.waitForIdle());
    QVERIFY(doc.isModified());
    QTemporaryDir dir;
    const QString cal = dir.filePath(QStringLiteral("cal.json"));
    QString error;
    QVERIFY2(doc.exportCalibration(cal, &error), qPrintable(error));
    QVERIFY(!doc.isModified());

    // The core loads (and verifies) it; the model is the fit's, bit for bit.
    const Calibration loaded = readCalibrationFile(cal.toStdString());
    QCOMPARE(loaded.model.r2, 2500.0);
    QCOMPARE(loaded.unit, Unit::Centimetre);
    QCOMPARE(loaded.provenance.sourceFile, std::string("snapshot.csv"));
    QCOMPARE(loaded.provenance.sourceSha256, doc.snapshot()->sha256);
    QCOMPARE(loaded.selection.method, std::string("fixed"));
    QCOMPARE(loaded.spec.r2.origin, PartOrigin::User);
    // A fixed model: no leave-one-out figure, as `fieldcal-cli fit --r2 2500` writes it.
    QVERIFY(std::isnan(loaded.selection.loocvRms));
    const Corrector fromFile(loaded.model);
    const Corrector& live = *doc.fitState()->corrector;

    char err[256] = {0};
    fieldcal_corrector* c = fieldcal_open(cal.toLocal8Bit().constData(), err, sizeof err);
    QVERIFY2(c, err);
    QCOMPARE(QString::fromLatin1(fieldcal_units(c)), QStringLiteral("cm"));

    // The same readings through fieldcal-cli correct.
    const QString in = dir.filePath(QStringLiteral("in.csv"));
    const QString out = dir.filePath(QStringLiteral("out.csv"));
    {
      std::ofstream f(in.toStdString());
      f << "x,y,z\n";
      f.precision(17);
      for (const auto& p : probes()) f << p.x() << ',' << p.y() << ',' << p.z() << '\n';
    }
    QProcess cli;
    cli.start(QStringLiteral(FIELDCAL_CLI_EXE), {QStringLiteral("correct"), cal, in, QStringLiteral("-o"), out});
    QVERIFY(cli.waitForFinished(20000));
    QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
    QFile outFile(out);
    QVERIFY(outFile.open(QIODevice::ReadOnly | QIODevice::Text));
    QStringList rows = QString::fromUtf8(outFile.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
    QCOMPARE(rows.takeFirst(), QStringLiteral("x,y,z"));
    QCOMPARE(rows.size(), int(probes().size()));

    const auto ps = probes();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const Eigen::Vector3d a = live.correct(ps[i]);
      const Eigen::Vector3d b = fromFile.correct(ps[i]);
      double viaC[3];
      QCOMPARE(fieldcal_correct(c, ps[i].data(), viaC), 0);
      const QStringList cols = rows[static_cast<int>(i)].split(QLatin1Char(','));
      QCOMPARE(cols.size(), 3);
      for (int k = 0; k < 3; ++k) {
        QCOMPARE(b[k], a[k]);     // exact: the file round-trips the model
        QCOMPARE(viaC[k], a[k]);  // exact: the C API is the same corrector
        QCOMPARE(cols[k].toDouble(), a[k]);  // exact: the CLI prints round-trip decimals
      }
    }
    fieldcal_close(c);
  }

  void exportsTracksAndPolyData() {
    Document doc;
    QVERIFY(load(doc));
    QTemporaryDir dir;
    QString error;
    const QString csv = dir.filePath(QStringLiteral("corrected.csv"));
    QVERIFY2(doc.exportCorrectedTracks(csv, &error), qPrintable(error));
    QFile f(csv);
    QVERIFY(f.open(QIODevice::ReadOnly | QIODevice::Text));
    const QStringList lines = QString::fromUtf8(f.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
    QCOMPARE(lines.size(), int(doc.tracks()->sampleCount()) + 2);
    QVERIFY(lines[1].startsWith(QStringLiteral("track,axis,meas_x,meas_y,meas_z,x,y,z,")));
    const QStringList row = lines[2].split(QLatin1Char(','));
    QCOMPARE(row[5].toDouble(), doc.fitState()->correctedTracks[0][0].x());

    const QString vtp = dir.filePath(QStringLiteral("lattice.vtp"));
    QVERIFY2(doc.exportPolyData(vtp, &error), qPrintable(error));
    QFile v(vtp);
    QVERIFY(v.open(QIODevice::ReadOnly));
    const QByteArray xml = v.readAll();
    QVERIFY(xml.contains("<VTKFile type=\"PolyData\""));
    QVERIFY(xml.contains("Name=\"error_magnitude\""));
    QVERIFY(xml.contains("Name=\"corrected_position\""));

    // A failed export leaves nothing behind and reports the path.
    QVERIFY(!doc.exportCalibration(dir.filePath(QStringLiteral("no/such/dir/cal.json")), &error));
    QVERIFY(!error.isEmpty());
  }

  void trustMapIsTheCoreSliceComputedOffThread() {
    Document doc;
    QVERIFY(load(doc));
    QVERIFY(!doc.trustMap());  // off by default: nothing computed
    QSignalSpy maps(&doc, &Document::trustMapChanged);
    doc.setTrustMapEnabled(true);
    QVERIFY(doc.busy());
    QVERIFY(doc.waitForIdle());
    auto map = doc.trustMap();
    QVERIFY(map && map->ok());
    QCOMPARE(map->fitGeneration, doc.fitState()->generation);
    QVERIFY(map->errorsMs > 0.0);
    // The same numbers as the core computes for the same fit and slice.
    const ErrorEstimate errors(*doc.problem(), *doc.fitState()->spec());
    const TrustEstimator trust(*doc.fitState()->corrector);
    const SliceSpec spec = defaultSliceSpec(*doc.problem(), 2, 0.5, Document::kTrustCells);
    const TrustSlice expected = computeTrustSlice(errors, trust, spec);
    QCOMPARE(map->slice->spec.nu, spec.nu);
    QCOMPARE(map->slice->spec.position, spec.position);
    QCOMPARE(map->slice->estimatedError, expected.estimatedError);
    QCOMPARE(map->slice->outsideDistance, expected.outsideDistance);
    QCOMPARE(map->errors->rms(), errors.rms());
    QVERIFY(map->outsideFraction > 0.0 && map->outsideFraction < 1.0);  // the padded border
    QCOMPARE(map->foldFraction, 0.0);

    // Moving the slice reuses the fit's leave-one-out errors.
    doc.setTrustSlice(0, 0.25);
    QVERIFY(doc.waitForIdle());
    map = doc.trustMap();
    QCOMPARE(map->slice->spec.axis, 0);
    QCOMPARE(map->slice->spec.position, defaultSliceSpec(*doc.problem(), 0, 0.25, Document::kTrustCells).position);
    QCOMPARE(map->errorsMs, 0.0);
    // A drag (many positions without events in between) ends on the latest.
    for (int i = 0; i <= 50; ++i) doc.setTrustSlice(1, i / 50.0);
    QVERIFY(doc.waitForIdle());
    QCOMPARE(doc.trustMap()->slice->spec.axis, 1);
    QCOMPARE(doc.trustMap()->slice->spec.position, defaultSliceSpec(*doc.problem(), 1, 1.0, Document::kTrustCells).position);
    // A refit recomputes it for the new fit.
    doc.setR2(900.0);
    QVERIFY(doc.waitForIdle());
    QCOMPARE(doc.trustMap()->fitGeneration, doc.fitState()->generation);
    QVERIFY(doc.trustMap()->errorsMs > 0.0);
    // A failed fit: no map, a reason, no crash.
    ModelSpec bad = doc.spec();
    bad.smoothing.fix(-1.0);
    doc.setSpec(bad);
    QVERIFY(doc.waitForIdle());
    QVERIFY(doc.trustMap() && !doc.trustMap()->ok());
    QVERIFY(!doc.trustMap()->error.isEmpty());
    // Off: no more computing.
    doc.setTrustMapEnabled(false);
    const int count = maps.count();
    doc.setR2(1000.0);
    QVERIFY(doc.waitForIdle());
    QCOMPARE(maps.count(), count);
  }

  void guiThreadStaysResponsiveWhileTheTrustMapIsComputed() {
    // 1000 nodes (fieldcal-cli simulate): the leave-one-out errors take tens of ms.
    QTemporaryDir dir;
    QProcess sim;
    sim.start(QStringLiteral(FIELDCAL_CLI_EXE),
              {QStringLiteral("simulate"), QStringLiteral("--profile"), QStringLiteral("ac"), QStringLiteral("--seed"),
               QStringLiteral("3"), QStringLiteral("--lattice"), QStringLiteral("10x10x10"), QStringLiteral("--samples"),
               QStringLiteral("5"), QStringLiteral("-o"), dir.path()});
    QVERIFY(sim.waitForFinished(60000));
    QVERIFY2(sim.exitCode() == 0, sim.readAllStandardError().constData());
    Document doc;
    ModelSpec franke = recommendedSpec();  // R^2 by Franke's rule only: time the trust map alone
    franke.method = R2Method::Franke;
    doc.setSpec(franke, false);
    QString error;
    QVERIFY2(doc.openSnapshot(dir.filePath(QStringLiteral("snapshot.csv")), &error), qPrintable(error));
    QCOMPARE(doc.problem()->size(), std::size_t(1000));
    QVERIFY(doc.waitForIdle(60000));
    QCOMPARE(doc.options().r2, frankeR2(*doc.problem()));
    QElapsedTimer clock;
    clock.start();
    qint64 last = 0, worst = 0;
    QTimer timer;
    connect(&timer, &QTimer::timeout, [&] {
      const qint64 now = clock.elapsed();
      worst = std::max(worst, now - last);
      last = now;
    });
    timer.start(5);
    double looMs = 0.0;
    connect(&doc, &Document::trustMapChanged, [&] {
      if (doc.trustMap()) looMs = std::max(looMs, doc.trustMap()->errorsMs);
    });
    doc.setTrustMapEnabled(true);
    for (int i = 0; i < 5; ++i) doc.setTrustSlice(2, 0.3 + 0.1 * i);  // and the slider moves
    const qint64 returned = clock.elapsed();
    while (doc.busy() && clock.elapsed() < 60000) QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 50);
    const qint64 total = clock.elapsed();
    QVERIFY(doc.trustMap() && doc.trustMap()->ok());
    qInfo("1000 nodes: calls returned after %lld ms; trust map ready after %lld ms (leave-one-out %.1f ms, "
          "last slice %.1f ms); longest event-loop gap %lld ms",
          returned, total, looMs, doc.trustMap()->sliceMs, worst);
    QVERIFY2(returned < 50, qPrintable(QString::number(returned)));
    QVERIFY2(worst < 200, qPrintable(QString::number(worst)));
    QCOMPARE(doc.trustMap()->slice->spec.position, defaultSliceSpec(*doc.problem(), 2, 0.7, Document::kTrustCells).position);
  }

  void fitErrorsAreReported() {
    Document doc;
    QVERIFY(load(doc));
    ModelSpec spec = recommendedSpec();  // as fit --kernel hmq --r2 900 with a lambda the spin box cannot give
    spec.kernel.fix(Kernel::hmq());
    spec.r2.fix(900.0);
    spec.method = R2Method::Fixed;
    spec.smoothing.fix(-1.0);  // invalid: the core refuses it
    doc.setSpec(spec);
    QVERIFY(doc.waitForIdle());
    auto state = doc.fitState();
    QVERIFY(state && !state->ok());
    QVERIFY(!state->error.isEmpty());
    QVERIFY(!state->recommended);
    QString error;
    QVERIFY(!doc.exportCalibration(QDir::temp().filePath(QStringLiteral("never.json")), &error));
    QVERIFY2(error.contains(state->error), qPrintable(error));
  }
};

QTEST_GUILESS_MAIN(TestDocument)
#include "test_document.moc"
