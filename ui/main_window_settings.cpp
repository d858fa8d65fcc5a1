// MainWindow's persistence: QSettings for the layout, layer toggles, the model
// specification and recent files, and the crash-safe session (open files, saved shortly
// after every change by the debounce timer set up in the constructor).
#include "main_window.h"

#include <QAction>
#include <QFileInfo>
#include <QSettings>

#include <cstdio>

#include "distortion_view.h"
#include "document.h"
#include "fieldcal/model/model_spec.h"
#include "layer_keys.h"

namespace fieldcal::ui {

namespace {
// The model specification as the calibration file records it (core modelSpecToJson):
// every part with its origin, R^2 and smoothing included.
const QString kSpecKey = QStringLiteral("fit/spec");
}  // namespace

void MainWindow::restoreSettings() {
  QSettings s;
  restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray());
  restoreState(s.value(QStringLiteral("window/state")).toByteArray());
  recent_ = s.value(QStringLiteral("recentFiles")).toStringList();
  lastDir_ = s.value(QStringLiteral("lastDirectory")).toString();
  for (int i = 0; i < DistortionView::LayerCount; ++i)
    layerActions_[static_cast<std::size_t>(i)]->setChecked(
        s.value(QStringLiteral("view/") + QLatin1String(kLayerKeys[i]), kLayerDefaultVisible[i]).toBool());
  // A stored specification that does not parse (another version, edited by hand) is
  // ignored: the recommended default then applies.
  ModelSpec spec = recommendedSpec();
  const QByteArray stored = s.value(kSpecKey).toString().toUtf8();
  if (!stored.isEmpty()) {
    try {
      spec = parseModelSpec(std::string_view(stored.constData(), static_cast<std::size_t>(stored.size())),
                            s.fileName().toStdString());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "fieldcal: ignoring the stored model specification: %s\n", e.what());
    }
  }
  doc_->setSpec(spec, false);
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
  // The request as the user edited it (not the resolved model): fitted again after a
  // restart it gives the same model, what the user fixed (R^2, lambda, ...) stays fixed
  // and what was left to the choice is chosen again.
  s.setValue(kSpecKey, QString::fromStdString(modelSpecToJson(doc_->spec())));
  // Keys of older versions, superseded by fit/spec.
  for (const char* old : {"fit/kernel", "fit/target", "fit/poly", "session/r2"}) s.remove(QLatin1String(old));
  s.setValue(QStringLiteral("session/snapshot"), doc_->snapshotPath());
  s.setValue(QStringLiteral("session/tracks"), doc_->tracksPath());
  s.setValue(QStringLiteral("session/comparison"), doc_->comparisonPath());
}

bool MainWindow::restoreSession() {
  QSettings s;
  const QString snapshot = s.value(QStringLiteral("session/snapshot")).toString();
  if (snapshot.isEmpty() || !QFileInfo::exists(snapshot)) return false;
  // Fitted with the specification restoreSettings restored: the same model as before.
  if (!openSnapshotFile(snapshot, false)) return false;
  const QString tracks = s.value(QStringLiteral("session/tracks")).toString();
  if (!tracks.isEmpty() && QFileInfo::exists(tracks)) openTracksFile(tracks);
  const QString comparison = s.value(QStringLiteral("session/comparison")).toString();
  if (!comparison.isEmpty() && QFileInfo::exists(comparison)) openComparisonFile(comparison);
  return true;
}

}  // namespace fieldcal::ui
