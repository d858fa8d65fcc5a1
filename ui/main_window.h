// The main window: the 3D distortion view in the centre, the control panel docked on
// the right, the plots docked below; menus, toolbar, status bar, recent files, drag and
// drop, persistent layout and choices (QSettings), and a prompt before unsaved
// calibration choices are lost. In non-interactive mode (tests, --screenshot) it never
// opens a dialog: errors go to stderr and lastError().
#pragma once

#include <QMainWindow>
#include <QTimer>
#include <QStringList>

#include <array>
#include <functional>

#include "distortion_view.h"

class QAction;
class QDockWidget;
class QLabel;
class QMenu;

namespace fieldcal::ui {

class BusyIndicator;
class ControlPanel;
class Document;
class NodeTable;
class PlotPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  Document* document() const { return doc_; }
  DistortionView* view() const { return view_; }
  ControlPanel* controlPanel() const { return panel_; }
  PlotPanel* plotPanel() const { return plots_; }
  NodeTable* nodeTable() const { return nodes_; }

  void setInteractive(bool interactive) { interactive_ = interactive; }
  bool interactive() const { return interactive_; }
  // Off in --screenshot mode and tests so runs do not change the user's settings.
  void setPersistSettings(bool persist) { persist_ = persist; }
  void restoreSettings();
  // Reopens the files and R^2 of the last session (saved shortly after every change, so
  // this works after a crash or kill too). False when there is no session to restore.
  bool restoreSession();

  // Each returns false and reports (dialog or stderr) when the file cannot be used; the
  // session is then unchanged. `siblingTracks` also opens a tracks.csv found beside it.
  bool openSnapshotFile(const QString& path, bool siblingTracks = true);
  bool openTracksFile(const QString& path);
  bool openComparisonFile(const QString& path);
  // A bundled sample site by name (sampleSites(): ac, dc, ac-repeat, fob-desk-left,
  // anser-duplo-standard, fob-freezer-right); the simulated ones open with their tracks.
  bool openSample(const QString& site = QStringLiteral("ac"));
  QMenu* sampleMenu() const { return sampleMenu_; }
  QString lastError() const { return lastError_; }
  // The shown fit's notes (core RecommendedFit::notes, joined), as the status bar shows
  // them: do no harm, the planar tail, the tracks; a failed fit's error.
  QString fitNotes() const { return notes_; }

  // Synchronous (scripts, --export-calibration, non-interactive runs).
  bool exportCalibration(const QString& path);
  // In the background with the status bar's progress and Cancel (File > Export
  // Calibration when interactive, the close's Save); `then` runs once it is written.
  // False when an export already runs or there is nothing to export (reported).
  bool exportCalibrationInBackground(const QString& path, std::function<void()> then = {});
  BusyIndicator* busyIndicator() const { return busy_; }
  bool exportViewScreenshot(const QString& path);
  bool exportWindowScreenshot(const QString& path);
  bool exportCorrectedTracks(const QString& path);
  bool exportPolyData(const QString& path);

  // Picks node `index` as a click would (highlight, panel, status bar); false if out of range.
  bool pickNode(int index);
  // Sets layer visibility by the names used in settings and on the command line
  // (measured, true, vectors, tracks, comparison, axes, transmitter, orientation, trust;
  // kLayerKeys); false if unknown.
  bool setLayerByName(const QString& name, bool visible);
  // Raises the tab below the 3D view: "plots" or "nodes"; false if unknown.
  bool showBottomTab(const QString& name);

  QStringList recentFiles() const { return recent_; }
  QAction* layerAction(int layer) const { return layerActions_[static_cast<std::size_t>(layer)]; }

  // Whether it is fine to discard the current calibration choices (prompts when
  // interactive and modified: Save / Discard / Cancel). With `then`, Save exports in the
  // background and returns false; `then` runs once the file is written.
  bool maybeSave(std::function<void()> then = {});

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  QDockWidget* createPanelDock();
  QDockWidget* createPlotDock();
  QDockWidget* createNodeDock(QDockWidget* plotDock);
  void connectDocument();
  // "site/snapshot.csv", for the title and the status bar (main_window_open.cpp).
  static QString displayName(const QString& path);
  void setUpSessionSaving();
  void showPickedNode(int index);  // in the status bar
  void onExportFinished(bool ok, const QString& path, const QString& error);
  // Every synchronous export (main_window_export.cpp): `write` it, then report its error
  // under `failureTitle` or say `written` in the status bar.
  bool runExport(const QString& failureTitle, const QString& written, const std::function<bool(QString*)>& write);
  // An export action: the save dialog (title, suggested name, filter), then `exportTo`.
  void connectExport(QAction* action, const QString& title, const QString& suggestedName, const QString& filter,
                     bool (MainWindow::*exportTo)(const QString&));
  // Actions, menus and toolbar (main_window_menus.cpp).
  void createActions();
  void createFileActions();
  void createSampleMenu();
  void createExportActions();
  void createViewActions();
  void createCameraActions();
  void createMenus();
  void updateTitle();
  void updateStatus();
  void showFitNotes();
  void updateActions();
  void addRecent(const QString& path);
  void rebuildRecentMenu();
  // Autosave: the crash-safe save of the session timer, which also keeps the choices not
  // yet exported; Closing: after maybeSave (exported or discarded), which drops them.
  enum class SaveKind { Autosave, Closing };
  void saveSettings(SaveKind kind);
  void report(const QString& title, const QString& message);
  void info(const QString& message);
  QString askSavePath(const QString& title, const QString& suggestedName, const QString& filter);
  // peerTables: the filter also offers the formats File > Open Snapshot imports.
  QString askOpenPath(const QString& title, bool peerTables = false);
  QString startDirectory() const;

  Document* doc_;
  DistortionView* view_;
  ControlPanel* panel_;
  PlotPanel* plots_;
  NodeTable* nodes_ = nullptr;
  QDockWidget* plotDock_ = nullptr;
  QDockWidget* nodeDock_ = nullptr;
  QLabel* fitLabel_;
  BusyIndicator* busy_ = nullptr;
  std::function<void()> afterExport_;  // what a background export continues with
  QMenu* recentMenu_ = nullptr;
  QMenu* viewMenu_ = nullptr;
  QMenu* sampleMenu_ = nullptr;  // File > Open Sample Site, one action per bundled site
  QString notes_;       // fitNotes()
  QString shownNotes_;  // the fit's notes last shown as the status bar's message (elided)
  QAction *openAct_, *openTracksAct_, *openCompareAct_, *closeCompareAct_;
  QAction *exportCalAct_, *exportShotAct_, *exportWindowShotAct_, *exportTracksAct_, *exportVtpAct_;
  QAction *quitAct_, *resetCameraAct_, *aboutAct_, *userGuideAct_ = nullptr;
  QList<QAction*> cameraActions_;  // the view presets (View > Camera)
  QAction* parallelAct_ = nullptr;
  QAction* errorRangeAct_ = nullptr;
  std::array<QAction*, DistortionView::LayerCount> layerActions_{};
  QStringList recent_;
  QString lastError_;
  QString lastDir_;
  bool interactive_ = true;
  bool persist_ = true;
  QTimer* sessionTimer_ = nullptr;  // debounces saving the session while the slider moves
};

}  // namespace fieldcal::ui
