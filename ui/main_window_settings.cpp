// MainWindow's persistence: QSettings for the layout, layer toggles, fit options and
// recent files, and the crash-safe session (open files and R^2, saved shortly after every
// change by the debounce timer set up in the constructor).
#include "main_window.h"

#include <QAction>
#include <QFileInfo>
#include <QSettings>

#include "distortion_view.h"
#include "document.h"
#include "layer_keys.h"

namespace fieldcal::ui {

void MainWindow::restoreSettings() {
  QSettings s;
  restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray());
  restoreState(s.value(QStringLiteral("window/state")).toByteArray());
  recent_ = s.value(QStringLiteral("recentFiles")).toStringList();
  lastDir_ = s.value(QStringLiteral("lastDirectory")).toString();
  for (int i = 0; i < DistortionView::LayerCount; ++i)
    layerActions_[static_cast<std::size_t>(i)]->setChecked(
        s.value(QStringLiteral("view/") + QLatin1String(kLayerKeys[i]), kLayerDefaultVisible[i]).toBool());
  FitOptions o = doc_->options();
  if (auto k = Kernel::parse(s.value(QStringLiteral("fit/kernel")).toString().toStdString())) o.kernel = *k;
  if (auto t = parseTarget(s.value(QStringLiteral("fit/target")).toString().toStdString())) o.target = *t;
  if (auto p = parsePoly(s.value(QStringLiteral("fit/poly")).toString().toStdString())) o.poly = *p;
  doc_->setOptions(o, false);
  rebuildRecentMenu();
}

void MainWindow::saveSettings() {
  if (!persist_) return;
  QSettings s;
  s.setValue(QStringLiteral("window/geometry"), saveGeometry());
  s.setValue(QStringLiteral("window/state"), saveState());
  s.setValue(QStringLiteral("recentFiles"), recent_);
  s.setValue(QStringLiteral("lastDirectory"), lastDir_);
  for (int i = 0; i < DistortionView::LayerCount; ++i)
    s.setValue(QStringLiteral("view/") + QLatin1String(kLayerKeys[i]), layerActions_[static_cast<std::size_t>(i)]->isChecked());
  const FitOptions o = doc_->options();
  s.setValue(QStringLiteral("fit/kernel"), QString::fromStdString(o.kernel.name()));
  s.setValue(QStringLiteral("fit/target"), QString::fromLatin1(targetName(o.target)));
  s.setValue(QStringLiteral("fit/poly"), QString::fromLatin1(polyName(o.poly)));
  s.setValue(QStringLiteral("session/snapshot"), doc_->snapshotPath());
  s.setValue(QStringLiteral("session/tracks"), doc_->tracksPath());
  s.setValue(QStringLiteral("session/comparison"), doc_->comparisonPath());
  s.setValue(QStringLiteral("session/r2"), o.r2);
}

bool MainWindow::restoreSession() {
  QSettings s;
  const QString snapshot = s.value(QStringLiteral("session/snapshot")).toString();
  if (snapshot.isEmpty() || !QFileInfo::exists(snapshot)) return false;
  // The session's options are restored, not chosen again: only R^2 is refined until
  // the session's own R^2 below replaces it.
  const bool model = doc_->selectModelOnOpen();
  doc_->setSelectModelOnOpen(false);
  const bool opened = openSnapshotFile(snapshot, false);
  doc_->setSelectModelOnOpen(model);
  if (!opened) return false;
  const QString tracks = s.value(QStringLiteral("session/tracks")).toString();
  if (!tracks.isEmpty() && QFileInfo::exists(tracks)) openTracksFile(tracks);
  const QString comparison = s.value(QStringLiteral("session/comparison")).toString();
  if (!comparison.isEmpty() && QFileInfo::exists(comparison)) openComparisonFile(comparison);
  bool isNumber = false;
  const double r2 = s.value(QStringLiteral("session/r2")).toDouble(&isNumber);
  if (isNumber && r2 > 0.0) doc_->setR2(r2, false);
  return true;
}

}  // namespace fieldcal::ui
