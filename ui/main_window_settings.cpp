// MainWindow's persistence: QSettings for the layout, layer toggles, the model
// specification and recent files, and the crash-safe session (open files, saved shortly
// after every change by the debounce timer set up in the constructor).
#include "main_window.h"

#include <QAction>
#include <QFileInfo>
#include <QSettings>
#include <QTimer>

#include <cstdio>
#include <optional>
#include <string_view>

#include "distortion_view.h"
#include "document.h"
#include "fieldcal/model/model_spec.h"
#include "layer_keys.h"

namespace fieldcal::ui {

namespace {
// The model specification as the calibration file records it (core modelSpecToJson):
// every part with its origin, R^2 and smoothing included.
const QString kSpecKey = QStringLiteral("fit/spec");
// The specification with the choices not exported when the session was last saved by the
// timer (absent when there were none or the window was closed).
const QString kUnsavedSpecKey = QStringLiteral("session/unsavedSpec");

// A stored specification; nullopt (with a message on stderr) when it does not parse.
std::optional<ModelSpec> storedSpec(const QSettings& s, const QString& key) {
  const QByteArray stored = s.value(key).toString().toUtf8();
  if (stored.isEmpty()) return std::nullopt;
  try {
    return parseModelSpec(std::string_view(stored.constData(), static_cast<std::size_t>(stored.size())),
                          s.fileName().toStdString());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fieldcal: ignoring the stored model specification: %s\n", e.what());
  }
  return std::nullopt;
}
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
  doc_->setSpec(storedSpec(s, kSpecKey).value_or(recommendedSpec()), false);
  rebuildRecentMenu();
}

void MainWindow::saveSettings(SaveKind kind) {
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
  // and what was left to the choice is chosen again. Only what was committed (opened or
  // exported): choices that were not exported are discarded by closing without saving, so
  // they must not come back with the next session.
  s.setValue(kSpecKey, QString::fromStdString(modelSpecToJson(doc_->committedSpec())));
  // The crash-safe save (the session timer) also keeps the choices not yet exported, which
  // restoreSession brings back as unsaved after a crash or kill; closing the window (after
  // maybeSave: exported, or discarded) removes them.
  if (kind == SaveKind::Autosave && doc_->isModified())
    s.setValue(kUnsavedSpecKey, QString::fromStdString(modelSpecToJson(doc_->spec())));
  else
    s.remove(kUnsavedSpecKey);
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
  // Read before opening anything: opening saves the session again.
  const std::optional<ModelSpec> unsaved = storedSpec(s, kUnsavedSpecKey);
  // Fitted with the specification restoreSettings restored: the same model as before.
  if (!openSnapshotFile(snapshot, false)) return false;
  const QString tracks = s.value(QStringLiteral("session/tracks")).toString();
  if (!tracks.isEmpty() && QFileInfo::exists(tracks)) openTracksFile(tracks);
  const QString comparison = s.value(QStringLiteral("session/comparison")).toString();
  if (!comparison.isEmpty() && QFileInfo::exists(comparison)) openComparisonFile(comparison);
  // Choices not exported when the last session ended without closing (a crash, a kill):
  // back, and still unsaved.
  if (unsaved) doc_->setSpec(*unsaved, true);
  return true;
}

}  // namespace fieldcal::ui
