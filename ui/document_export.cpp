// The Document's exports (document.h): the calibration, what File > Export Calibration
// writes, exactly what `fieldcal-cli fit` writes for the same specification; the
// corrected tracks and the lattice as VTK PolyData (exports.h). The interactive
// export runs in the background, because when the shown fit does not answer the
// specification yet (a fit still runs) it is fitted again, which is O(N^3) with the
// leave-one-out figure of a choice; the synchronous one serves --export-calibration and
// the tests.
#include <QtConcurrent/QtConcurrentRun>

#include "document.h"
#include "document_text.h"
#include "exports.h"
#include "fieldcal/io/calibration.h"

namespace fieldcal::ui {

namespace {

// Everything an export needs, copied to the pool thread.
struct ExportJob {
  std::shared_ptr<const FitProblem> problem;
  std::shared_ptr<const RecommendedFit> reuse;  // the shown fit when it has the figure
  ModelSpec spec;
  RecommendOptions options;
  std::shared_ptr<const TrackSet> tracks;  // owns options.tracks
  Unit unit = Unit::Centimetre;
  std::string sourcePath, sourceSha;
};

std::optional<Calibration> runExport(const ExportJob& job, QString* error) {
  try {
    const std::shared_ptr<const RecommendedFit> rec =
        job.reuse ? job.reuse : std::make_shared<const RecommendedFit>(recommendFit(*job.problem, job.spec, job.options));
    return makeCalibration(*rec, job.unit, makeProvenance(job.sourcePath, job.sourceSha));
  } catch (const std::exception& e) {
    if (error) *error = inGuiWords(e);
    return std::nullopt;
  }
}

}  // namespace

// The job for the current specification; false (with *error) when there is nothing to
// export.
bool Document::prepareExport(ExportRequest& out, QString* error) const {
  if (!snapshot_ || !problem_) {
    if (error) *error = tr("There is no snapshot to calibrate.");
    return false;
  }
  if (fitIsCurrent() && !fitState_->ok()) {
    if (error) *error = tr("There is no successful fit to export: %1").arg(fitState_->error);
    return false;
  }
  out.problem = problem_;
  out.spec = spec_;
  // As `fieldcal-cli fit` without --loocv: a fixed model (the slider's) is written
  // without its O(N^3) leave-one-out figure, every choice with it. The shown fit when it
  // was computed so (always, once it answers this specification); else recommendFit again.
  const bool withLoocv = spec_.method != R2Method::Fixed;
  if (fitIsCurrent() && fitState_->withLoocv == withLoocv) out.reuse = fitState_->recommended;
  out.options = recommendOptions(withLoocv);
  out.tracks = tracks_;
  out.unit = snapshot_->unit;
  out.sourcePath = toLocal(snapshotPath_);
  out.sourceSha = snapshot_->sha256;
  return true;
}

std::optional<Calibration> Document::makeCurrentCalibration(QString* error) const {
  ExportRequest r;
  if (!prepareExport(r, error)) return std::nullopt;
  return runExport(ExportJob{r.problem, r.reuse, r.spec, r.options, r.tracks, r.unit, r.sourcePath, r.sourceSha}, error);
}

// Written atomically (a failed write leaves the old file); the export commits the spec it
// was made of.
bool Document::writeExport(const Calibration& cal, const ModelSpec& spec, const QString& path, QString* error) {
  try {
    writeCalibrationFile(cal, toLocal(path));
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  // Committed only if the user did not change the model meanwhile (a background export).
  if (spec == spec_) setModified(false);
  return true;
}

bool Document::exportCalibration(const QString& path, QString* error) {
  std::optional<Calibration> cal = makeCurrentCalibration(error);
  return cal && writeExport(*cal, spec_, path, error);
}

bool Document::startExport(const QString& path) {
  if (exportRunning_) return false;
  ExportRequest r;
  QString error;
  if (!prepareExport(r, &error)) {
    emit exportFinished(false, path, error);
    return true;
  }
  exportRunning_ = true;
  exportCancelled_ = false;
  exportPath_ = path;
  exportSpec_ = r.spec;
  emit exportStarted(path);
  exportProgress_ = std::make_shared<JobProgress>();
  JobProgress::attach(exportProgress_, r.options);
  const ExportJob job{r.problem, r.reuse, r.spec, r.options, r.tracks, r.unit, r.sourcePath, r.sourceSha};
  exportWatcher_.setFuture(QtConcurrent::run([job]() {
    ExportOutcome out;
    out.calibration = runExport(job, &out.error);
    return out;
  }));
  updateBusy();
  return true;
}

void Document::cancelExport() {
  if (!exportRunning_) return;
  exportCancelled_ = true;
  if (exportProgress_) exportProgress_->cancel = true;  // the refit stops early too
}

void Document::onExportDone() {
  exportRunning_ = false;
  const ExportOutcome out = exportWatcher_.result();
  QString error = out.error;
  bool ok = false;
  // A cancelled export writes nothing: the file on disk stays as it was.
  if (!exportCancelled_ && out.calibration) ok = writeExport(*out.calibration, exportSpec_, exportPath_, &error);
  if (exportCancelled_) error = tr("Export cancelled; %1 was not written.").arg(exportPath_);
  updateBusy();
  emit exportFinished(ok, exportPath_, error);
}

bool Document::exportCorrectedTracks(const QString& path, QString* error) const {
  if (!tracks_ || !fitState_ || !fitState_->ok()) {
    if (error) *error = tr("Open a tracks file and fit first.");
    return false;
  }
  try {
    writeCorrectedTracksFile(*tracks_, *fitState_, toLocal(path));
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  return true;
}

bool Document::exportPolyData(const QString& path, QString* error) const {
  if (!snapshot_) {
    if (error) *error = tr("There is no snapshot to export.");
    return false;
  }
  try {
    writeDistortionVtp(*snapshot_, fitState_.get(), toLocal(path));
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  return true;
}

}  // namespace fieldcal::ui
