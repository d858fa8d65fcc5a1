// The document/controller of the desktop application (Qt Core only, no widgets): owns
// the loaded snapshot, tracks and comparison snapshot, the current fit options and the
// current fit. Fits, R^2 selections and objective scans run on the thread pool; every
// request carries a generation number and a result that is no longer the latest is
// dropped, so the GUI thread never waits and never shows a stale fit.
#pragma once

#include <QFutureWatcher>
#include <QObject>
#include <QString>

#include <memory>
#include <optional>

#include "fieldcal/calibration.h"
#include "fieldcal/compare.h"
#include "fieldcal/fit.h"
#include "fieldcal/model_select.h"
#include "fieldcal/r2_select.h"
#include "fieldcal/snapshot.h"
#include "fieldcal/tracks.h"
#include "fieldcal/trust_map.h"
#include "fit_state.h"

namespace fieldcal::ui {

// Result of an off-thread R^2 selection.
struct SelectionOutcome {
  quint64 revision = 0;  // options revision the selection started from
  std::optional<R2Selection> selection;
  std::optional<ModelSelection> model;  // when the whole model was chosen (selectModel)
  QString error;
};

// Result of an off-thread objective scan (for the objective plot).
struct CurvesOutcome {
  quint64 revision = 0;
  R2Curve loocv;
  R2Curve tracks;  // empty without tracks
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

class Document : public QObject {
  Q_OBJECT

 public:
  explicit Document(QObject* parent = nullptr);
  ~Document() override;

  // --- loading: each reads into a temporary and swaps it in only on success, so a bad
  // file leaves the session as it was. On failure returns false and sets *error to the
  // core's message ("file:line:column: reason").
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
  QString tracksPath() const { return tracksPath_; }
  QString comparisonPath() const { return comparisonPath_; }
  QString unitName() const;

  // Mean nearest-neighbour node spacing h, and the slider's R^2 range (core's
  // r2SearchRange). Zero without a snapshot.
  double nodeSpacing() const;
  std::pair<double, double> r2Range() const;

  // --- fitting
  FitOptions options() const { return options_; }
  // Changing options refits off-thread. `userChoice` marks the calibration modified.
  void setOptions(const FitOptions& options, bool userChoice = true);
  void setR2(double r2, bool userChoice = true);
  // Runs core selectR2 off-thread, then applies the chosen R^2 and refits. A result
  // that arrives after the user changed the options again is dropped.
  void selectR2(R2Method method, bool userChoice = true);
  // Runs core selectModel off-thread (kernel, target, polynomial, smoothing and R^2, the
  // choice `fieldcal-cli fit` makes by default), then applies the best candidate.
  void selectModel(bool userChoice = true);
  // What opening a snapshot chooses automatically: the whole model (selectModel, the
  // CLI's default; on by default) or, when off, only R^2 (selectR2 auto) with the current
  // kernel, target and polynomial — for a restored session or options given on the
  // command line.
  // How selectModel turns the candidates' scores into a choice (as fit --selection-rule).
  void setSelectionRule(SelectionRule rule) { selectionRule_ = rule; }
  SelectionRule selectionRule() const { return selectionRule_; }
  void setSelectModelOnOpen(bool on) { selectModelOnOpen_ = on; }
  bool selectModelOnOpen() const { return selectModelOnOpen_; }
  // The last model selection with every candidate's figures; stale once the current
  // options are no longer the chosen model's (changed by hand or by another choice).
  const std::optional<ModelSelection>& modelSelection() const { return modelSelection_; }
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
  const SelectionInfo& selectionInfo() const { return selection_; }

  const CurvesOutcome& curves() const { return curves_; }

  // True while a fit, selection or scan is running or queued.
  bool busy() const;
  // Processes events until idle or the timeout (ms) expires; returns busy() == false.
  bool waitForIdle(int timeoutMs = 10000);
  quint64 generation() const { return generation_; }
  int droppedResults() const { return dropped_; }

  // Unsaved calibration choices (options changed since load or the last export).
  bool isModified() const { return modified_; }
  void setModified(bool modified);

  // --- exports (atomic writes; false + *error on failure)
  bool exportCalibration(const QString& path, QString* error);
  bool exportCorrectedTracks(const QString& path, QString* error) const;
  bool exportPolyData(const QString& path, QString* error) const;
  // The calibration that exportCalibration writes.
  std::optional<Calibration> makeCurrentCalibration(QString* error) const;

 signals:
  void snapshotChanged();
  void tracksChanged();
  void comparisonChanged();
  void optionsChanged();
  void fitStarted(quint64 generation);
  void fitFinished(quint64 generation);  // fitState() is the new result (ok or failed)
  void selectionStarted(QString method);
  void selectionFinished(QString method, double r2);
  void selectionFailed(QString method, QString message);
  void selectionDropped(QString method);  // overtaken by a user change: not applied
  void curvesChanged();
  void modifiedChanged(bool modified);
  void busyChanged(bool busy);
  void modelSelectionChanged();    // a new selection, cleared, or stale
  void trustMapSettingsChanged();  // enabled, axis or position
  void trustMapChanged();          // trustMap() is the new result (or null)

 private:
  void requestFit();
  void startFit();
  void onFitDone();
  void requestCurves();
  void onSelectionDone();
  void onCurvesDone();
  void resetForNewSnapshot();
  void updateBusy();
  void requestTrustMap();
  void startTrustMap();
  void onTrustMapDone();

  std::shared_ptr<const Snapshot> snapshot_;
  std::shared_ptr<const FitProblem> problem_;
  std::shared_ptr<const TrackSet> tracks_;
  std::shared_ptr<const Snapshot> comparisonSnapshot_;
  std::shared_ptr<const SnapshotComparison> comparison_;
  QString snapshotPath_, tracksPath_, comparisonPath_;

  FitOptions options_;
  quint64 optionsRevision_ = 0;  // bumps on every options/data change
  SelectionInfo selection_;
  std::shared_ptr<const FitState> fitState_;
  CurvesOutcome curves_;

  quint64 generation_ = 0;         // latest requested fit
  quint64 startedGeneration_ = 0;  // fit currently running (if fitRunning_)
  bool fitRunning_ = false;
  int dropped_ = 0;
  bool modified_ = false;
  bool lastBusy_ = false;
  QString selectionMethod_;
  bool selectionUserChoice_ = true;

  QFutureWatcher<std::shared_ptr<const FitState>> fitWatcher_;
  QFutureWatcher<SelectionOutcome> selectionWatcher_;
  QFutureWatcher<CurvesOutcome> curvesWatcher_;
  bool selectionRunning_ = false;
  bool curvesRunning_ = false;

  SelectionRule selectionRule_ = SelectionRule::OneStandardError;
  bool selectModelOnOpen_ = true;
  bool openedWithModel_ = false;  // the open's automatic choice was the whole model
  quint64 modelRevision_ = 0;     // bumps on options and snapshot changes (not tracks)
  std::optional<ModelSelection> modelSelection_;
  bool lastModelStale_ = false;

  bool trustEnabled_ = false;
  int trustAxis_ = 2;
  double trustFraction_ = 0.5;
  quint64 trustRequest_ = 0;
  bool trustRunning_ = false;
  std::shared_ptr<const TrustMapOutcome> trustMap_;
  QFutureWatcher<std::shared_ptr<const TrustMapOutcome>> trustWatcher_;
};

}  // namespace fieldcal::ui
