// The one entry point for "the recommended fit of this snapshot under these fixed parts":
// what `fieldcal-cli fit` runs and what the desktop app runs, so that both produce the
// same model, the same record of how it was chosen, and the same calibration file. It
// also decides, for every caller, dense or local (by size, or when asked) and the threads
// (select/fit_threads.h).
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fieldcal/base/units.h"
#include "fieldcal/io/tracks.h"
#include "fieldcal/model/fit.h"
#include "fieldcal/model/model_spec.h"
#include "fieldcal/model/selection_record.h"
#include "fieldcal/select/model_select.h"
#include "fieldcal/select/progress.h"

namespace fieldcal {

struct Calibration;  // io/calibration.h: the selection does not depend on the file format
struct Provenance;

struct RecommendedFit {
  ModelSpec spec;   // every part resolved, with its origin and criterion
  FitResult fit;    // the model fitted to all nodes
  std::optional<ModelSelection> selection;  // when the model was chosen (method auto)
  SelectionInfo record;                     // what the calibration file records of the choice
  // One line each for the user: the do-no-harm fallback, the planar tail, the tracks used
  // to choose. The CLI prints them; the desktop app shows them in its status bar.
  std::vector<std::string> notes;
  std::vector<std::string> choosingTracks, heldOutTracks;  // selection by tracks only
};

struct RecommendOptions {
  const TrackSet* tracks = nullptr;  // in the snapshot's units; for selection by tracks
  // Leave-one-out for the record (`loocv_rms`) of a fit whose model was not chosen by
  // cross-validation; off for the desktop app's live preview (then NaN).
  bool computeLoocv = true;
  std::string units;  // the length unit's name, for the notes
  // Called after each unit of work of a choice (a grid value, a candidate, the final fit;
  // progress.h), possibly from a worker thread, one call at a time with `done` rising to
  // `total`; it must not block. Not called for a fit that chooses nothing.
  std::function<void(const Progress&)> progress;
  // Polled between units of work: once it is true, recommendFit throws FitCancelled and
  // returns nothing.
  const std::atomic<bool>* cancel = nullptr;
  // Threads for independent candidates: 0 chooses by the problem's size
  // (selectionThreads), 1 is serial. The result does not depend on it. FIELDCAL_THREADS
  // in the environment and an address-space limit override it (fit_threads.h).
  int threads = 0;
  // Fit the local model (local_recommended.h) below the dense limit too (`fit --local`);
  // past kDenseFitLimit nodes it is always local.
  bool local = false;
  // The caller runs this one fit and nothing else on BLAS (fieldcal-cli), so the fit may
  // set BLAS's global thread count to one while candidates run on every core. The
  // desktop app leaves it false: its pool may be running another fit.
  bool ownsBlas = false;
};

// Fits `problem` as `request` asks. Parts with origin User are kept. With method Auto
// the others are chosen by K-fold cross-validation over the candidate families
// (model_select.h), or by the straight-line deviation on the 1st, 3rd, ... of the tracks
// when tracks are given. With Franke, Loocv or Tracks only R^2 is chosen, and with Fixed
// nothing is: the other parts keep the values of the request whose origin is Chosen (an
// earlier recommended fit's choice, e.g. the desktop app's model when its R^2 slider
// moves) and take their defaults where it is Default (hmq, displacement, linear, no
// smoothing). A simple form (none, rigid, affine) that is the user's, or was chosen and
// is not to be chosen again, is fitted as it is. Throws FitError when nothing can be
// fitted or the request is inconsistent (R^2 by tracks without tracks, a fixed R^2
// without a value, a kernel without the tail it needs), FitCancelled when `cancel` is set.
// Past kDenseFitLimit nodes, or with `options.local`, the parts are chosen on the central
// box's nodes and the local model is fitted (recommendLocalFit).
RecommendedFit recommendFit(const FitProblem& problem, const ModelSpec& request,
                            const RecommendOptions& options = {});

// Throws FitError when `nodes` is more than a calibration file holds (kMaxCalibrationNodes,
// the loader's cap): such a fit could not be loaded back, so it is refused before any work,
// with the memory a dense fit of that size would need. recommendFit and recommendLocalFit
// call it first.
void checkFitSize(std::size_t nodes);

// Why a fit of `nodes` nodes ran out of memory, for the front ends' messages: "out of
// memory fitting N nodes (a dense fit needs at least X MiB, a choice of the model about
// twice that; the address-space limit (ulimit -v) is Y MiB)".
std::string outOfMemoryMessage(std::size_t nodes);

// The calibration of a recommended fit (with its spec).
Calibration makeCalibration(const RecommendedFit& fit, Unit unit, Provenance provenance);

}  // namespace fieldcal
