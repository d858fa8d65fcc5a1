#include "document.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QThread>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "exports.h"
#include "fieldcal/corrector.h"
#include "fieldcal/errors.h"
#include "fieldcal/evaluate.h"
#include "fieldcal/snapshot_problem.h"
#include "fieldcal/version.h"

namespace fieldcal::ui {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string toLocal(const QString& path) { return QFile::encodeName(path).toStdString(); }

// Tracks recorded in another unit than the snapshot are converted once on load, so the
// fit (in the snapshot's units) can be evaluated on them directly.
TrackSet convertTracks(TrackSet tracks, Unit to) {
  if (tracks.unit == to) return tracks;
  const double f = unitFactor(tracks.unit, to);
  for (Track& t : tracks.tracks) {
    for (TrackSample& s : t.samples) {
      s.meas *= f;
      s.truth *= f;  // NaN stays NaN
    }
  }
  tracks.unit = to;
  return tracks;
}

// One fit with everything the views need; runs on a pool thread.
std::shared_ptr<const FitState> runFit(quint64 generation,
                                       std::shared_ptr<const FitProblem> problem,
                                       std::shared_ptr<const TrackSet> tracks,
                                       FitOptions options) {
  auto state = std::make_shared<FitState>();
  state->generation = generation;
  state->options = options;
  QElapsedTimer timer;
  timer.start();
  try {
    auto fit = std::make_shared<FitResult>(problem->fit(options));
    auto corrector = std::make_shared<Corrector>(fit->model);
    const TrustEstimator trust(*corrector);
    for (const Eigen::Vector3d& p : problem->measured())
      if (trust.assess(p.data()).fold) ++state->nodesInFold;
    if (tracks) {
      for (const Track& t : tracks->tracks) {
        std::vector<ReadingQuality> q;
        for (const TrackSample& s : t.samples) {
          q.push_back(trust.assess(s.meas.data()));
          if (q.back().outsideDistance > 0.0) ++state->tracksOutside;
          if (q.back().fold) ++state->tracksInFold;
          state->maxOutside = std::max(state->maxOutside, q.back().outsideDistance);
        }
        state->trackQuality.push_back(std::move(q));
      }
      state->evaluation = evaluateTracks(corrector.get(), *tracks);
      state->correctedTracks.reserve(tracks->tracks.size());
      for (const Track& t : tracks->tracks) {
        std::vector<Eigen::Vector3d> corrected;
        corrected.reserve(t.samples.size());
        for (const TrackSample& s : t.samples) corrected.push_back(corrector->correct(s.meas));
        state->correctedTracks.push_back(std::move(corrected));
      }
    }
    state->fit = std::move(fit);
    state->corrector = std::move(corrector);
  } catch (const std::exception& e) {
    state->error = QString::fromUtf8(e.what());
  }
  state->elapsedMs = static_cast<double>(timer.nsecsElapsed()) / 1e6;
  return state;
}

// The trust map of one fit; runs on a pool thread. `cached` holds the leave-one-out
// errors of the same fit when only the slice moved.
std::shared_ptr<const TrustMapOutcome> runTrustMap(quint64 request,
                                                   std::shared_ptr<const FitProblem> problem,
                                                   std::shared_ptr<const FitState> state,
                                                   std::shared_ptr<const ErrorEstimate> cached,
                                                   int axis, double fraction, int cells) {
  auto out = std::make_shared<TrustMapOutcome>();
  out->request = request;
  out->fitGeneration = state ? state->generation : 0;
  try {
    if (!state || !state->ok()) throw std::runtime_error("no successful fit");
    QElapsedTimer timer;
    timer.start();
    std::shared_ptr<const ErrorEstimate> errors = cached;
    if (!errors) {
      errors = std::make_shared<ErrorEstimate>(*problem, state->options);
      out->errorsMs = static_cast<double>(timer.nsecsElapsed()) / 1e6;
      timer.restart();
    }
    const TrustEstimator trust(*state->corrector);
    auto slice = std::make_shared<TrustSlice>(
        computeTrustSlice(*errors, trust, defaultSliceSpec(*problem, axis, fraction, cells)));
    out->sliceMs = static_cast<double>(timer.nsecsElapsed()) / 1e6;
    std::size_t outside = 0, fold = 0;
    for (std::size_t i = 0; i < slice->outsideDistance.size(); ++i) {
      if (slice->outsideDistance[i] > 0.0) ++outside;
      if (slice->fold[i]) ++fold;
    }
    const double n = static_cast<double>(std::max<std::size_t>(1, slice->outsideDistance.size()));
    out->outsideFraction = static_cast<double>(outside) / n;
    out->foldFraction = static_cast<double>(fold) / n;
    out->errors = std::move(errors);
    out->slice = std::move(slice);
  } catch (const std::exception& e) {
    out->error = QString::fromUtf8(e.what());
  }
  return out;
}

}  // namespace

Document::Document(QObject* parent) : QObject(parent) {
  connect(&fitWatcher_, &QFutureWatcherBase::finished, this, &Document::onFitDone);
  connect(&selectionWatcher_, &QFutureWatcherBase::finished, this, &Document::onSelectionDone);
  connect(&curvesWatcher_, &QFutureWatcherBase::finished, this, &Document::onCurvesDone);
  connect(&trustWatcher_, &QFutureWatcherBase::finished, this, &Document::onTrustMapDone);
  selection_.objectiveValue = kNaN;
  selection_.loocvRms = kNaN;
}

Document::~Document() {
  // The tasks hold their inputs by shared_ptr, but their watchers must not outlive us.
  fitWatcher_.waitForFinished();
  selectionWatcher_.waitForFinished();
  curvesWatcher_.waitForFinished();
  trustWatcher_.waitForFinished();
}

QString Document::unitName() const {
  return QString::fromLatin1(fieldcal::unitName(snapshot_ ? snapshot_->unit : Unit::Centimetre));
}

double Document::nodeSpacing() const { return problem_ ? problem_->meanNearestNeighbour() : 0.0; }

std::pair<double, double> Document::r2Range() const {
  if (!problem_) return {0.0, 0.0};
  return r2SearchRange(*problem_);
}

bool Document::openSnapshot(const QString& path, QString* error) {
  try {
    auto snap = std::make_shared<Snapshot>(readSnapshotFile(toLocal(path)));
    // As the CLI builds it: orientations and lattice planes when the snapshot has them.
    auto problem = std::make_shared<FitProblem>(makeFitProblem(*snap));
    // Swap in only now that everything validated.
    snapshot_ = std::move(snap);
    problem_ = std::move(problem);
  } catch (const FitError& e) {
    // The file parsed but its nodes cannot be fitted (duplicates, too few): name the file.
    if (error) *error = QStringLiteral("%1: %2").arg(path, QString::fromUtf8(e.what()));
    return false;
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  snapshotPath_ = QFileInfo(path).absoluteFilePath();
  resetForNewSnapshot();
  return true;
}

void Document::resetForNewSnapshot() {
  tracks_.reset();
  tracksPath_.clear();
  comparison_.reset();
  comparisonSnapshot_.reset();
  comparisonPath_.clear();
  fitState_.reset();
  curves_ = CurvesOutcome{};
  // Start from Franke's rule (instant), then refine with the recommended automatic choice
  // off-thread, as `fieldcal-cli fit` does by default.
  options_.r2 = frankeR2(*problem_);
  selection_ = SelectionInfo{};
  selection_.method = "franke";
  selection_.objectiveValue = kNaN;
  selection_.loocvRms = kNaN;
  ++optionsRevision_;
  ++modelRevision_;
  modelSelection_.reset();
  lastModelStale_ = false;
  trustMap_.reset();
  emit snapshotChanged();
  emit tracksChanged();
  emit comparisonChanged();
  emit optionsChanged();
  emit modelSelectionChanged();
  emit trustMapChanged();
  setModified(false);
  requestFit();
  requestCurves();
  // The same default as `fieldcal-cli fit`: choose the whole model (kernel, target,
  // polynomial, R^2 by leave-one-out); only R^2 when the options were restored or given.
  openedWithModel_ = selectModelOnOpen_;
  if (openedWithModel_) selectModel(false);
  else selectR2(R2Method::Auto, false);
}

bool Document::openTracks(const QString& path, QString* error) {
  if (!snapshot_) {
    if (error) *error = tr("Open a snapshot before its tracks.");
    return false;
  }
  try {
    auto tracks = std::make_shared<TrackSet>(convertTracks(readTracksFile(toLocal(path)), snapshot_->unit));
    if (tracks->tracks.empty()) throw InputError(toLocal(path), 0, 0, "no tracks in file");
    tracks_ = std::move(tracks);
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  tracksPath_ = QFileInfo(path).absoluteFilePath();
  ++optionsRevision_;
  emit tracksChanged();
  requestFit();
  requestCurves();
  // The automatic R^2 choice may use the tracks: redo it unless the user chose R^2
  // themselves. The model selection (leave-one-out only) does not depend on them.
  if (!modified_ && !openedWithModel_) selectR2(R2Method::Auto, false);
  return true;
}

void Document::closeTracks() {
  if (!tracks_) return;
  tracks_.reset();
  tracksPath_.clear();
  ++optionsRevision_;
  emit tracksChanged();
  requestFit();
  requestCurves();
}

bool Document::openComparison(const QString& path, QString* error) {
  if (!snapshot_) {
    if (error) *error = tr("Open a snapshot before a comparison snapshot.");
    return false;
  }
  try {
    auto other = std::make_shared<Snapshot>(readSnapshotFile(toLocal(path)));
    auto cmp = std::make_shared<SnapshotComparison>(compareSnapshots(*snapshot_, *other));
    comparisonSnapshot_ = std::move(other);
    comparison_ = std::move(cmp);
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  comparisonPath_ = QFileInfo(path).absoluteFilePath();
  emit comparisonChanged();
  return true;
}

void Document::closeComparison() {
  if (!comparison_) return;
  comparison_.reset();
  comparisonSnapshot_.reset();
  comparisonPath_.clear();
  emit comparisonChanged();
}

void Document::setOptions(const FitOptions& options, bool userChoice) {
  const bool shapeChanged = options.kernel.family != options_.kernel.family ||
                            options.kernel.exponent != options_.kernel.exponent ||
                            options.target != options_.target || options.poly != options_.poly ||
                            options.smoothing != options_.smoothing;
  const bool r2Changed = options.r2 != options_.r2;
  if (!shapeChanged && !r2Changed) return;
  options_ = options;
  ++optionsRevision_;
  ++modelRevision_;
  if (userChoice) {
    selection_ = SelectionInfo{};
    selection_.method = "fixed";
    selection_.objectiveValue = kNaN;
    selection_.loocvRms = kNaN;
    setModified(true);
  }
  emit optionsChanged();
  if (modelSelectionStale() != lastModelStale_) {
    lastModelStale_ = !lastModelStale_;
    emit modelSelectionChanged();
  }
  requestFit();
  if (shapeChanged) requestCurves();
}

bool Document::modelSelectionStale() const {
  if (!modelSelection_) return false;
  const FitOptions& b = modelSelection_->best;
  return modelName(b) != modelName(options_) || b.kernel.exponent != options_.kernel.exponent ||
         (b.kernel.usesR2() && b.r2 != options_.r2) || b.smoothing != options_.smoothing;
}

void Document::setR2(double r2, bool userChoice) {
  FitOptions o = options_;
  o.r2 = r2;
  setOptions(o, userChoice);
}

void Document::requestFit() {
  if (!problem_) return;
  ++generation_;
  if (!fitRunning_) startFit();
  updateBusy();
}

void Document::startFit() {
  fitRunning_ = true;
  startedGeneration_ = generation_;
  emit fitStarted(generation_);
  fitWatcher_.setFuture(QtConcurrent::run(runFit, generation_, problem_, tracks_, options_));
}

void Document::onFitDone() {
  fitRunning_ = false;
  std::shared_ptr<const FitState> state = fitWatcher_.result();
  if (state->generation == generation_) {
    fitState_ = std::move(state);
    emit fitFinished(generation_);
    requestTrustMap();
  } else {
    // Superseded while it ran (slider moved on): drop it and fit the latest request.
    ++dropped_;
    startFit();
  }
  updateBusy();
}

void Document::selectR2(R2Method method, bool userChoice) {
  if (!problem_ || !options_.kernel.usesR2()) return;  // polyharmonic: no R^2 to choose
  if (method == R2Method::Tracks && !tracks_) {
    emit selectionFailed(QString::fromLatin1(r2MethodName(method)), tr("Open a tracks file first."));
    return;
  }
  selectionMethod_ = QString::fromLatin1(r2MethodName(method));
  selectionUserChoice_ = userChoice;
  selectionRunning_ = true;
  const quint64 revision = optionsRevision_;
  auto problem = problem_;
  auto tracks = tracks_;
  const FitOptions base = options_;
  selectionWatcher_.setFuture(QtConcurrent::run([=]() {
    SelectionOutcome out;
    out.revision = revision;
    try {
      out.selection = fieldcal::selectR2(*problem, base, method, tracks.get());
    } catch (const std::exception& e) {
      out.error = QString::fromUtf8(e.what());
    }
    return out;
  }));
  emit selectionStarted(selectionMethod_);
  updateBusy();
}

void Document::selectModel(bool userChoice) {
  if (!problem_) return;
  selectionMethod_ = QStringLiteral("model");
  selectionUserChoice_ = userChoice;
  selectionRunning_ = true;
  const quint64 revision = modelRevision_;
  auto problem = problem_;
  const SelectionRule rule = selectionRule_;
  selectionWatcher_.setFuture(QtConcurrent::run([=]() {
    SelectionOutcome out;
    out.revision = revision;
    try {
      // What `fieldcal-cli fit` does with no options: smoothing is chosen too, so the
      // current smoothing (perhaps chosen by an earlier selection) is not imposed.
      out.model = fieldcal::selectModel(*problem, defaultModelCandidates(*problem, 0.0), rule);
    } catch (const std::exception& e) {
      out.error = QString::fromUtf8(e.what());
    }
    return out;
  }));
  emit selectionStarted(selectionMethod_);
  updateBusy();
}

void Document::onSelectionDone() {
  selectionRunning_ = false;
  const SelectionOutcome out = selectionWatcher_.result();
  // The model selection uses no tracks: only option and snapshot changes overtake it.
  const bool isModel = selectionMethod_ == QLatin1String("model");
  if (out.revision != (isModel ? modelRevision_ : optionsRevision_)) {
    ++dropped_;  // the user changed something meanwhile: their choice wins
    emit selectionDropped(selectionMethod_);
  } else if (out.model) {
    const ModelSelection& ms = *out.model;
    setOptions(ms.best, false);
    selection_ = selectionRecord(ms, false);  // as `fieldcal-cli fit` records it
    selection_.loocvRms = kNaN;  // recomputed for the fit that is exported
    modelSelection_ = ms;
    lastModelStale_ = modelSelectionStale();
    emit modelSelectionChanged();
    if (selectionUserChoice_) setModified(true);
    emit selectionFinished(QStringLiteral("model %1").arg(QString::fromStdString(modelName(ms.best))), ms.best.r2);
  } else if (!out.selection) {
    emit selectionFailed(selectionMethod_, out.error);
  } else {
    const R2Selection& sel = *out.selection;
    FitOptions o = options_;
    o.r2 = sel.r2;
    setOptions(o, false);
    selection_ = SelectionInfo{};
    selection_.method = r2MethodName(sel.method);
    selection_.objective = sel.objectiveName;
    selection_.objectiveValue = sel.objectiveName.empty() ? kNaN : sel.objective;
    selection_.loocvRms = kNaN;
    if (selectionUserChoice_) setModified(true);
    emit selectionFinished(selectionMethod_, sel.r2);
  }
  updateBusy();
}

void Document::requestCurves() {
  if (!problem_) return;
  curvesRunning_ = true;
  const quint64 revision = optionsRevision_;
  auto problem = problem_;
  auto tracks = tracks_;
  const FitOptions base = options_;
  curvesWatcher_.setFuture(QtConcurrent::run([=]() {
    CurvesOutcome out;
    out.revision = revision;
    try {
      out.loocv = scanLoocv(*problem, base, 40);
      if (tracks) out.tracks = scanTracks(*problem, base, *tracks, 40);
    } catch (const std::exception&) {
      // A scan that fails leaves its curve empty; the plot says "no data".
    }
    return out;
  }));
  updateBusy();
}

void Document::onCurvesDone() {
  curvesRunning_ = false;
  curves_ = curvesWatcher_.result();
  emit curvesChanged();
  updateBusy();
}

void Document::setTrustMapEnabled(bool enabled) {
  if (enabled == trustEnabled_) return;
  trustEnabled_ = enabled;
  emit trustMapSettingsChanged();
  // A map of the current fit is still valid; otherwise compute one (a fit that is
  // running will request it when it finishes).
  if (enabled && (!trustMap_ || !fitState_ || trustMap_->fitGeneration != fitState_->generation)) requestTrustMap();
}

void Document::setTrustSlice(int axis, double fraction) {
  axis = std::clamp(axis, 0, 2);
  fraction = std::clamp(std::isfinite(fraction) ? fraction : 0.5, 0.0, 1.0);
  if (axis == trustAxis_ && fraction == trustFraction_) return;
  trustAxis_ = axis;
  trustFraction_ = fraction;
  emit trustMapSettingsChanged();
  requestTrustMap();
}

void Document::requestTrustMap() {
  if (!trustEnabled_ || !problem_ || !fitState_) return;
  ++trustRequest_;
  if (!trustRunning_) startTrustMap();
  updateBusy();
}

void Document::startTrustMap() {
  trustRunning_ = true;
  // Same fit as the last map: only the slice moved, keep its leave-one-out errors.
  std::shared_ptr<const ErrorEstimate> cached;
  if (trustMap_ && trustMap_->errors && fitState_ && trustMap_->fitGeneration == fitState_->generation)
    cached = trustMap_->errors;
  const quint64 request = trustRequest_;
  const int axis = trustAxis_;
  const double fraction = trustFraction_;
  auto problem = problem_;
  auto state = fitState_;
  trustWatcher_.setFuture(QtConcurrent::run([=]() {
    return runTrustMap(request, problem, state, cached, axis, fraction, kTrustCells);
  }));
}

void Document::onTrustMapDone() {
  trustRunning_ = false;
  std::shared_ptr<const TrustMapOutcome> out = trustWatcher_.result();
  const bool sameFit = fitState_ && out->fitGeneration == fitState_->generation;
  // A map of the current fit is shown even when the slice has moved on meanwhile (an
  // older slice is better than none while the latest is computed); a map of an older fit
  // is dropped.
  if (sameFit) {
    trustMap_ = std::move(out);
    emit trustMapChanged();
  } else {
    ++dropped_;
  }
  if (trustEnabled_ && fitState_ && (!trustMap_ || trustMap_->request != trustRequest_)) startTrustMap();
  updateBusy();
}

bool Document::busy() const { return fitRunning_ || selectionRunning_ || curvesRunning_ || trustRunning_; }

void Document::updateBusy() {
  const bool b = busy();
  if (b != lastBusy_) {
    lastBusy_ = b;
    emit busyChanged(b);
  }
}

bool Document::waitForIdle(int timeoutMs) {
  QElapsedTimer timer;
  timer.start();
  while (busy() && timer.elapsed() < timeoutMs) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    QThread::msleep(1);
  }
  QCoreApplication::processEvents();
  return !busy();
}

void Document::setModified(bool modified) {
  if (modified == modified_) return;
  modified_ = modified;
  emit modifiedChanged(modified_);
}

std::optional<Calibration> Document::makeCurrentCalibration(QString* error) const {
  if (!snapshot_ || !fitState_ || !fitState_->ok()) {
    if (error) *error = tr("There is no successful fit to export.");
    return std::nullopt;
  }
  try {
    SelectionInfo sel = selection_;
    sel.loocvRms = problem_->leaveOneOut(fitState_->options).rms;
    Provenance prov;
    prov.sourceFile = QFileInfo(snapshotPath_).fileName().toStdString();
    prov.sourceSha256 = snapshot_->sha256;
    prov.created = QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString();
    prov.toolVersion = std::string("fieldcal ") + kVersion;
    return makeCalibration(*fitState_->fit, snapshot_->unit, sel, prov);
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return std::nullopt;
  }
}

bool Document::exportCalibration(const QString& path, QString* error) {
  std::optional<Calibration> cal = makeCurrentCalibration(error);
  if (!cal) return false;
  try {
    writeCalibrationFile(*cal, toLocal(path));
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  setModified(false);
  return true;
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
