// The document/controller of the desktop application (Qt Core only, no widgets): owns
// the loaded snapshot, tracks and comparison snapshot, the model specification (ModelSpec,
// the request as the user has edited it) and the current fit. Every fit is core
// recommendFit, the entry point `fieldcal-cli fit` uses, run on the thread pool; every
// request carries a generation number and a result that is no longer the latest is
// dropped, so the GUI thread never waits and never shows a stale fit. The document adds
// no selection policy of its own: it only edits the specification.
#pragma once

#include <QFutureWatcher>
#include <QObject>
#include <QString>

#include <atomic>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>

#include "fieldcal/io/calibration.h"
#include "fieldcal/quality/compare.h"
#include "fieldcal/model/fit.h"
#include "fieldcal/select/model_select.h"
#include "fieldcal/model/model_spec.h"
#include "fieldcal/select/free_parameter.h"
#include "fieldcal/select/r2_select.h"
#include "fieldcal/select/recommended_fit.h"
#include "fieldcal/io/snapshot.h"
#include "fieldcal/io/tracks.h"
#include "fieldcal/select/trust_map.h"
#include "fit_state.h"
#include "latest_job.h"

namespace fieldcal::ui {

// Result of an off-thread objective scan (for the objective plot): the curves over the
// model's free parameter (R^2 for the multiquadrics, lambda for r and r^3).
struct CurvesOutcome {
  // What was scanned: the model shape (all but `parameter` fixed) and the document's data
  // revisions.
  ModelForm form = ModelForm::Interpolant;
  FitOptions base;
  FreeParameter parameter = FreeParameter::R2;
  quint64 snapshotRevision = 0, tracksRevision = 0;
  R2Curve loocv;   // .r2 holds the parameter's values, for either parameter
  R2Curve tracks;  // empty without tracks
  // Where the leave-one-out scan's fits succeeded (the slider's range); nullopt when none
  // did or nothing was scanned.
  std::optional<std::pair<double, double>> usable;
  // The scanned value with the lowest leave-one-out error (NaN without one).
  double loocvBest = std::numeric_limits<double>::quiet_NaN();
};

// The trust map of one fit (core ErrorEstimate + TrustEstimator sampled by
// computeTrustSlice), computed off-thread after every fit and slice change while the
// trust map is enabled. The leave-one-out errors are reused while only the slice moves.
struct TrustMapOutcome {
  quint64 request = 0;        // trust-map request counter value this result answers
  quint64 fitGeneration = 0;  // FitState::generation it was computed for
  std::shared_ptr<const ErrorEstimate> errors;  // null on failure
  std::shared_ptr<const TrustSlice> slice;      // null on failure
  double outsideFraction = 0.0;  // of the slice's samples outside the nodes' hull
  double foldFraction = 0.0;     // of the slice's samples in a fold
  double errorsMs = 0.0;         // leave-one-out errors (0 when reused)
  double sliceMs = 0.0;          // sampling the slice
  QString error;                 // why there is no map
  bool ok() const { return slice != nullptr; }
};

// What an export computes in the background, and its result.
struct ExportRequest {
  std::shared_ptr<const FitProblem> problem;
  std::shared_ptr<const RecommendedFit> reuse;
  ModelSpec spec;
  RecommendOptions options;
  std::shared_ptr<const TrackSet> tracks;
  Unit unit = Unit::Centimetre;
  std::string sourcePath, sourceSha;
};
struct ExportOutcome {
  std::optional<Calibration> calibration;
  QString error;
};

// The progress of one background job that chooses (a fit or an export), as core's
// recommendFit reports it (select/progress.h), and its cancel flag. The pool thread
// writes it (report() holds a lock only to copy a few numbers and a short text, so it
// never waits on the GUI); the GUI thread reads it (the status bar's timer, the tests).
class JobProgress {
 public:
  struct State {
    std::size_t done = 0, total = 0;  // units of work; total 0 until core reports one
    std::size_t reports = 0;          // how many times core reported
    QString what;                     // the step just done
  };
  void report(const Progress& p) {
    const QString what = QString::fromStdString(p.what);
    std::lock_guard<std::mutex> lock(mutex_);
    state_.done = p.done;
    state_.total = p.total;
    ++state_.reports;
    state_.what = what;
  }
  State state() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return state_;
  }
  // The options' progress callback and cancel flag, both into this (kept alive by them).
  static void attach(const std::shared_ptr<JobProgress>& job, RecommendOptions& options) {
    options.progress = [job](const Progress& p) { job->report(p); };
    options.cancel = &job->cancel;
  }
  std::atomic<bool> cancel{false};

 private:
  mutable std::mutex mutex_;
  State state_;
};

class Document : public QObject {
  Q_OBJECT

 public:
  explicit Document(QObject* parent = nullptr);
  ~Document() override;

  // --- loading: each reads into a temporary and swaps it in only on success, so a bad
  // file leaves the session as it was. On failure returns false and sets *error to the
  // core's message ("file:line:column: reason").
  // Opening a snapshot fits it with the current specification (recommendedSpec() unless
  // changed: the same as `fieldcal-cli fit` with no options).
  bool openSnapshot(const QString& path, QString* error);
  bool openTracks(const QString& path, QString* error);
  bool openComparison(const QString& path, QString* error);
  void closeTracks();
  void closeComparison();

  bool hasSnapshot() const { return snapshot_ != nullptr; }
  const Snapshot* snapshot() const { return snapshot_.get(); }
  const FitProblem* problem() const { return problem_.get(); }
  const TrackSet* tracks() const { return tracks_.get(); }
  const Snapshot* comparisonSnapshot() const { return comparisonSnapshot_.get(); }
  const SnapshotComparison* comparison() const { return comparison_.get(); }
  QString snapshotPath() const { return snapshotPath_; }
  // The peer format the snapshot was imported from ("vrjuggler", "covise"), or empty
  // for a snapshot CSV (File > Open Snapshot reads both; docs/FORMATS.md "Importing").
  QString importedFormat() const { return importedFormat_; }
  QString tracksPath() const { return tracksPath_; }
  QString comparisonPath() const { return comparisonPath_; }
  QString unitName() const;

  // Mean nearest-neighbour node spacing h, and the slider's R^2 range (core's
  // r2SearchRange). Zero without a snapshot.
  double nodeSpacing() const;
  std::pair<double, double> r2Range() const;
  // The free parameter of the model as it stands (resolvedSpec: R^2 for the
  // multiquadrics, lambda for r and r^3), its scale (h^2 or |phi(h)|) and the range core
  // offers for it (free_parameter.h); scale and range are zero without a snapshot.
  FreeParameter freeParameter() const;
  double parameterScale() const;
  std::pair<double, double> parameterRange() const;

  // --- the model specification
  // The request as the user has edited it (what recommendFit is asked for). Setting a
  // different one refits off-thread; `userChoice` marks the calibration modified. It is
  // kept when another snapshot is opened.
  ModelSpec spec() const { return spec_; }
  void setSpec(const ModelSpec& spec, bool userChoice = true);
  // The model as it stands: the shown fit's resolved parts (with their origins), the
  // request's own (user) parts over them, and the request's method, rule and folds. The
  // controls show it, and the edits below start from it, so that an edit keeps what the
  // last fit chose unless it asks for a new choice. The request itself without a fit.
  ModelSpec resolvedSpec() const;
  // The fit options of resolvedSpec() (the plots' R^2 marker, the slider).
  FitOptions options() const { return resolvedSpec().fitOptions(); }

  // Edits of the specification, each one setSpec (the controls call these):
  // R^2 fixed at `r2` and nothing chosen (method fixed): the slider's live preview.
  void setR2(double r2, bool userChoice = true);
  // The same for the model's free parameter: setR2, or lambda fixed at `value` (>= 0)
  // with nothing chosen.
  void setParameter(double value, bool userChoice = true);
  // One part fixed; the parts that are not the user's are chosen again (method auto),
  // R^2 too unless the user fixed it.
  void setKernel(const Kernel& kernel);
  void setTarget(Target target);
  void setTail(PolyTail tail, bool inPlane = false);
  void setSmoothing(double lambda);
  // The model's form: nullopt chooses it (auto); a simple form (none, rigid, affine)
  // also frees kernel, target, tail, R^2 and smoothing, which it does not have.
  void setForm(std::optional<ModelForm> form);
  // R^2 back to its default and chosen by `method` (Franke, LOOCV, tracks; auto chooses
  // every part that is not the user's), the rest of the model kept.
  void selectR2(R2Method method, bool userChoice = true);
  // "Best model": every part back to its default and chosen by cross-validation (the
  // rule and folds are kept).
  void selectModel(bool userChoice = true);
  // How the candidates' scores become a choice (fit --selection-rule); chooses again.
  void setSelectionRule(SelectionRule rule);
  SelectionRule selectionRule() const { return spec_.rule; }

  // The last fit whose model was chosen by cross-validation (with every candidate's
  // figures, for the model table); null before the first. Stale once the shown fit is
  // another one (R^2 or a part changed since).
  std::shared_ptr<const RecommendedFit> lastSelection() const { return lastSelection_; }
  const ModelSelection* modelSelection() const {
    return lastSelection_ && lastSelection_->selection ? &*lastSelection_->selection : nullptr;
  }
  bool modelSelectionStale() const;

  // --- trust map (off until enabled; the 3D view's trust layer enables it)
  void setTrustMapEnabled(bool enabled);
  bool trustMapEnabled() const { return trustEnabled_; }
  // Slice normal to `axis` (0 x, 1 y, 2 z) at `fraction` (0..1) of the padded node box.
  void setTrustSlice(int axis, double fraction);
  int trustAxis() const { return trustAxis_; }
  double trustFraction() const { return trustFraction_; }
  static constexpr int kTrustCells = 64;
  std::shared_ptr<const TrustMapOutcome> trustMap() const { return trustMap_; }
  std::shared_ptr<const FitState> fitState() const { return fitState_; }
  // Whether the shown fit answers the latest request (false while a refit runs).
  bool fitIsCurrent() const { return fitState_ && fitState_->generation == generation_; }

  const CurvesOutcome& curves() const { return curves_; }

  // True while a fit, scan or trust map is running or queued.
  bool busy() const;
  // Processes events until idle or the timeout (ms) expires; returns busy() == false.
  bool waitForIdle(int timeoutMs = 10000);
  quint64 generation() const { return generation_; }
  int droppedResults() const { return dropped_; }

  // Unsaved calibration choices (the specification changed since load or the last export).
  bool isModified() const { return modified_; }
  // false also commits the current specification (an export, or a change not the user's).
  void setModified(bool modified);
  // The specification as of the last open or export (or the last change that was not the
  // user's): what a session that discards the unsaved choices keeps. spec() when not
  // modified.
  ModelSpec committedSpec() const { return modified_ ? committedSpec_ : spec_; }

  // --- exports (atomic writes; false + *error on failure)
  // Synchronous: computes (when the shown fit does not answer the specification yet, a
  // refit) and writes, then returns. For --export-calibration and scripts. A fixed model
  // is written without its leave-one-out figure, as `fieldcal-cli fit --r2 VALUE` does.
  bool exportCalibration(const QString& path, QString* error);
  // The same in the background (File > Export Calibration, the close's Save): returns at
  // once (false when an export is already running) and emits exportStarted, then
  // exportFinished. cancelExport() makes it write nothing and stops its computation at
  // core's next unit of work.
  bool startExport(const QString& path);
  void cancelExport();
  bool exportRunning() const { return exportRunning_; }
  bool lastExportCancelled() const { return exportCancelled_; }
  // Cancels the running fit of a choice (e.g. Best model): the specification goes back to
  // the one the shown fit answers, with its modified state, and the choice stops at core's
  // next unit of work; false when there is none. (Any running fit that a newer request
  // makes useless is stopped so too.)
  bool cancelFit();
  // The progress of the latest fit and export started (state() all zero before the first;
  // a fit that chooses nothing reports none).
  JobProgress::State fitProgress() const { return fitProgress_ ? fitProgress_->state() : JobProgress::State{}; }
  JobProgress::State exportProgress() const {
    return exportProgress_ ? exportProgress_->state() : JobProgress::State{};
  }
  // Whether the running fit chooses something (method not fixed): the long ones.
  bool choosing() const { return fitJob_.running() && spec_.method != R2Method::Fixed; }
  bool exportCorrectedTracks(const QString& path, QString* error) const;
  bool exportPolyData(const QString& path, QString* error) const;
  // The calibration that exportCalibration writes: core makeCalibration of exactly what
  // recommendFit returns for spec() (the shown fit when it is that, else fitted again
  // here, synchronously), as `fieldcal-cli fit` writes it.
  std::optional<Calibration> makeCurrentCalibration(QString* error) const;

 signals:
  void snapshotChanged();
  void tracksChanged();
  void comparisonChanged();
  void specChanged();
  void fitStarted(quint64 generation);
  void fitFinished(quint64 generation);  // fitState() is the new result (ok or failed)
  void curvesChanged();
  void modifiedChanged(bool modified);
  void busyChanged(bool busy);
  void modelSelectionChanged();    // a new selection, cleared, or stale
  void trustMapSettingsChanged();  // enabled, axis or position
  void trustMapChanged();          // trustMap() is the new result (or null)
  void exportStarted(const QString& path);
  // ok: written; else `error` says why (a failure, or a cancel).
  void exportFinished(bool ok, const QString& path, const QString& error);

 private:
  // The three background jobs: request* asks for the latest state's result, next* builds
  // the work that answers it (on the GUI thread), on*Done takes its result (latest_job.h).
  void requestFit();
  LatestJob<std::shared_ptr<const FitState>>::Work nextFit();
  void onFitDone(std::shared_ptr<const FitState> state);
  void requestCurves();
  LatestJob<CurvesOutcome>::Work nextCurves();
  void onCurvesDone(CurvesOutcome out);
  void resetForNewSnapshot();
  void updateBusy();
  void updateSelection();
  void requestTrustMap();
  LatestJob<std::shared_ptr<const TrustMapOutcome>>::Work nextTrustMap();
  void onTrustMapDone(std::shared_ptr<const TrustMapOutcome> out);
  bool prepareExport(ExportRequest& out, QString* error) const;
  bool writeExport(const Calibration& cal, const ModelSpec& spec, const QString& path, QString* error);
  void onExportDone();
  // `state` when its recommended fit can be shown again for the current request and data
  // without fitting again (only its evaluation on the tracks is redone); else null.
  std::shared_ptr<const FitState> reusable(const std::shared_ptr<const FitState>& state) const;
  RecommendOptions recommendOptions(bool computeLoocv) const;

  std::shared_ptr<const Snapshot> snapshot_;
  std::shared_ptr<const FitProblem> problem_;
  std::shared_ptr<const TrackSet> tracks_;
  std::shared_ptr<const Snapshot> comparisonSnapshot_;
  std::shared_ptr<const SnapshotComparison> comparison_;
  QString snapshotPath_, tracksPath_, comparisonPath_;
  QString importedFormat_;

  ModelSpec spec_ = recommendedSpec();
  ModelSpec committedSpec_ = recommendedSpec();  // committedSpec() while modified
  std::shared_ptr<const FitState> fitState_;
  CurvesOutcome curves_;

  quint64 generation_ = 0;         // latest requested fit
  quint64 snapshotRevision_ = 0;   // bumps when a snapshot is opened
  quint64 tracksRevision_ = 0;     // bumps when tracks are opened or closed
  int dropped_ = 0;
  bool modified_ = false;
  bool lastBusy_ = false;
  // Set when a result for an older request is dropped whose fit the latest request can
  // reuse (only the tracks changed meanwhile).
  std::shared_ptr<const FitState> carryOver_;

  LatestJob<std::shared_ptr<const FitState>> fitJob_{
      this, [this] { return nextFit(); }, [this](std::shared_ptr<const FitState> s) { onFitDone(std::move(s)); }};
  // The running (or last) fit's progress and cancel flag, and what it was started for.
  std::shared_ptr<JobProgress> fitProgress_;
  ModelSpec runningRequest_;
  quint64 runningSnapshotRevision_ = 0;
  LatestJob<CurvesOutcome> curvesJob_{
      this, [this] { return nextCurves(); }, [this](CurvesOutcome out) { onCurvesDone(std::move(out)); }};

  std::shared_ptr<const RecommendedFit> lastSelection_;
  bool lastSelectionStale_ = false;

  bool trustEnabled_ = false;
  int trustAxis_ = 2;
  double trustFraction_ = 0.5;
  quint64 trustRequest_ = 0;
  std::shared_ptr<const TrustMapOutcome> trustMap_;
  LatestJob<std::shared_ptr<const TrustMapOutcome>> trustJob_{
      this, [this] { return nextTrustMap(); },
      [this](std::shared_ptr<const TrustMapOutcome> out) { onTrustMapDone(std::move(out)); }};

  bool exportRunning_ = false, exportCancelled_ = false;
  QString exportPath_;
  ModelSpec exportSpec_;
  QFutureWatcher<ExportOutcome> exportWatcher_;
  std::shared_ptr<JobProgress> exportProgress_;

  // What an edit replaced while the shown fit answered it (cancelFit restores it).
  struct BeforeEdit {
    ModelSpec spec, committed;
    bool modified = false;
  };
  std::optional<BeforeEdit> beforeEdit_;
};

}  // namespace fieldcal::ui
