// The main window itself (main_window.h): its docks, the document's signals, the title,
// status bar and actions' states, the prompt before unsaved choices are lost.
#include "main_window.h"

#include "busy_indicator.h"

#include <QAction>
#include <QCloseEvent>
#include <QDockWidget>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QScrollArea>
#include <QStatusBar>

#include <algorithm>
#include <cstdio>

#include "control_panel.h"
#include "distortion_view.h"
#include "document.h"
#include "fieldcal/base/units.h"
#include "layer_keys.h"
#include "node_table.h"
#include "plot_panel.h"

// Resources of a static library must be registered explicitly (outside any namespace).
static void initFieldcalResources() { Q_INIT_RESOURCE(fieldcal); }

namespace fieldcal::ui {

namespace {

// The fit summary in the status bar has a fixed size, changed only when its text no longer
// fits or leaves much room: a label that may resize asks its parents for a new layout at
// every new text, and the main window answers every new layout by repainting its dock
// separators, which composes the whole window once more (through GL, for the 3D view)
// after every fit of the slider.
void setStatusText(QLabel* label, const QString& text) {
  if (label->text() == text) return;
  label->setText(text);
  const QSize hint = label->sizeHint();
  const int slack = label->fontMetrics().averageCharWidth() * 6;
  const int w = label->minimumWidth();
  if (hint.width() > w || hint.width() < w - 2 * slack || hint.height() != label->minimumHeight())
    label->setFixedSize(hint.width() + slack, hint.height());
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  initFieldcalResources();
  setObjectName(QStringLiteral("fieldcalMainWindow"));
  setWindowIcon(QIcon(QStringLiteral(":/fieldcal/icons/fieldcal.svg")));
  setAcceptDrops(true);
  doc_ = new Document(this);

  view_ = new DistortionView(this);
  view_->setObjectName(QStringLiteral("distortionView"));
  view_->setDocument(doc_);
  view_->setMinimumSize(320, 240);
  setCentralWidget(view_);
  QDockWidget* panelDock = createPanelDock();
  QDockWidget* plotDock = createPlotDock();
  QDockWidget* nodeDock = createNodeDock(plotDock);
  plotDock_ = plotDock;
  nodeDock_ = nodeDock;
  // The calibration dock runs the full height so the deviation table has room.
  setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);

  busy_ = new BusyIndicator(doc_, this);
  busy_->setObjectName(QStringLiteral("busyIndicator"));
  statusBar()->addPermanentWidget(busy_);
  fitLabel_ = new QLabel(this);
  fitLabel_->setObjectName(QStringLiteral("fitSummary"));
  fitLabel_->setAlignment(Qt::AlignRight | Qt::AlignVCenter);  // its spare width on the left
  statusBar()->addPermanentWidget(fitLabel_);

  createActions();
  createMenus();
  viewMenu_->addSeparator();
  viewMenu_->addAction(panelDock->toggleViewAction());
  viewMenu_->addAction(plotDock->toggleViewAction());
  viewMenu_->addAction(nodeDock->toggleViewAction());

  connectDocument();
  setUpSessionSaving();
  resize(1280, 860);
  updateTitle();
  updateActions();
  updateStatus();
}

QDockWidget* MainWindow::createPanelDock() {
  panel_ = new ControlPanel(doc_, this);
  panel_->setObjectName(QStringLiteral("controlPanel"));
  auto* panelScroll = new QScrollArea(this);
  panelScroll->setWidget(panel_);
  panelScroll->setWidgetResizable(true);
  panelScroll->setFrameShape(QFrame::NoFrame);
  auto* panelDock = new QDockWidget(tr("Calibration"), this);
  panelDock->setObjectName(QStringLiteral("calibrationDock"));
  panelDock->setWidget(panelScroll);
  panelDock->setMinimumWidth(470);  // the model table's seven columns
  addDockWidget(Qt::RightDockWidgetArea, panelDock);
  return panelDock;
}

QDockWidget* MainWindow::createPlotDock() {
  plots_ = new PlotPanel(doc_, this);
  plots_->setObjectName(QStringLiteral("plotPanel"));
  auto* plotDock = new QDockWidget(tr("Plots"), this);
  plotDock->setObjectName(QStringLiteral("plotDock"));
  plotDock->setWidget(plots_);
  plots_->setMinimumHeight(230);
  addDockWidget(Qt::BottomDockWidgetArea, plotDock);
  return plotDock;
}

// The node table shares the bottom area with the plots, as a second tab.
QDockWidget* MainWindow::createNodeDock(QDockWidget* plotDock) {
  nodes_ = new NodeTable(doc_, this);
  nodes_->setObjectName(QStringLiteral("nodeTablePanel"));
  auto* dock = new QDockWidget(tr("Nodes"), this);
  dock->setObjectName(QStringLiteral("nodeDock"));
  dock->setWidget(nodes_);
  addDockWidget(Qt::BottomDockWidgetArea, dock);
  tabifyDockWidget(plotDock, dock);
  plotDock->raise();
  return dock;
}

void MainWindow::connectDocument() {
  connect(doc_, &Document::snapshotChanged, this, [this] { updateTitle(); updateActions(); updateStatus(); showFitNotes(); });
  connect(doc_, &Document::tracksChanged, this, &MainWindow::updateActions);
  connect(doc_, &Document::comparisonChanged, this, &MainWindow::updateActions);
  connect(doc_, &Document::comparisonChanged, this, &MainWindow::updateTitle);
  connect(doc_, &Document::modifiedChanged, this, &MainWindow::updateTitle);
  connect(doc_, &Document::exportFinished, this, &MainWindow::onExportFinished);
  connect(doc_, &Document::fitFinished, this, &MainWindow::updateStatus);
  connect(doc_, &Document::fitFinished, this, &MainWindow::showFitNotes);
  connect(doc_, &Document::specChanged, this, &MainWindow::updateStatus);
  connect(doc_, &Document::fitFinished, this, &MainWindow::updateActions);
  // The trust map's checkbox in the control panel and the View menu's toggle are one switch.
  connect(doc_, &Document::trustMapSettingsChanged, this, [this] {
    layerActions_[DistortionView::TrustMap]->setChecked(doc_->trustMapEnabled());
  });
  connect(view_, &DistortionView::nodePicked, panel_, &ControlPanel::showNode);
  connect(view_, &DistortionView::nodePicked, this, &MainWindow::showPickedNode);
  // A row chosen in the node table picks the node in 3D; a node picked in 3D selects its row.
  connect(nodes_, &NodeTable::nodeChosen, this, [this](int index) { pickNode(index); });
  connect(view_, &DistortionView::nodePicked, nodes_, &NodeTable::selectNode);
}

void MainWindow::showPickedNode(int index) {
  const Snapshot* s = doc_->snapshot();
  if (!s) return;
  const SnapshotNode& n = s->nodes[static_cast<std::size_t>(index)];
  const QString u = doc_->unitName();
  auto v = [](const Eigen::Vector3d& p) {
    return QStringLiteral("(%1, %2, %3)").arg(p.x(), 0, 'f', 2).arg(p.y(), 0, 'f', 2).arg(p.z(), 0, 'f', 2);
  };
  statusBar()->showMessage(tr("Node %1: true %2, measured %3, error %4 %5")
                               .arg(index).arg(v(n.truePos), v(n.measPos))
                               .arg((n.truePos - n.measPos).norm(), 0, 'f', 2).arg(u));
}

// Crash-safe session: the open files and the fit options are written to the settings
// shortly after every change, not only on a clean exit, so a killed or crashed window
// comes back as it was (restoreSession).
void MainWindow::setUpSessionSaving() {
  sessionTimer_ = new QTimer(this);
  sessionTimer_->setSingleShot(true);
  sessionTimer_->setInterval(300);
  connect(sessionTimer_, &QTimer::timeout, this, [this] { saveSettings(SaveKind::Autosave); });
  auto scheduleSave = [this] { sessionTimer_->start(); };
  connect(doc_, &Document::snapshotChanged, this, scheduleSave);
  connect(doc_, &Document::tracksChanged, this, scheduleSave);
  connect(doc_, &Document::comparisonChanged, this, scheduleSave);
  connect(doc_, &Document::specChanged, this, scheduleSave);
}

MainWindow::~MainWindow() = default;

void MainWindow::report(const QString& title, const QString& message) {
  lastError_ = message;
  statusBar()->showMessage(message, 10000);
  if (interactive_) {
    QMessageBox::critical(this, title, message);
  } else {
    std::fprintf(stderr, "fieldcal: %s\n", message.toLocal8Bit().constData());
  }
}

void MainWindow::info(const QString& message) { statusBar()->showMessage(message, 6000); }

bool MainWindow::pickNode(int index) {
  const Snapshot* snap = doc_->snapshot();
  if (!snap || index < 0 || static_cast<std::size_t>(index) >= snap->nodes.size()) return false;
  view_->setPickedNode(index);
  emit view_->nodePicked(index);
  return true;
}

bool MainWindow::setLayerByName(const QString& name, bool visible) {
  for (int i = 0; i < DistortionView::LayerCount; ++i) {
    if (name == QLatin1String(kLayerKeys[i])) {
      layerActions_[static_cast<std::size_t>(i)]->setChecked(visible);
      return true;
    }
  }
  return false;
}

bool MainWindow::showBottomTab(const QString& name) {
  QDockWidget* dock = name == QLatin1String("plots") ? plotDock_ : name == QLatin1String("nodes") ? nodeDock_ : nullptr;
  if (!dock) return false;
  dock->show();
  dock->raise();
  return true;
}

void MainWindow::updateTitle() {
  QString name = doc_->hasSnapshot() ? displayName(doc_->snapshotPath()) : tr("no snapshot");
  if (doc_->comparison()) name += tr(" vs %1").arg(displayName(doc_->comparisonPath()));
  setWindowTitle(QStringLiteral("%1[*] — fieldcal").arg(name));
  setWindowModified(doc_->isModified());
}

void MainWindow::updateActions() {
  const bool has = doc_->hasSnapshot();
  const auto state = doc_->fitState();
  const bool fitted = state && state->ok();
  openTracksAct_->setEnabled(has);
  openCompareAct_->setEnabled(has);
  closeCompareAct_->setEnabled(doc_->comparison() != nullptr);
  exportCalAct_->setEnabled(fitted);
  exportTracksAct_->setEnabled(fitted && doc_->tracks());
  exportVtpAct_->setEnabled(has);
  exportShotAct_->setEnabled(has);
}

void MainWindow::updateStatus() {
  const auto state = doc_->fitState();
  if (!doc_->hasSnapshot()) {
    setStatusText(fitLabel_, tr("Open a snapshot (Ctrl+O) or drop a CSV file here"));
    return;
  }
  const QString u = doc_->unitName();
  const ModelSpec s = doc_->resolvedSpec();
  QString model = QString::fromStdString(modelName(s));
  if (s.form.value == ModelForm::Interpolant) {
    if (s.kernel.value.usesR2()) model += tr(", R² = %1 %2").arg(QString::number(s.r2.value, 'g', 4), u + QStringLiteral("²"));
    if (s.smoothing.value > 0) model += tr(", λ = %1").arg(QString::number(s.smoothing.value, 'g', 3));
  }
  QString text = tr("%1 nodes · %2 · %3").arg(doc_->snapshot()->nodes.size())
                     .arg(model, QString::fromLatin1(r2MethodName(s.method)));
  if (state && state->ok() && state->evaluation)
    text += tr(" · tracks max %1 → %2 %3").arg(state->evaluation->before.max, 0, 'f', 2)
                .arg(state->evaluation->after.max, 0, 'f', 2).arg(u);
  if (state && !state->ok()) text += tr(" · fit failed");
  setStatusText(fitLabel_, text);
}

void MainWindow::showFitNotes() {
  const auto state = doc_->fitState();
  // The fit's notes for the user (core RecommendedFit::notes: do no harm, the planar
  // tail, the tracks), as one message that stays until the next fit or another message.
  QString notes;
  if (state && state->recommended) {
    QStringList lines;
    for (const std::string& n : state->recommended->notes) lines << QString::fromStdString(n);
    notes = lines.join(QStringLiteral(" · "));
  } else if (state && !state->ok()) {
    notes = tr("Fit failed: %1").arg(state->error);
  }
  notes_ = notes;
  statusBar()->setToolTip(notes);
  // Elided to the room beside the fit summary (the whole text is the tooltip): the
  // status bar clips a long message under its permanent widget otherwise.
  const int room = statusBar()->width() - fitLabel_->sizeHint().width() - 40;
  const QString shown = notes.isEmpty() ? QString() : statusBar()->fontMetrics().elidedText(notes, Qt::ElideRight, std::max(room, 200));
  if (!shown.isEmpty()) statusBar()->showMessage(shown);
  else if (!shownNotes_.isEmpty() && statusBar()->currentMessage() == shownNotes_) statusBar()->clearMessage();
  shownNotes_ = shown;
}

bool MainWindow::maybeSave(std::function<void()> then) {
  if (!doc_->isModified() || !interactive_) return true;
  const auto answer = QMessageBox::warning(
      this, tr("Unsaved calibration"),
      tr("The calibration choices (model, R², kernel, target, tail, smoothing) have not been exported.\n"
         "Export the calibration before continuing?"),
      QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Discard) return true;
  const QString path = askSavePath(tr("Export Calibration"), QStringLiteral("calibration.json"), tr("Calibration (*.json)"));
  if (path.isEmpty()) return false;
  if (!then) return exportCalibration(path);
  // In the background: the window stays responsive; `then` continues once it is written.
  exportCalibrationInBackground(path, std::move(then));
  return false;
}

void MainWindow::closeEvent(QCloseEvent* event) {
  // Closing while an export runs: close once it is written (Cancel on the status bar
  // stops that too).
  if (doc_->exportRunning()) {
    afterExport_ = [this] { close(); };
    event->ignore();
    return;
  }
  if (!maybeSave([this] { close(); })) {
    event->ignore();
    return;
  }
  saveSettings(SaveKind::Closing);
  event->accept();
}


}  // namespace fieldcal::ui