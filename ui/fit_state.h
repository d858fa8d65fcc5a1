// The outcome of one fit as the GUI shows it: the recommended fit that core
// recommendFit returned for the document's model specification, the runtime corrector
// built from it, and what it does to the straight-line tracks. Produced off the GUI
// thread, then shared read-only (std::shared_ptr<const FitState>) by every view.
#pragma once

#include <Eigen/Core>

#include <QString>

#include <memory>
#include <optional>
#include <vector>

#include "fieldcal/runtime/corrector.h"
#include "fieldcal/quality/evaluate.h"
#include "fieldcal/model/fit.h"
#include "fieldcal/model/model_spec.h"
#include "fieldcal/quality/reading_quality.h"
#include "fieldcal/select/recommended_fit.h"

namespace fieldcal::ui {

struct FitState {
  quint64 generation = 0;  // request counter value this result answers
  // The document's snapshot and tracks revisions it was computed with: a result can be
  // shown again for a new request only when it was fitted to the same data.
  quint64 snapshotRevision = 0, tracksRevision = 0;
  ModelSpec request;       // the specification that was fitted (Document::spec() then)
  // What core recommendFit returned for `request`: the resolved spec, the fit, the record
  // of how it was chosen and the notes for the user. Null when the fit failed.
  std::shared_ptr<const RecommendedFit> recommended;
  // Whether `recommended` was computed with RecommendOptions::computeLoocv (not for a
  // fixed model, the slider's, as the CLI without --loocv).
  bool withLoocv = false;
  FitOptions options;  // the fitted model's options (the resolved spec's)
  std::shared_ptr<const FitResult> fit;         // recommended->fit; null when the fit failed
  std::shared_ptr<const Corrector> corrector;   // null when the fit failed
  std::optional<TrackEvaluation> evaluation;    // when tracks are loaded
  // Corrected track samples, same shape as TrackSet::tracks[t].samples.
  std::vector<std::vector<Eigen::Vector3d>> correctedTracks;
  // Trust (core TrustEstimator) of each raw track reading, same shape as correctedTracks,
  // and how many readings are extrapolated (outside the nodes' hull) or in a fold.
  std::vector<std::vector<ReadingQuality>> trackQuality;
  std::size_t tracksOutside = 0, tracksInFold = 0;
  double maxOutside = 0.0;
  std::size_t nodesInFold = 0;  // lattice nodes where the correction is not one-to-one
  QString error;          // non-empty when the fit failed (FitError::what())
  double elapsedMs = 0.0; // wall time of fit + evaluation

  bool ok() const { return fit != nullptr; }
  // The resolved model specification (every part with its origin); null on failure.
  const ModelSpec* spec() const { return recommended ? &recommended->spec : nullptr; }
};

}  // namespace fieldcal::ui
