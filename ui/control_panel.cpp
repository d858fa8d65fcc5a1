#include "control_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "document.h"
#include "panel_text.h"
#include "fieldcal/quality/evaluate.h"

namespace fieldcal::ui {

namespace {
using panel_text::num;
QString fixed(double v, int decimals = 2) { return QString::number(v, 'f', decimals); }
}  // namespace

ControlPanel::ControlPanel(Document* document, QWidget* parent) : QWidget(parent), doc_(document) {
  auto* layout = new QVBoxLayout(this);

  // --- R^2 and the fit's options
  auto* fitBox = new QGroupBox(tr("Shape parameter R²"), this);
  auto* grid = new QGridLayout(fitBox);
  slider_ = new QSlider(Qt::Horizontal, fitBox);
  slider_->setObjectName(QStringLiteral("r2Slider"));
  slider_->setRange(0, kSliderSteps);
  slider_->setPageStep(kSliderSteps / 20);
  slider_->setToolTip(tr("R² on a logarithmic scale; drag to refit and watch the tracks"));
  spin_ = new QDoubleSpinBox(fitBox);
  spin_->setObjectName(QStringLiteral("r2SpinBox"));
  spin_->setDecimals(4);
  spin_->setRange(0.0, 1e12);
  spin_->setKeyboardTracking(false);
  spin_->setToolTip(tr("R² in the file's units squared"));
  unitLabel_ = new QLabel(fitBox);
  ratio_ = new QLabel(fitBox);
  ratio_->setObjectName(QStringLiteral("r2RatioLabel"));
  ratio_->setToolTip(tr("R relative to the mean nearest-neighbour node spacing h"));
  grid->addWidget(slider_, 0, 0, 1, 3);
  grid->addWidget(spin_, 1, 0);
  grid->addWidget(unitLabel_, 1, 1);
  grid->addWidget(ratio_, 1, 2);
  grid->setColumnStretch(2, 1);

  auto* form = new QFormLayout;
  form_ = new QComboBox(fitBox);
  form_->setObjectName(QStringLiteral("modelForm"));
  // Item data: -1 chooses the form (auto), else the ModelForm.
  form_->addItem(tr("auto"), -1);
  form_->addItem(tr("interpolant"), int(ModelForm::Interpolant));
  form_->addItem(tr("no correction"), int(ModelForm::None));
  form_->addItem(tr("rigid transform"), int(ModelForm::Rigid));
  form_->addItem(tr("affine transform"), int(ModelForm::Affine));
  form_->setToolTip(tr("auto: cross-validation compares the interpolants with the simpler models and keeps "
                       "one of these only when no interpolant predicts held-out nodes better (do no harm; "
                       "fieldcal-cli fit --model)"));
  kernel_ = new QComboBox(fitBox);
  kernel_->setObjectName(QStringLiteral("kernel"));
  kernel_->addItem(tr("Hardy multiquadric (hmq)"), QStringLiteral("hmq"));
  kernel_->addItem(tr("reciprocal multiquadric (rmq)"), QStringLiteral("rmq"));
  kernel_->addItem(tr("polyharmonic r (no R²)"), QStringLiteral("r"));
  kernel_->addItem(tr("polyharmonic r³ (no R²)"), QStringLiteral("r3"));
  target_ = new QComboBox(fitBox);
  target_->setObjectName(QStringLiteral("target"));
  target_->addItem(tr("displacement Q − P"), QStringLiteral("displacement"));
  target_->addItem(tr("position Q (paper)"), QStringLiteral("position"));
  poly_ = new QComboBox(fitBox);
  poly_->setObjectName(QStringLiteral("tail"));
  poly_->addItem(tr("none (paper)"), QStringLiteral("none"));
  poly_->addItem(tr("constant"), QStringLiteral("constant"));
  poly_->addItem(tr("linear"), QStringLiteral("linear"));
  poly_->addItem(tr("linear in plane"), QStringLiteral("plane"));
  poly_->setItemData(3, tr("For nodes in one plane (a board, a desk): the linear terms in the plane only, so the "
                           "correction does not change along its normal (fit --poly plane)"), Qt::ToolTipRole);
  smoothing_ = new QDoubleSpinBox(fitBox);
  smoothing_->setObjectName(QStringLiteral("smoothing"));
  smoothing_->setDecimals(6);
  // λ has the kernel's units: the automatic choice gives up to 30 h^3 for r^3, which is
  // 3·10^6 cm^3 at 48 cm spacing and 3·10^9 in mm; a lower limit would silently clamp it.
  smoothing_->setRange(0.0, 1e15);
  smoothing_->setKeyboardTracking(false);
  smoothing_->setToolTip(tr("λ ≥ 0: solves (A + sλI), s the kernel's definiteness sign, trading exactness at the "
                            "nodes for a smoother correction; 0 interpolates exactly. In the kernel's units "
                            "(about h³ for r³, h for r)"));
  formLabel_ = new QLabel(fitBox);
  kernelLabel_ = new QLabel(fitBox);
  targetLabel_ = new QLabel(fitBox);
  polyLabel_ = new QLabel(fitBox);
  smoothingLabel_ = new QLabel(fitBox);
  form->addRow(formLabel_, form_);
  form->addRow(kernelLabel_, kernel_);
  form->addRow(targetLabel_, target_);
  form->addRow(polyLabel_, poly_);
  form->addRow(smoothingLabel_, smoothing_);
  grid->addLayout(form, 2, 0, 1, 3);

  auto* buttons = new QGridLayout;
  franke_ = new QPushButton(tr("Franke"), fitBox);
  franke_->setToolTip(tr("R² by Franke's rule R = 1.25 D / √N, the rest of the model kept (fit --r2 franke)"));
  loocv_ = new QPushButton(tr("LOOCV"), fitBox);
  loocv_->setToolTip(tr("R² minimising the leave-one-out error (Rippa), the rest of the model kept (fit --r2 loocv)"));
  tracks_ = new QPushButton(tr("Tracks"), fitBox);
  tracks_->setToolTip(tr("R² minimising the corrected tracks' deviation from their lines (the paper), the rest "
                         "of the model kept (fit --r2 tracks --tracks)"));
  auto_ = new QPushButton(tr("Auto"), fitBox);
  auto_->setToolTip(tr("R², and every part you have not fixed, chosen by cross-validation (fit --r2 auto)"));
  int col = 0;
  for (QPushButton* b : {franke_, loocv_, tracks_, auto_}) {
    b->setObjectName(QStringLiteral("method_") + b->text().toLower());
    buttons->addWidget(b, 0, col++);
  }
  model_ = new QPushButton(tr("Best model (form, kernel, target, tail, λ and R²)"), fitBox);
  model_->setObjectName(QStringLiteral("method_model"));
  model_->setToolTip(tr("Forget what you fixed and choose the whole model by 10-fold cross-validation: hmq on "
                        "the true points (the paper), hmq, r and r³ on the displacement with a linear tail, each "
                        "with its R² or λ tuned inside the training folds, against no correction, a rigid and an "
                        "affine transform (do no harm) — what fieldcal-cli fit does with no options"));
  buttons->addWidget(model_, 1, 0, 1, 4);
  grid->addLayout(buttons, 3, 0, 1, 3);
  selection_ = new QLabel(fitBox);
  selection_->setObjectName(QStringLiteral("modelDescription"));
  selection_->setWordWrap(true);
  status_ = new QLabel(fitBox);
  status_->setObjectName(QStringLiteral("fitStatus"));
  status_->setWordWrap(true);
  grid->addWidget(selection_, 4, 0, 1, 3);
  grid->addWidget(status_, 5, 0, 1, 3);
  layout->addWidget(fitBox);

  // --- the model selection's candidates (what "Best model" and opening a snapshot chose)
  auto* modelBox = new QGroupBox(tr("Model choice (cross-validation)"), this);
  auto* modelLayout = new QVBoxLayout(modelBox);
  modelLabel_ = new QLabel(modelBox);
  modelLabel_->setObjectName(QStringLiteral("modelLabel"));
  modelLabel_->setWordWrap(true);
  models_ = new QTableWidget(0, kModelColumns, modelBox);
  models_->setObjectName(QStringLiteral("modelTable"));
  models_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  models_->setSelectionMode(QAbstractItemView::NoSelection);
  models_->verticalHeader()->hide();
  models_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  models_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
  models_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  models_->setWordWrap(false);
  models_->setTextElideMode(Qt::ElideMiddle);
  models_->verticalHeader()->setDefaultSectionSize(models_->fontMetrics().height() + 6);
  // Header and seven candidates: all of them for a lattice, the planar ones scroll.
  models_->setMinimumHeight(8 * (models_->fontMetrics().height() + 6) + 4);
  models_->setMaximumHeight(models_->minimumHeight());
  models_->setToolTip(tr("Each candidate is scored by 10-fold cross-validation: every node predicted by a fit that "
                         "never saw it, R² or λ tuned inside the training folds; the rule above picks one, as "
                         "fieldcal-cli fit does"));
  auto* ruleRow = new QHBoxLayout;
  ruleRow->addWidget(new QLabel(tr("Rule"), modelBox));
  rule_ = new QComboBox(modelBox);
  rule_->setObjectName(QStringLiteral("selectionRule"));
  // Item data: the core rule.
  rule_->addItem(tr("best score (minimum, default)"), int(SelectionRule::Minimum));
  rule_->addItem(tr("simplest within 1 SE (1se)"), int(SelectionRule::OneStandardError));
  rule_->setToolTip(tr("How the scores become a choice (fieldcal-cli fit --selection-rule): the smallest held-out "
                       "mean error (default), or the simplest candidate (none < rigid < affine < interpolants by "
                       "degrees of freedom) within one standard error of it"));
  ruleRow->addWidget(rule_, 1);
  modelNote_ = new QLabel(modelBox);
  modelNote_->setObjectName(QStringLiteral("modelNote"));
  modelNote_->setWordWrap(true);
  modelNote_->hide();
  modelLayout->addLayout(ruleRow);
  modelLayout->addWidget(modelLabel_);
  modelLayout->addWidget(models_);
  modelLayout->addWidget(modelNote_);
  layout->addWidget(modelBox);

  // --- trust map: where the correction can be trusted, on a slice
  auto* trustBox = new QGroupBox(tr("Trust map"), this);
  auto* trustGrid = new QGridLayout(trustBox);
  trustCheck_ = new QCheckBox(tr("Show the trust map"), trustBox);
  trustCheck_->setObjectName(QStringLiteral("trustMapCheck"));
  trustCheck_->setToolTip(tr("A slice coloured by the estimated correction error (the nodes' leave-one-out "
                             "errors spread by inverse-distance weighting), with the nodes' hull and folds "
                             "marked: add nodes where it is red or outside the hull"));
  trustAxis_ = new QComboBox(trustBox);
  trustAxis_->setObjectName(QStringLiteral("trustAxis"));
  trustAxis_->addItem(tr("x slice"), 0);
  trustAxis_->addItem(tr("y slice"), 1);
  trustAxis_->addItem(tr("z slice"), 2);
  trustAxis_->setToolTip(tr("The axis the slice is normal to"));
  trustPos_ = new QSlider(Qt::Horizontal, trustBox);
  trustPos_->setObjectName(QStringLiteral("trustPosition"));
  trustPos_->setRange(0, kTrustSliderSteps);
  trustPos_->setPageStep(kTrustSliderSteps / 10);
  trustPos_->setToolTip(tr("Position of the slice in the nodes' box padded by one node spacing"));
  trustInfo_ = new QLabel(trustBox);
  trustInfo_->setObjectName(QStringLiteral("trustMapInfo"));
  trustInfo_->setWordWrap(true);
  trustGrid->addWidget(trustCheck_, 0, 0, 1, 2);
  trustGrid->addWidget(trustAxis_, 1, 0);
  trustGrid->addWidget(trustPos_, 1, 1);
  trustGrid->addWidget(trustInfo_, 2, 0, 1, 2);
  trustGrid->setColumnStretch(1, 1);
  layout->addWidget(trustBox);

  // --- straight-line deviation (paper §4.1)
  auto* devBox = new QGroupBox(tr("Straight-line deviation"), this);
  auto* devLayout = new QVBoxLayout(devBox);
  overall_ = new QLabel(devBox);
  overall_->setObjectName(QStringLiteral("overallDeviation"));
  QFont big = overall_->font();
  big.setBold(true);
  overall_->setFont(big);
  overall_->setWordWrap(true);
  table_ = new QTableWidget(0, 5, devBox);
  table_->setObjectName(QStringLiteral("deviationTable"));
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
  table_->setMinimumHeight(140);
  trust_ = new QLabel(devBox);
  trust_->setObjectName(QStringLiteral("trustLabel"));
  trust_->setWordWrap(true);
  trust_->setToolTip(tr("Where a correction can be trusted: readings outside the convex hull of the "
                        "snapshot's measured nodes are extrapolated; where the measured lattice folds "
                        "over itself the map is not one-to-one (Jacobian determinant ≤ 0.2 or ≥ 5)"));
  devLayout->addWidget(overall_);
  devLayout->addWidget(trust_);
  devLayout->addWidget(table_);
  layout->addWidget(devBox, 1);

  auto* nodeBox = new QGroupBox(tr("Picked node"), this);
  auto* nodeLayout = new QVBoxLayout(nodeBox);
  node_ = new QLabel(tr("Click a node in the 3D view."), nodeBox);
  node_->setObjectName(QStringLiteral("nodeInfo"));
  node_->setWordWrap(true);
  node_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  nodeLayout->addWidget(node_);
  layout->addWidget(nodeBox);

  connect(slider_, &QSlider::valueChanged, this, &ControlPanel::onSlider);
  connect(spin_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &ControlPanel::onSpin);
  // Each control fixes its own part of the specification; the document chooses the rest.
  connect(form_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int index) {
    const int f = form_->itemData(index).toInt();
    doc_->setForm(f < 0 ? std::nullopt : std::optional<ModelForm>(static_cast<ModelForm>(f)));
  });
  connect(kernel_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int index) {
    if (auto k = Kernel::parse(kernel_->itemData(index).toString().toStdString())) doc_->setKernel(*k);
  });
  connect(target_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int index) {
    if (auto t = parseTarget(target_->itemData(index).toString().toStdString())) doc_->setTarget(*t);
  });
  connect(poly_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int index) {
    const QString p = poly_->itemData(index).toString();
    if (p == QLatin1String("plane")) doc_->setTail(PolyTail::Linear, true);
    else if (auto t = parsePoly(p.toStdString())) doc_->setTail(*t, false);
  });
  connect(smoothing_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this](double lambda) { doc_->setSmoothing(lambda); });
  connect(franke_, &QPushButton::clicked, this, [this] { doc_->selectR2(R2Method::Franke); });
  connect(loocv_, &QPushButton::clicked, this, [this] { doc_->selectR2(R2Method::Loocv); });
  connect(tracks_, &QPushButton::clicked, this, [this] { doc_->selectR2(R2Method::Tracks); });
  connect(auto_, &QPushButton::clicked, this, [this] { doc_->selectR2(R2Method::Auto); });
  connect(model_, &QPushButton::clicked, this, [this] { doc_->selectModel(); });
  connect(rule_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int index) {
    doc_->setSelectionRule(static_cast<SelectionRule>(rule_->itemData(index).toInt()));
  });

  connect(doc_, &Document::snapshotChanged, this, [this] {
    rangeFor_ = nullptr;  // new snapshot: new slider range
    syncFromDocument();
  });
  connect(doc_, &Document::tracksChanged, this, &ControlPanel::syncFromDocument);
  connect(doc_, &Document::specChanged, this, &ControlPanel::syncFromDocument);
  connect(doc_, &Document::fitFinished, this, &ControlPanel::syncFromDocument);
  connect(doc_, &Document::fitFinished, this, &ControlPanel::showFit);
  connect(doc_, &Document::snapshotChanged, this, [this] { showNode(-1); });
  connect(doc_, &Document::fitStarted, this, [this] {
    // What the running fit chooses; the live R^2 preview chooses nothing, and neither
    // does evaluating the shown fit on newly opened tracks: keep quiet then.
    const ModelSpec s = doc_->spec();
    if (doc_->fitState() && doc_->fitState()->recommended && doc_->fitState()->request == s) return;
    const int folds = s.folds > 0 ? s.folds : kDefaultFoldCount;
    switch (s.method) {
      case R2Method::Auto: selection_->setText(tr("Choosing the model by %1-fold cross-validation…").arg(folds)); break;
      case R2Method::Franke: selection_->setText(tr("Choosing R² by Franke's rule…")); break;
      case R2Method::Loocv: selection_->setText(tr("Choosing R² by leave-one-out…")); break;
      case R2Method::Tracks: selection_->setText(tr("Choosing R² by the tracks…")); break;
      case R2Method::Fixed: break;
    }
  });
  connect(trustCheck_, &QCheckBox::toggled, this, [this](bool on) { doc_->setTrustMapEnabled(on); });
  connect(trustAxis_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int axis) {
    doc_->setTrustSlice(axis, static_cast<double>(trustPos_->value()) / kTrustSliderSteps);
  });
  connect(trustPos_, &QSlider::valueChanged, this, [this](int pos) {
    doc_->setTrustSlice(trustAxis_->currentIndex(), static_cast<double>(pos) / kTrustSliderSteps);
  });
  connect(doc_, &Document::modelSelectionChanged, this, &ControlPanel::showModelSelection);
  connect(doc_, &Document::trustMapSettingsChanged, this, &ControlPanel::syncTrustControls);
  connect(doc_, &Document::trustMapChanged, this, &ControlPanel::showTrustMap);
  syncFromDocument();
  showFit();
  showModelSelection();
  syncTrustControls();
  showTrustMap();
}

void ControlPanel::syncTrustControls() {
  const QSignalBlocker b1(trustCheck_), b2(trustAxis_), b3(trustPos_);
  trustCheck_->setChecked(doc_->trustMapEnabled());
  trustAxis_->setCurrentIndex(doc_->trustAxis());
  trustPos_->setValue(static_cast<int>(std::lround(doc_->trustFraction() * kTrustSliderSteps)));
  trustAxis_->setEnabled(doc_->trustMapEnabled());
  trustPos_->setEnabled(doc_->trustMapEnabled());
  showTrustMap();
}

void ControlPanel::showTrustMap() {
  const auto map = doc_->trustMap();
  if (!doc_->trustMapEnabled()) {
    trustInfo_->setText(tr("Off. Shows where the correction can be trusted and where to add nodes."));
    return;
  }
  if (!map) {
    trustInfo_->setText(tr("Computing the trust map…"));
    return;
  }
  if (!map->ok()) {
    trustInfo_->setText(tr("<span style='color:#b00'>No trust map: %1</span>").arg(map->error.toHtmlEscaped()));
    return;
  }
  const QString unit = doc_->unitName();
  const SliceSpec& spec = map->slice->spec;
  QString text = tr("Node leave-one-out error: RMS %1 %3, max %2 %3.").arg(num(map->errors->rms()), num(map->errors->max()), unit);
  text += tr("\nSlice %1 = %2 %3: %4 % outside the nodes' hull, %5 % in a fold.")
              .arg(QChar("xyz"[spec.axis])).arg(fixed(spec.position, 1), unit)
              .arg(fixed(100.0 * map->outsideFraction, 1), fixed(100.0 * map->foldFraction, 1));
  text += map->errorsMs > 0.0
              ? tr("\nComputed in %1 ms (leave-one-out errors %2 ms).").arg(fixed(map->errorsMs + map->sliceMs, 1), fixed(map->errorsMs, 1))
              : tr("\nSlice computed in %1 ms (leave-one-out errors reused).").arg(fixed(map->sliceMs, 1));
  trustInfo_->setText(text);
}

QPushButton* ControlPanel::methodButton(const QString& method) const {
  const QString m = method.toLower();
  if (m == QLatin1String("franke")) return franke_;
  if (m == QLatin1String("loocv")) return loocv_;
  if (m == QLatin1String("tracks")) return tracks_;
  if (m == QLatin1String("auto")) return auto_;
  if (m == QLatin1String("model")) return model_;
  return nullptr;
}

void ControlPanel::showFit() {
  const auto state = doc_->fitState();
  const QString unit = doc_->unitName();
  if (!state) {
    status_->setText(doc_->hasSnapshot() ? tr("Fitting…") : tr("No snapshot loaded."));
    selection_->clear();
  } else if (!state->ok()) {
    status_->setText(tr("<span style='color:#b00'>Fit failed: %1</span>").arg(state->error.toHtmlEscaped()));
    selection_->clear();
  } else {
    // One line of what the model is and where each part came from (core describeSpec).
    selection_->setText(tr("Model: %1").arg(QString::fromStdString(
        describeSpec(*state->spec(), unit.toStdString(), doc_->nodeSpacing()))));
    const FitDiagnostics& d = state->fit->diagnostics;
    status_->setText(state->fit->model.form == ModelForm::Interpolant
                         ? tr("Fit of %1 nodes in %2 ms · rcond %3 · node residual %4 %5")
                               .arg(doc_->problem()->size())
                               .arg(fixed(state->elapsedMs, 2), num(d.rcond, 2), num(d.maxNodeResidual, 2), unit)
                         : tr("Fit of %1 nodes in %2 ms · %3, no interpolation")
                               .arg(doc_->problem()->size())
                               .arg(fixed(state->elapsedMs, 2),
                                    QString::fromLatin1(modelFormName(state->fit->model.form))));
  }

  const TrackSet* tracks = doc_->tracks();
  table_->setHorizontalHeaderLabels({tr("Line"), tr("Axis"), tr("Raw max"), tr("Corr. max"), tr("Corr. RMS")});
  table_->setToolTip(tr("Deviation from the true line in the two fixed coordinates, in %1").arg(unit));
  // Trust of the correction (core TrustEstimator), said plainly.
  if (state && state->ok()) {
    QStringList warn;
    if (state->nodesInFold > 0)
      warn << tr("the correction is not one-to-one (the lattice folds) at %1 of %2 nodes")
                  .arg(state->nodesInFold).arg(doc_->problem()->size());
    if (tracks && state->tracksOutside > 0)
      warn << tr("%1 of %2 track readings lie outside the snapshot's hull (up to %3 %4): extrapolated, "
                 "marked red in the view").arg(state->tracksOutside).arg(tracks->sampleCount())
                  .arg(fixed(state->maxOutside), unit);
    if (tracks && state->tracksInFold > 0)
      warn << tr("%1 track readings are in a fold").arg(state->tracksInFold);
    trust_->setText(warn.isEmpty() ? tr("Trust: every reading is inside the snapshot's hull, no folds.")
                                   : tr("<span style='color:#a60'>Trust: %1.</span>").arg(warn.join(QStringLiteral("; ")).toHtmlEscaped()));
  } else {
    trust_->clear();
  }
  if (!tracks || !state || !state->evaluation) {
    table_->setRowCount(0);
    if (!tracks) overall_->setText(tr("Open a tracks file to see how straight lines come out."));
    else if (state && !state->ok()) overall_->setText(tr("No corrected tracks: the fit failed."));
    else overall_->setText(tr("Waiting for a fit…"));
    return;
  }
  const TrackEvaluation& ev = *state->evaluation;
  table_->setRowCount(static_cast<int>(ev.lines.size()) + 1);
  auto setRow = [&](int row, const QString& name, const QString& axis, const DeviationStats& before,
                    const DeviationStats& after) {
    const QStringList cells = {name, axis, fixed(before.max), fixed(after.max), fixed(after.rms)};
    for (int c = 0; c < cells.size(); ++c) {
      auto* item = table_->item(row, c);
      if (!item) {
        item = new QTableWidgetItem;
        table_->setItem(row, c, item);
      }
      item->setText(cells[c]);
      if (c >= 2) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    }
  };
  for (std::size_t i = 0; i < ev.lines.size(); ++i) {
    const LineEvaluation& l = ev.lines[i];
    setRow(static_cast<int>(i), QString::fromStdString(l.name), QString(QChar("xyz"[l.axis])), l.before, l.after);
  }
  setRow(static_cast<int>(ev.lines.size()), tr("overall"), QString(), ev.before, ev.after);
  QFont bold = table_->font();
  bold.setBold(true);
  for (int c = 0; c < 5; ++c) table_->item(static_cast<int>(ev.lines.size()), c)->setFont(bold);
  QString overall = tr("Max deviation %1 → %2 %3 (RMS %4 → %5)")
                        .arg(fixed(ev.before.max), fixed(ev.after.max), unit, fixed(ev.before.rms), fixed(ev.after.rms));
  if (ev.angleBefore && ev.angleAfter)
    overall += tr("\nOrientation error RMS %1° → %2° (max %3° → %4°)")
                   .arg(fixed(ev.angleBefore->rms), fixed(ev.angleAfter->rms), fixed(ev.angleBefore->max), fixed(ev.angleAfter->max));
  overall_->setText(overall);
}

void ControlPanel::showNode(int index) {
  const Snapshot* snap = doc_->snapshot();
  if (!snap || index < 0 || static_cast<std::size_t>(index) >= snap->nodes.size()) {
    node_->setText(tr("Click a node in the 3D view."));
    return;
  }
  const SnapshotNode& n = snap->nodes[static_cast<std::size_t>(index)];
  const QString unit = doc_->unitName();
  auto vec = [](const Eigen::Vector3d& v) {
    return QStringLiteral("(%1, %2, %3)").arg(fixed(v.x()), fixed(v.y()), fixed(v.z()));
  };
  QString text;
  if (n.ijk) text += tr("Node %1  [i,j,k = %2,%3,%4]\n").arg(index).arg((*n.ijk)[0]).arg((*n.ijk)[1]).arg((*n.ijk)[2]);
  else text += tr("Node %1\n").arg(index);
  text += tr("true %1 %2\nmeasured %3 %2\nerror %4 %2, |error| = %5 %2")
              .arg(vec(n.truePos), unit, vec(n.measPos), vec(n.truePos - n.measPos), fixed((n.truePos - n.measPos).norm()));
  if (n.line > 0) text += tr("\n(file line %1)").arg(n.line);
  node_->setText(text);
}

}  // namespace fieldcal::ui
