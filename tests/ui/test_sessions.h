// Helpers of the GUI tests that open the test site in a Document or a MainWindow and
// compare what the document shows with core recommendFit.
#pragma once

#include <QtTest/QtTest>

#include "document.h"
#include "fieldcal/select/recommended_fit.h"
#include "main_window.h"
#include "test_support.h"

namespace fieldcal::ui::test {

// Opens the test snapshot (and its tracks) and waits for what opening starts.
inline bool load(Document& doc, bool withTracks = true) {
  QString error;
  if (!doc.openSnapshot(dataFile("snapshot.csv"), &error)) return false;
  if (withTracks && !doc.openTracks(dataFile("tracks.csv"), &error)) return false;
  return doc.waitForIdle(20000);
}

// The same in a main window (fails the calling test on an error).
inline void openTestSite(MainWindow& w) {
  QVERIFY(w.openSnapshotFile(dataFile("snapshot.csv"), false));
  QVERIFY(w.openTracksFile(dataFile("tracks.csv")));
  QVERIFY(w.document()->waitForIdle(20000));
}

// What core recommendFit returns for `spec` on the document's snapshot (no tracks, as
// the document passes them only to choose R^2 by tracks).
inline RecommendedFit expected(const Document& doc, const ModelSpec& spec) {
  RecommendOptions o;
  o.units = doc.unitName().toStdString();
  return recommendFit(*doc.problem(), spec, o);
}

inline const RecommendedFit& shown(const Document& doc) { return *doc.fitState()->recommended; }

// The parts of the model (resolvedSpec() keeps the request's folds, 0 for the default).
inline bool sameModel(const ModelSpec& a, const ModelSpec& b) {
  return a.form == b.form && a.kernel == b.kernel && a.target == b.target && a.tail == b.tail &&
         a.tailInPlane == b.tailInPlane && a.r2 == b.r2 && a.smoothing == b.smoothing;
}

}  // namespace fieldcal::ui::test
