// MainWindow's actions, menus and toolbar: File (open, recent, the bundled sample sites,
// exports, quit), View (one toggle per layer of the 3D view, the camera, the docks) and
// Help; the toolbar repeats the frequent ones.
#include "main_window.h"

#include <QAction>
#include <QCoreApplication>
#include <QDesktopServices>
#include <QInputDialog>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QToolBar>
#include <QUrl>

#include <iterator>

#include "distortion_view.h"
#include "document.h"
#include "fieldcal/version.h"
#include "layer_keys.h"
#include "recent_files.h"
#include "sample_data.h"

namespace fieldcal::ui {

namespace {

const char* const kLayerNames[] = {"Measured lattice", "True lattice", "Error vectors", "Tracks",
                                   "Comparison", "Axes and grid", "Transmitter",
                                   "Orientation errors", "Trust map"};
static_assert(std::size(kLayerNames) == DistortionView::LayerCount, "a name for every layer");
static_assert(std::size(kLayerKeys) == DistortionView::LayerCount, "a key for every layer");
static_assert(std::size(kLayerDefaultVisible) == DistortionView::LayerCount, "a default for every layer");

}  // namespace

void MainWindow::createActions() {
  createFileActions();
  createSampleMenu();
  createExportActions();
  quitAct_ = new QAction(QIcon::fromTheme(QStringLiteral("application-exit")), tr("&Quit"), this);
  quitAct_->setShortcut(QKeySequence::Quit);
  quitAct_->setMenuRole(QAction::QuitRole);
  connect(quitAct_, &QAction::triggered, this, &QWidget::close);
  createViewActions();
  userGuideAct_ = new QAction(QIcon::fromTheme(QStringLiteral("help-contents")), tr("&User Guide"), this);
  userGuideAct_->setShortcut(QKeySequence::HelpContents);
  userGuideAct_->setStatusTip(tr("Open the user guide (docs/USER_GUIDE.md) in the system's viewer"));
  connect(userGuideAct_, &QAction::triggered, this, [this] {
    const QString guide = findUserGuide(QCoreApplication::applicationDirPath());
    if (guide.isEmpty() || !QDesktopServices::openUrl(QUrl::fromLocalFile(guide)))
      QMessageBox::information(this, tr("User Guide"),
                               guide.isEmpty()
                                   ? tr("The user guide is not installed here. It is docs/USER_GUIDE.md in "
                                        "fieldcal's sources, and share/doc/fieldcal/USER_GUIDE.md of an "
                                        "installation.")
                                   : tr("No application is set up to open %1.").arg(guide));
  });
  aboutAct_ = new QAction(tr("&About fieldcal"), this);
  aboutAct_->setMenuRole(QAction::AboutRole);
  connect(aboutAct_, &QAction::triggered, this, [this] {
    QMessageBox::about(this, tr("About fieldcal"),
                       tr("<b>fieldcal %1</b><p>Corrects the distortion of electromagnetic position "
                          "trackers with Hardy's multiquadric interpolation (Zachmann, "
                          "<i>Distortion Correction of Magnetic Fields for Position Tracking</i>).</p>"
                          "<p>Open a snapshot, choose R², export the calibration.</p>")
                           .arg(QString::fromLatin1(kVersion)));
  });
}

void MainWindow::createFileActions() {
  openAct_ = new QAction(QIcon::fromTheme(QStringLiteral("document-open")), tr("&Open Snapshot…"), this);
  openAct_->setShortcut(QKeySequence::Open);
  openAct_->setStatusTip(tr("Open a snapshot CSV (and the tracks.csv beside it, if any), or import a "
                            "VR Juggler CalibrationTable or COVISE calib.asc"));
  connect(openAct_, &QAction::triggered, this, [this] {
    const auto open = [this] {
      const QString path = askOpenPath(tr("Open Snapshot"), true);
      if (!path.isEmpty()) openSnapshotFile(path);
    };
    if (maybeSave(open)) open();
  });
  openTracksAct_ = new QAction(tr("Open &Tracks…"), this);
  openTracksAct_->setShortcut(QKeySequence(tr("Ctrl+T")));
  connect(openTracksAct_, &QAction::triggered, this, [this] {
    const QString path = askOpenPath(tr("Open Tracks"));
    if (!path.isEmpty()) openTracksFile(path);
  });
  openCompareAct_ = new QAction(tr("Open &Comparison Snapshot…"), this);
  openCompareAct_->setShortcut(QKeySequence(tr("Ctrl+Shift+O")));
  connect(openCompareAct_, &QAction::triggered, this, [this] {
    const QString path = askOpenPath(tr("Open Comparison Snapshot"));
    if (!path.isEmpty()) openComparisonFile(path);
  });
  closeCompareAct_ = new QAction(tr("Close Comparison"), this);
  connect(closeCompareAct_, &QAction::triggered, doc_, &Document::closeComparison);
}

// File > Open Sample Site: one action per bundled site, disabled when it is not installed.
void MainWindow::createSampleMenu() {
  sampleMenu_ = new QMenu(tr("Open &Sample Site"), this);
  sampleMenu_->setObjectName(QStringLiteral("sampleMenu"));
  bool measured = false;
  for (const SampleSite& site : sampleSites()) {
    if (site.measured && !measured) sampleMenu_->addSection(tr("Measured"));
    measured = site.measured;
    QAction* a = sampleMenu_->addAction(QStringLiteral("%1 — %2").arg(site.name, site.title));
    a->setObjectName(QStringLiteral("sample_") + site.name);
    const QString dir = findSampleSite(site.name);
    a->setEnabled(!dir.isEmpty());
    a->setStatusTip(dir.isEmpty() ? tr("not installed (looked in %1)").arg(sampleSearchPaths().join(QStringLiteral(", ")))
                                  : dir + QStringLiteral("/snapshot.csv"));
    const QString name = site.name;
    connect(a, &QAction::triggered, this, [this, name] {
      if (maybeSave([this, name] { openSample(name); })) openSample(name);
    });
  }

}

void MainWindow::createExportActions() {
  exportCalAct_ = new QAction(QIcon::fromTheme(QStringLiteral("document-save")), tr("&Export Calibration…"), this);
  exportCalAct_->setShortcut(QKeySequence::Save);
  exportCalAct_->setStatusTip(tr("Write the calibration file the runtime library and fieldcal-cli load"));
  connect(exportCalAct_, &QAction::triggered, this, [this] {
    const QString path = askSavePath(tr("Export Calibration"), QStringLiteral("calibration.json"), tr("Calibration (*.json)"));
    // Interactive: in the background (a refit with leave-one-out is O(N^3)).
    if (path.isEmpty()) return;
    if (interactive_) exportCalibrationInBackground(path);
    else exportCalibration(path);
  });
  exportShotAct_ = new QAction(tr("Export Screens&hot…"), this);
  exportShotAct_->setShortcut(QKeySequence(tr("Ctrl+Shift+S")));
  connectExport(exportShotAct_, tr("Export Screenshot of the 3D View"), QStringLiteral("distortion.png"),
                tr("PNG image (*.png)"), &MainWindow::exportViewScreenshot);
  exportWindowShotAct_ = new QAction(tr("Export &Window Screenshot…"), this);
  connectExport(exportWindowShotAct_, tr("Export Screenshot of the Window"), QStringLiteral("fieldcal.png"),
                tr("PNG image (*.png)"), &MainWindow::exportWindowScreenshot);
  exportTracksAct_ = new QAction(tr("Export Corrected T&racks…"), this);
  connectExport(exportTracksAct_, tr("Export Corrected Tracks"), QStringLiteral("tracks-corrected.csv"),
                tr("CSV (*.csv)"), &MainWindow::exportCorrectedTracks);
  exportVtpAct_ = new QAction(tr("Export Lattice as &VTP…"), this);
  connectExport(exportVtpAct_, tr("Export VTK PolyData"), QStringLiteral("lattice.vtp"), tr("VTK PolyData (*.vtp)"),
                &MainWindow::exportPolyData);
}

// The camera and one checkable toggle per layer (Ctrl+1 ...), in DistortionView::Layer order.
void MainWindow::createViewActions() {
  resetCameraAct_ = new QAction(QIcon::fromTheme(QStringLiteral("zoom-fit-best")), tr("&Reset Camera"), this);
  resetCameraAct_->setShortcut(QKeySequence(tr("R")));
  connect(resetCameraAct_, &QAction::triggered, view_, &DistortionView::resetCamera);
  for (int i = 0; i < DistortionView::LayerCount; ++i) {
    auto* a = new QAction(tr(kLayerNames[i]), this);
    a->setCheckable(true);
    a->setChecked(kLayerDefaultVisible[i]);
    a->setShortcut(QKeySequence(QStringLiteral("Ctrl+%1").arg(i + 1)));
    connect(a, &QAction::toggled, this, [this, i](bool on) {
      view_->setLayerVisible(static_cast<DistortionView::Layer>(i), on);
    });
    layerActions_[static_cast<std::size_t>(i)] = a;
  }
  createCameraActions();
}

// Camera presets and the projection, as ParaView and Slicer offer them.
void MainWindow::createCameraActions() {
  using D = DistortionView::ViewDirection;
  const struct {
    const char* text;
    const char* key;
    D direction;
  } presets[] = {{"Look Down -X (from +X)", "Shift+X", D::PlusX},  {"Look Down +X (from -X)", "Ctrl+Shift+X", D::MinusX},
                 {"Look Down -Y (from +Y)", "Shift+Y", D::PlusY},  {"Look Down +Y (from -Y)", "Ctrl+Shift+Y", D::MinusY},
                 {"Look Down -Z (from +Z)", "Shift+Z", D::PlusZ},  {"Look Down +Z (from -Z)", "Ctrl+Shift+Z", D::MinusZ},
                 {"&Isometric", "Shift+I", D::Isometric}};
  for (const auto& p : presets) {
    auto* a = new QAction(tr(p.text), this);
    a->setShortcut(QKeySequence(QString::fromLatin1(p.key)));
    connect(a, &QAction::triggered, view_, [this, d = p.direction] { view_->viewFrom(d); });
    cameraActions_.push_back(a);
  }
  errorRangeAct_ = new QAction(tr("Error Colour &Range…"), this);
  errorRangeAct_->setStatusTip(tr("Fix the top of the error colour map, to compare sites on one scale"));
  connect(errorRangeAct_, &QAction::triggered, this, [this] {
    bool ok = false;
    const double current = view_->errorColourMax().value_or(0.0);
    const double max = QInputDialog::getDouble(
        this, tr("Error Colour Range"),
        tr("Top of the error colour map (%1; 0: the snapshot's largest error):").arg(doc_->unitName()), current, 0.0,
        1e9, 3, &ok);
    if (ok) view_->setErrorColourMax(max > 0 ? std::optional<double>(max) : std::nullopt);
  });
  parallelAct_ = new QAction(tr("&Parallel Projection"), this);
  parallelAct_->setCheckable(true);
  parallelAct_->setShortcut(QKeySequence(tr("P")));
  connect(parallelAct_, &QAction::toggled, view_, &DistortionView::setParallelProjection);
}

void MainWindow::createMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(openAct_);
  file->addAction(openTracksAct_);
  file->addAction(openCompareAct_);
  file->addAction(closeCompareAct_);
  recentMenu_ = file->addMenu(tr("Open &Recent"));
  file->addMenu(sampleMenu_);
  file->addSeparator();
  file->addAction(exportCalAct_);
  file->addAction(exportShotAct_);
  file->addAction(exportWindowShotAct_);
  file->addAction(exportTracksAct_);
  file->addAction(exportVtpAct_);
  file->addSeparator();
  file->addAction(quitAct_);

  viewMenu_ = menuBar()->addMenu(tr("&View"));
  for (QAction* a : layerActions_) viewMenu_->addAction(a);
  viewMenu_->addSeparator();
  viewMenu_->addAction(resetCameraAct_);
  QMenu* camera = viewMenu_->addMenu(tr("&Camera"));
  for (QAction* a : cameraActions_) camera->addAction(a);
  camera->addSeparator();
  camera->addAction(parallelAct_);
  viewMenu_->addAction(errorRangeAct_);

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(userGuideAct_);
  help->addAction(aboutAct_);

  QToolBar* tb = addToolBar(tr("Main"));
  tb->setObjectName(QStringLiteral("mainToolBar"));
  tb->setToolButtonStyle(Qt::ToolButtonTextOnly);
  tb->addAction(openAct_);
  tb->addAction(openTracksAct_);
  tb->addAction(openCompareAct_);
  tb->addAction(exportCalAct_);
  tb->addAction(exportShotAct_);
  tb->addSeparator();
  tb->addAction(resetCameraAct_);
  tb->addAction(layerActions_[DistortionView::TrueLattice]);
  tb->addAction(layerActions_[DistortionView::ErrorVectors]);
  tb->addAction(layerActions_[DistortionView::Tracks]);
  rebuildRecentMenu();
}

}  // namespace fieldcal::ui
