// The Document's state and its background jobs (document.h): the fit, the objective
// curves and the trust map, each a LatestJob, and the queries the views make.
#include "document.h"
#include "document_text.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QThread>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "fieldcal/runtime/corrector.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/quality/evaluate.h"

namespace fieldcal::ui {

std::string toLocal(const QString& path) { return QFile::encodeName(path).toStdString(); }

// A core message with, for a fit error, what would fix it in the window's words (core
// says what is wrong neutrally; the command line names its options instead).
QString inGuiWords(const std::exception& e) {
  QString m = QString::fromUtf8(e.what());
  if (const auto* fit = dynamic_cast<const FitError*>(&e)) {
    switch (fit->remedy()) {
      case FitRemedy::TailInPlane: m += Document::tr(" (choose Tail: linear in plane)"); break;
      case FitRemedy::TracksFile: m += Document::tr(" (open one with File > Open Tracks)"); break;
      case FitRemedy::None: break;
    }
  }
  return m;
}

namespace {

// Whether two fits have the same shape (everything but the free parameter `p`, which the
// objective curves scan).
bool sameShape(const FitOptions& a, const FitOptions& b, FreeParameter p) {
  const FitOptions x = withParameter(a, p, 0.0), y = withParameter(b, p, 0.0);
  return x.kernel == y.kernel && x.target == y.target && x.poly == y.poly && x.tailInPlane == y.tailInPlane &&
         x.smoothing == y.smoothing && (!x.kernel.usesR2() || x.r2 == y.r2);
}

// The scanned value with the lowest finite objective (NaN when none).
double bestOf(const R2Curve& c) {
  double best = std::numeric_limits<double>::quiet_NaN(), low = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < c.r2.size() && k < c.objective.size(); ++k)
    if (c.objective[k] < low) { low = c.objective[k]; best = c.r2[k]; }
  return best;
}

// How many values of the free parameter the objective curves are scanned at (both the
// leave-one-out and the tracks curve).
constexpr int kScanPoints = 40;

// The objective curves over `job`'s free parameter; runs on a pool thread.
CurvesOutcome scanCurves(const CurvesOutcome& job, const FitProblem& problem, const TrackSet* tracks) {
  CurvesOutcome out = job;
  // A simple model has no free parameter: nothing to scan.
  if (job.form != ModelForm::Interpolant) return out;
  try {
    out.loocv = scanLoocv(problem, job.base, job.parameter, kScanPoints);
    out.usable = usableRange(out.loocv);
    out.loocvBest = bestOf(out.loocv);
    if (tracks) out.tracks = scanTracks(problem, job.base, job.parameter, *tracks, kScanPoints);
  } catch (const std::exception&) {
    // A scan that fails leaves its curve empty; the plot says "no data".
  }
  return out;
}

// Everything one fit needs, copied to the pool thread.
struct FitJob {
  quint64 generation = 0, snapshotRevision = 0, tracksRevision = 0;
  std::shared_ptr<const FitProblem> problem;
  std::shared_ptr<const TrackSet> tracks;  // for the evaluation (and owns options.tracks)
  ModelSpec request;
  RecommendOptions options;
  std::shared_ptr<const FitState> reuse;  // a fit of the same request and data: evaluate only
};

// One recommended fit with everything the views need; runs on a pool thread.
std::shared_ptr<const FitState> runFit(const FitJob& job) {
  auto state = std::make_shared<FitState>();
  state->generation = job.generation;
  state->snapshotRevision = job.snapshotRevision;
  state->tracksRevision = job.tracksRevision;
  state->request = job.request;
  state->options = job.request.fitOptions();
  QElapsedTimer timer;
  timer.start();
  try {
    std::shared_ptr<const RecommendedFit> rec;
    if (job.reuse) {
      rec = job.reuse->recommended;
      state->withLoocv = job.reuse->withLoocv;
    } else {
      rec = std::make_shared<const RecommendedFit>(recommendFit(*job.problem, job.request, job.options));
      state->withLoocv = job.options.computeLoocv;
    }
    state->options = rec->spec.fitOptions();
    std::shared_ptr<const FitResult> fit(rec, &rec->fit);  // shares the recommended fit's lifetime
    auto corrector = std::make_shared<Corrector>(fit->model);
    const TrustEstimator trust(*corrector);
    for (const Eigen::Vector3d& p : job.problem->measured())
      if (trust.assess(p.data()).fold) ++state->nodesInFold;
    if (job.tracks) {
      for (const Track& t : job.tracks->tracks) {
        std::vector<ReadingQuality> q;
        for (const TrackSample& s : t.samples) {
          q.push_back(trust.assess(s.meas.data()));
          if (q.back().outsideDistance > 0.0) ++state->tracksOutside;
          if (q.back().fold) ++state->tracksInFold;
          state->maxOutside = std::max(state->maxOutside, q.back().outsideDistance);
        }
        state->trackQuality.push_back(std::move(q));
      }
      state->evaluation = evaluateTracks(corrector.get(), *job.tracks);
      state->correctedTracks.reserve(job.tracks->tracks.size());
      for (const Track& t : job.tracks->tracks) {
        std::vector<Eigen::Vector3d> corrected;
        corrected.reserve(t.samples.size());
        for (const TrackSample& s : t.samples) corrected.push_back(corrector->correct(s.meas));
        state->correctedTracks.push_back(std::move(corrected));
      }
    }
    state->recommended = std::move(rec);
    state->fit = std::move(fit);
    state->corrector = std::move(corrector);
  } catch (const FitCancelled&) {
    state->error = Document::tr("The fit was cancelled.");  // superseded: never shown
  } catch (const std::exception& e) {
    state->error = inGuiWords(e);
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
      // Of the model the resolved spec describes: a simple form (none, rigid, affine)
      // too, by refitting it without each node.
      errors = std::make_shared<ErrorEstimate>(*problem, *state->spec());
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
  connect(&exportWatcher_, &QFutureWatcherBase::finished, this, &Document::onExportDone);
}

Document::~Document() {
  // The tasks hold their inputs by shared_ptr, but their watchers must not outlive us: a
  // choice still running stops at its next unit of work rather than run to its end.
  if (fitProgress_) fitProgress_->cancel = true;
  if (exportProgress_) exportProgress_->cancel = true;
  fitJob_.waitForFinished();
  curvesJob_.waitForFinished();
  trustJob_.waitForFinished();
  exportWatcher_.waitForFinished();
}

QString Document::unitName() const {
  return QString::fromLatin1(fieldcal::unitName(snapshot_ ? snapshot_->unit : Unit::Centimetre));
}

double Document::nodeSpacing() const { return problem_ ? problem_->meanNearestNeighbour() : 0.0; }

std::pair<double, double> Document::r2Range() const {
  if (!problem_) return {0.0, 0.0};
  return r2SearchRange(*problem_);
}

FreeParameter Document::freeParameter() const { return freeParameterOf(resolvedSpec().kernel.value); }

double Document::parameterScale() const {
  return problem_ ? fieldcal::parameterScale(*problem_, resolvedSpec().kernel.value, freeParameter()) : 0.0;
}

std::pair<double, double> Document::parameterRange() const {
  if (!problem_) return {0.0, 0.0};
  return fieldcal::parameterRange(*problem_, resolvedSpec().kernel.value, freeParameter());
}


bool Document::modelSelectionStale() const {
  return lastSelection_ && (!fitState_ || fitState_->recommended != lastSelection_);
}

void Document::updateSelection() {
  bool changed = false;
  const auto shown = fitState_ ? fitState_->recommended : nullptr;
  if (shown && shown->selection && shown != lastSelection_) {
    lastSelection_ = shown;
    changed = true;
  }
  const bool stale = modelSelectionStale();
  if (stale != lastSelectionStale_) {
    lastSelectionStale_ = stale;
    changed = true;
  }
  if (changed) emit modelSelectionChanged();
}

// --- fitting

RecommendOptions Document::recommendOptions(bool computeLoocv) const {
  RecommendOptions o;
  // The tracks are passed only to choose R^2 by them (fit --r2 tracks --tracks). Opening
  // the tracks beside a snapshot is for judging the correction: with method auto they
  // would make the model be chosen on half of them instead (fit --tracks), and the
  // default would no longer be `fieldcal-cli fit SNAPSHOT`.
  o.tracks = spec_.method == R2Method::Tracks ? tracks_.get() : nullptr;
  o.computeLoocv = computeLoocv;
  o.units = fieldcal::unitName(snapshot_ ? snapshot_->unit : Unit::Centimetre);
  return o;
}

std::shared_ptr<const FitState> Document::reusable(const std::shared_ptr<const FitState>& state) const {
  if (!state || !state->recommended || state->snapshotRevision != snapshotRevision_ || state->request != spec_)
    return nullptr;
  if (spec_.method == R2Method::Tracks && state->tracksRevision != tracksRevision_) return nullptr;
  return state;
}

void Document::requestFit() {
  if (!problem_) return;
  ++generation_;
  // A running fit of another request or snapshot would only be dropped when it ends:
  // stop it now (core stops at its next unit of work). One of the same request (only the
  // tracks changed) runs on, its fit is reused.
  if (fitJob_.running() && fitProgress_ &&
      (runningRequest_ != spec_ || runningSnapshotRevision_ != snapshotRevision_))
    fitProgress_->cancel = true;
  fitJob_.request();
  updateBusy();
}

LatestJob<std::shared_ptr<const FitState>>::Work Document::nextFit() {
  FitJob job;
  job.generation = generation_;
  job.snapshotRevision = snapshotRevision_;
  job.tracksRevision = tracksRevision_;
  job.problem = problem_;
  job.tracks = tracks_;
  job.request = spec_;
  // A fixed model (the live R^2 preview) has no leave-one-out figure, as `fieldcal-cli fit
  // --r2 VALUE` without --loocv: the export writes the shown fit as it is.
  job.options = recommendOptions(spec_.method != R2Method::Fixed);
  job.reuse = carryOver_ ? carryOver_ : reusable(fitState_);
  carryOver_.reset();
  fitProgress_ = std::make_shared<JobProgress>();
  JobProgress::attach(fitProgress_, job.options);
  runningRequest_ = spec_;
  runningSnapshotRevision_ = snapshotRevision_;
  emit fitStarted(generation_);
  return [job]() { return runFit(job); };
}

void Document::onFitDone(std::shared_ptr<const FitState> state) {
  if (state->generation == generation_) {
    fitState_ = std::move(state);
    updateSelection();
    emit fitFinished(generation_);
    requestTrustMap();
    requestCurves();
  } else {
    // Superseded while it ran (slider moved on): drop it and fit the latest request. When
    // only the tracks changed meanwhile, its fit is the latest request's too.
    ++dropped_;
    carryOver_ = reusable(state);
    fitJob_.start();
  }
  updateBusy();
}

void Document::requestCurves() {
  if (curvesJob_.running()) return;  // onCurvesDone asks again
  curvesJob_.start();
  if (curvesJob_.running()) updateBusy();
}

// The scan of the shown model's shape, unless the curves are of it already (empty then).
LatestJob<CurvesOutcome>::Work Document::nextCurves() {
  if (!problem_) return {};
  const ModelSpec* shown = fitState_ && fitState_->snapshotRevision == snapshotRevision_ ? fitState_->spec() : nullptr;
  if (!shown) return {};
  const FitOptions base = fitState_->options;
  const FreeParameter parameter = freeParameterOf(base.kernel);
  const bool current = curves_.snapshotRevision == snapshotRevision_ && curves_.tracksRevision == tracksRevision_ &&
                       curves_.form == shown->form.value && curves_.parameter == parameter &&
                       sameShape(curves_.base, base, parameter);
  if (current) return {};
  CurvesOutcome job;
  job.form = shown->form.value;
  job.base = base;
  job.parameter = parameter;
  job.snapshotRevision = snapshotRevision_;
  job.tracksRevision = tracksRevision_;
  auto problem = problem_;
  auto tracks = tracks_;
  return [job, problem, tracks]() { return scanCurves(job, *problem, tracks.get()); };
}

void Document::onCurvesDone(CurvesOutcome out) {
  if (out.snapshotRevision == snapshotRevision_) {
    curves_ = std::move(out);
    emit curvesChanged();
  }
  requestCurves();  // the shown model or the tracks may have changed meanwhile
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
  trustJob_.request();
  updateBusy();
}

LatestJob<std::shared_ptr<const TrustMapOutcome>>::Work Document::nextTrustMap() {
  // Same fit as the last map: only the slice moved, keep its leave-one-out errors.
  std::shared_ptr<const ErrorEstimate> cached;
  if (trustMap_ && trustMap_->errors && fitState_ && trustMap_->fitGeneration == fitState_->generation)
    cached = trustMap_->errors;
  const quint64 request = trustRequest_;
  const int axis = trustAxis_;
  const double fraction = trustFraction_;
  auto problem = problem_;
  auto state = fitState_;
  return [=]() { return runTrustMap(request, problem, state, cached, axis, fraction, kTrustCells); };
}

void Document::onTrustMapDone(std::shared_ptr<const TrustMapOutcome> out) {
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
  if (trustEnabled_ && fitState_ && (!trustMap_ || trustMap_->request != trustRequest_)) trustJob_.start();
  updateBusy();
}

bool Document::busy() const {
  return fitJob_.running() || curvesJob_.running() || trustJob_.running() || exportRunning_;
}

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
  if (!modified) committedSpec_ = spec_;
  if (modified == modified_) return;
  modified_ = modified;
  emit modifiedChanged(modified_);
}


}  // namespace fieldcal::ui
