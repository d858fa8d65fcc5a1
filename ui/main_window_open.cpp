// The main window's file opening (main_window.h): the open and save dialogs, the files
// opened and what the status bar says of them, File > Open Recent, drag and drop.
#include "main_window.h"

#include <QAction>
#include <QDir>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QMimeData>
#include <QUrl>

#include "document.h"
#include "fieldcal/base/units.h"
#include "file_peek.h"
#include "recent_files.h"
#include "sample_data.h"

namespace fieldcal::ui {

namespace {

constexpr int kMaxRecent = 8;

}  // namespace

// "site/snapshot.csv": sample sites and repeat measurements share file names.
QString MainWindow::displayName(const QString& path) {
  const QFileInfo fi(path);
  return fi.absoluteDir().dirName() + QLatin1Char('/') + fi.fileName();
}

QString MainWindow::startDirectory() const {
  if (!lastDir_.isEmpty()) return lastDir_;
  if (!doc_->snapshotPath().isEmpty()) return QFileInfo(doc_->snapshotPath()).absolutePath();
  return QString();
}

QString MainWindow::askOpenPath(const QString& title, bool peerTables) {
  if (!interactive_) return {};
  const QString filter = peerTables
      ? tr("Snapshots and peers' tables (*.csv *.xml *.asc);;Snapshot CSV (*.csv);;"
           "VR Juggler CalibrationTable (*.xml);;COVISE calib.asc (*.asc);;All files (*)")
      : tr("CSV files (*.csv);;All files (*)");
  return QFileDialog::getOpenFileName(this, title, startDirectory(), filter);
}

QString MainWindow::askSavePath(const QString& title, const QString& suggestedName, const QString& filter) {
  if (!interactive_) return {};
  QString dir = startDirectory();
  // Name exports after the site ("ac-calibration.json"): snapshots are often all called
  // snapshot.csv, one directory per site.
  QString name = suggestedName;
  if (doc_->hasSnapshot()) {
    const QFileInfo fi(doc_->snapshotPath());
    const QString site = fi.baseName() == QLatin1String("snapshot") ? fi.absoluteDir().dirName() : fi.baseName();
    if (!site.isEmpty()) name = site + QLatin1Char('-') + suggestedName;
  }
  return QFileDialog::getSaveFileName(this, title, dir.isEmpty() ? name : dir + QLatin1Char('/') + name, filter);
}

bool MainWindow::openSnapshotFile(const QString& path, bool siblingTracks) {
  QString error;
  if (!doc_->openSnapshot(path, &error)) {
    report(tr("Cannot open snapshot"), error);
    return false;
  }
  lastDir_ = QFileInfo(path).absolutePath();
  addRecent(doc_->snapshotPath());
  if (doc_->importedFormat().isEmpty())
    info(tr("Opened %1: %2 nodes").arg(displayName(path)).arg(doc_->snapshot()->nodes.size()));
  else
    info(tr("Imported %1 (%2 table): %3 nodes, %4")
             .arg(displayName(path), doc_->importedFormat())
             .arg(doc_->snapshot()->nodes.size())
             .arg(QString::fromUtf8(unitName(doc_->snapshot()->unit))));
  if (siblingTracks) {
    const QString tracks = QFileInfo(path).absoluteDir().absoluteFilePath(QStringLiteral("tracks.csv"));
    if (QFileInfo::exists(tracks) && QFileInfo(tracks) != QFileInfo(path)) openTracksFile(tracks);
  }
  return true;
}

bool MainWindow::openTracksFile(const QString& path) {
  QString error;
  if (!doc_->openTracks(path, &error)) {
    report(tr("Cannot open tracks"), error);
    return false;
  }
  info(tr("Opened tracks %1: %2 lines").arg(displayName(path)).arg(doc_->tracks()->tracks.size()));
  return true;
}

bool MainWindow::openComparisonFile(const QString& path) {
  QString error;
  if (!doc_->openComparison(path, &error)) {
    report(tr("Cannot compare snapshots"), error);
    return false;
  }
  addRecent(QFileInfo(path).absoluteFilePath());
  const SnapshotComparison* c = doc_->comparison();
  info(tr("Comparing with %1: %2 nodes matched by %3, median difference %4 %5")
           .arg(displayName(path)).arg(c->pairs.size())
           .arg(QString::fromStdString(c->matchedBy)).arg(c->stats.median, 0, 'f', 2).arg(doc_->unitName()));
  return true;
}

bool MainWindow::openSample(const QString& site) {
  const QString dir = findSampleSite(site);
  if (dir.isEmpty()) {
    report(tr("No sample data"), tr("The bundled sample site '%1' was not found (looked in %2).")
                                     .arg(site, sampleSearchPaths().join(QStringLiteral(", "))));
    return false;
  }
  // The simulated sites have their tracks beside the snapshot; the measured sets have none.
  return openSnapshotFile(dir + QStringLiteral("/snapshot.csv"), true);
}

void MainWindow::addRecent(const QString& path) {
  recent_.removeAll(path);
  recent_.prepend(path);
  while (recent_.size() > kMaxRecent) recent_.removeLast();
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  if (!recentMenu_) return;
  recentMenu_->clear();
  const QStringList labels = recentFileLabels(recent_);
  for (int i = 0; i < recent_.size(); ++i) {
    const QString path = recent_[i];
    QAction* a = recentMenu_->addAction(QStringLiteral("&%1 %2").arg(i + 1).arg(labels[i]));
    a->setToolTip(path);
    a->setStatusTip(path);
    connect(a, &QAction::triggered, this, [this, path] {
      if (looksLikeTracks(path)) { openTracksFile(path); return; }
      if (maybeSave([this, path] { openSnapshotFile(path); })) openSnapshotFile(path);
    });
  }
  if (!recent_.isEmpty()) {
    recentMenu_->addSeparator();
    recentMenu_->addAction(tr("Clear List"), this, [this] {
      recent_.clear();
      rebuildRecentMenu();
    });
  }
  recentMenu_->setEnabled(!recent_.isEmpty());
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (!event->mimeData()->hasUrls()) return;
  for (const QUrl& url : event->mimeData()->urls()) {
    if (url.isLocalFile()) {
      event->acceptProposedAction();
      return;
    }
  }
}

void MainWindow::dropEvent(QDropEvent* event) {
  // One snapshot opens it (a snapshot already open: with Ctrl held, or as the second of
  // two dropped, it becomes the comparison); a tracks file opens as tracks.
  QStringList snapshots, tracks;
  for (const QUrl& url : event->mimeData()->urls()) {
    if (!url.isLocalFile()) continue;
    (looksLikeTracks(url.toLocalFile()) ? tracks : snapshots) << url.toLocalFile();
  }
  event->acceptProposedAction();
  const bool compare = event->keyboardModifiers().testFlag(Qt::ControlModifier) && doc_->hasSnapshot();
  if (!snapshots.isEmpty()) {
    if (compare) {
      openComparisonFile(snapshots.first());
    } else if (maybeSave([this, snapshots] { openSnapshotFile(snapshots.first()); }) &&
               openSnapshotFile(snapshots.first(), tracks.isEmpty()) && snapshots.size() > 1) {
      openComparisonFile(snapshots[1]);
    }
  }
  if (!tracks.isEmpty() && doc_->hasSnapshot()) openTracksFile(tracks.first());
}

}  // namespace fieldcal::ui
