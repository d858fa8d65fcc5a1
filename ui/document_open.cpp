// The Document's loading (document.h): File > Open Snapshot (a snapshot CSV, or a peer's
// measured table imported as `fieldcal-cli import` does), Open Tracks, Compare With. Each
// reads into temporaries and swaps them in only once everything validated.
#include <QDir>
#include <QFileInfo>
#include <QStringList>

#include <string_view>
#include <utility>

#include "document.h"
#include "document_text.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/import/import.h"
#include "fieldcal/io/snapshot_problem.h"
#include "file_peek.h"

namespace fieldcal::ui {

namespace {

// A tracks file (track, axis, ... columns) read as a snapshot would fail on a missing
// column or match no node; say what it is instead. True (with *error) when it is one.
bool isTracksFile(const QString& path, QString* error) {
  const QStringList columns = csvColumns(path);
  if (!looksLikeTracks(columns)) return false;
  if (error)
    *error = Document::tr("%1 is a tracks file (columns %2), not a snapshot: open it with File > Open Tracks.")
                 .arg(QDir::toNativeSeparators(path), columns.mid(0, 4).join(QLatin1Char(',')) + QStringLiteral("..."));
  return true;
}

// A peer's measured table (VR Juggler XML, COVISE calib.asc) opened as a snapshot is
// imported as `fieldcal-cli import` does; a snapshot CSV is read as it is. nullopt: CSV.
std::optional<import::Format> peerTableFormat(const std::string& path) {
  // Not a regular file, or unreadable: core's reader refuses it and names the error.
  const QByteArray head = fileHead(QString::fromLocal8Bit(path.c_str()), 64 * 1024);
  if (head.isEmpty()) return std::nullopt;
  return import::detectFormat(std::string_view(head.constData(), std::size_t(head.size())));
}

Snapshot readSnapshotOrPeerTable(const std::string& path, QString* importedAs) {
  const auto format = peerTableFormat(path);
  if (!format) return readSnapshotFile(path);
  if (*format == import::Format::Fcsv)
    throw InputError(path, 0, 0,
                     "a 3D Slicer markups file: a snapshot needs two of them (true points and "
                     "readings); make it with fieldcal-cli import TRUE.fcsv READINGS.fcsv -o snapshot.csv");
  import::Result imported = import::importFiles(format, {path}, import::Options{});
  Snapshot snap = std::move(imported.snapshot);
  // The calibration's provenance names the file the user opened, with its bytes' hash.
  for (const auto& [key, value] : snap.metadata)
    if (key == "import_sha256") snap.sha256 = value;
  if (importedAs) *importedAs = QString::fromUtf8(import::formatName(*format));
  return snap;
}

}  // namespace

bool Document::openSnapshot(const QString& path, QString* error) {
  if (isTracksFile(path, error)) return false;
  try {
    QString importedAs;
    auto snap = std::make_shared<Snapshot>(readSnapshotOrPeerTable(toLocal(path), &importedAs));
    importedFormat_ = importedAs;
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
  ++snapshotRevision_;
  ++tracksRevision_;
  tracks_.reset();
  tracksPath_.clear();
  comparison_.reset();
  comparisonSnapshot_.reset();
  comparisonPath_.clear();
  fitState_.reset();
  carryOver_.reset();
  curves_ = CurvesOutcome{};
  lastSelection_.reset();
  lastSelectionStale_ = false;
  trustMap_.reset();
  emit snapshotChanged();
  emit tracksChanged();
  emit comparisonChanged();
  emit specChanged();
  emit modelSelectionChanged();
  emit trustMapChanged();
  emit curvesChanged();
  setModified(false);
  // The current specification as it is: with nothing changed, recommendedSpec(), the
  // same fit as `fieldcal-cli fit SNAPSHOT` with no options.
  requestFit();
}

bool Document::openTracks(const QString& path, QString* error) {
  if (!snapshot_) {
    if (error) *error = tr("Open a snapshot before its tracks.");
    return false;
  }
  try {
    // Tracks in another unit than the snapshot are converted once (as the CLI does), so
    // the fit (in the snapshot's units) is evaluated on them directly.
    TrackSet read = readTracksFile(toLocal(path));
    convertUnits(read, snapshot_->unit);
    if (read.tracks.empty()) throw InputError(toLocal(path), 0, 0, "no tracks in file");
    tracks_ = std::make_shared<const TrackSet>(std::move(read));
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  tracksPath_ = QFileInfo(path).absoluteFilePath();
  ++tracksRevision_;
  emit tracksChanged();
  // Evaluates the shown fit on them; only R^2 by tracks fits again.
  requestFit();
  return true;
}

void Document::closeTracks() {
  if (!tracks_) return;
  tracks_.reset();
  tracksPath_.clear();
  ++tracksRevision_;
  emit tracksChanged();
  requestFit();
}

bool Document::openComparison(const QString& path, QString* error) {
  if (!snapshot_) {
    if (error) *error = tr("Open a snapshot before a comparison snapshot.");
    return false;
  }
  if (isTracksFile(path, error)) return false;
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

}  // namespace fieldcal::ui
