// The main window's exports (main_window.h): the calibration (synchronous or in the
// background) and the other files, each reported in the same way by runExport.
#include "main_window.h"

#include <QAction>

#include "document.h"
#include "window_grab.h"

namespace fieldcal::ui {

bool MainWindow::runExport(const QString& failureTitle, const QString& written,
                           const std::function<bool(QString*)>& write) {
  QString error;
  if (!write(&error)) {
    report(failureTitle, error);
    return false;
  }
  info(written);
  return true;
}

// The four file exports after the calibration: a save dialog, then `exportTo`.
void MainWindow::connectExport(QAction* action, const QString& title, const QString& suggestedName,
                               const QString& filter, bool (MainWindow::*exportTo)(const QString&)) {
  connect(action, &QAction::triggered, this, [this, title, suggestedName, filter, exportTo] {
    const QString path = askSavePath(title, suggestedName, filter);
    if (!path.isEmpty()) (this->*exportTo)(path);
  });
}

bool MainWindow::exportCalibration(const QString& path) {
  return runExport(tr("Cannot export calibration"), tr("Calibration written to %1").arg(path),
                   [&](QString* error) { return doc_->exportCalibration(path, error); });
}

bool MainWindow::exportCalibrationInBackground(const QString& path, std::function<void()> then) {
  if (doc_->exportRunning()) {
    info(tr("An export is already running."));
    return false;
  }
  afterExport_ = std::move(then);
  if (!doc_->startExport(path)) return false;
  if (doc_->exportRunning()) info(tr("Exporting the calibration to %1…").arg(path));
  return true;
}

void MainWindow::onExportFinished(bool ok, const QString& path, const QString& error) {
  std::function<void()> then = std::move(afterExport_);
  afterExport_ = nullptr;
  if (doc_->lastExportCancelled()) {
    info(error);
    return;
  }
  if (!ok) {
    report(tr("Cannot export calibration"), error);
    return;
  }
  info(tr("Calibration written to %1").arg(path));
  if (then) then();
}

bool MainWindow::exportViewScreenshot(const QString& path) {
  return runExport(tr("Cannot save screenshot"), tr("Screenshot written to %1").arg(path),
                   [&](QString* error) { return saveImageAtomically(view_->renderImage(), path, error); });
}

bool MainWindow::exportWindowScreenshot(const QString& path) {
  return runExport(tr("Cannot save screenshot"), tr("Screenshot written to %1").arg(path),
                   [&](QString* error) { return saveImageAtomically(grabWindowWithViews(this), path, error); });
}

bool MainWindow::exportCorrectedTracks(const QString& path) {
  return runExport(tr("Cannot export corrected tracks"), tr("Corrected tracks written to %1").arg(path),
                   [&](QString* error) { return doc_->exportCorrectedTracks(path, error); });
}

bool MainWindow::exportPolyData(const QString& path) {
  return runExport(tr("Cannot export VTK PolyData"), tr("Lattice written to %1").arg(path),
                   [&](QString* error) { return doc_->exportPolyData(path, error); });
}

}  // namespace fieldcal::ui
