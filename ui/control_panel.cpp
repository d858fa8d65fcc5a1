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

#include "document.h"
#include "panel_text.h"
#include "fieldcal/evaluate.h"

namespace fieldcal::ui {

namespace {
using panel_text::criterionText;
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
  kernel_ = new QComboBox(fitBox);
  kernel_->addItem(tr("Hardy multiquadric (hmq)"), QStringLiteral("hmq"));
  kernel_->addItem(tr("reciprocal multiquadric (rmq)"), QStringLiteral("rmq"));
  kernel_->addItem(tr("polyharmonic r (no R²)"), QStringLiteral("r"));
  kernel_->addItem(tr("polyharmonic r³ (no R²)"), QStringLiteral("r3"));
  target_ = new QComboBox(fitBox);
  target_->addItem(tr("displacement Q − P"), QStringLiteral("displacement"));
  target_->addItem(tr("position Q (paper)"), QStringLiteral("position"));
  poly_ = new QComboBox(fitBox);
  poly_->addItem(tr("none (paper)"), QStringLiteral("none"));
  poly_->addItem(tr("constant"), QStringLiteral("constant"));
  poly_->addItem(tr("linear"), QStringLiteral("linear"));
  smoothing_ = new QDoubleSpinBox(fitBox);
  smoothing_->setDecimals(6);
  // λ has the kernel's units: the automatic choice gives up to 10 h^3 for r^3, which is
  // 10^6 cm^3 at 48 cm spacing and 10^9 in mm; a lower limit would silently clamp it.
  smoothing_->setRange(0.0, 1e15);
  smoothing_->setKeyboardTracking(false);
  smoothing_->setToolTip(tr("λ ≥ 0: solves (A + sλI), s the kernel's definiteness sign, trading exactness at the "
                            "nodes for a smoother correction; 0 interpolates exactly. In the kernel's units "
                            "(about h³ for r³, h for r)"));
  form->addRow(tr("Kernel"), kernel_);
  form->addRow(tr("Target"), target_);
  form->addRow(tr("Polynomial"), poly_);
  form->addRow(tr("Smoothing λ"), smoothing_);
  grid->addLayout(form, 2, 0, 1, 3);

  auto* buttons = new QGridLayout;
  franke_ = new QPushButton(tr("Franke"), fitBox);
  franke_->setToolTip(tr("Franke's rule R = 1.25 D / √N"));
  loocv_ = new QPushButton(tr("LOOCV"), fitBox);
  loocv_->setToolTip(tr("Minimise the leave-one-out error (Rippa)"));
  tracks_ = new QPushButton(tr("Tracks"), fitBox);
  tracks_->setToolTip(tr("Minimise the corrected tracks' deviation from their lines (the paper)"));
  auto_ = new QPushButton(tr("Auto"), fitBox);
  auto_->setToolTip(tr("The recommended automatic choice"));
  int col = 0;
  for (QPushButton* b : {franke_, loocv_, tracks_, auto_}) {
    b->setObjectName(QStringLiteral("method_") + b->text().toLower());
    buttons->addWidget(b, 0, col++);
  }
  model_ = new QPushButton(tr("Best model (kernel, target, polynomial, λ and R²)"), fitBox);
  model_->setObjectName(QStringLiteral("method_model"));
  model_->setToolTip(tr("Try HMQ, RMQ, r and r³ (also smoothed) on the displacement with a linear tail "
                        "and the paper's HMQ on the true points, each with R² by leave-one-out, score "
                        "them by leaving out lattice planes, and keep the choice of the rule below — "
                        "what fieldcal-cli fit does by default"));
  buttons->addWidget(model_, 1, 0, 1, 4);
  grid->addLayout(buttons, 3, 0, 1, 3);
  selection_ = new QLabel(fitBox);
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
  models_ = new QTableWidget(0, 7, modelBox);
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
  models_->setMinimumHeight(6 * (models_->fontMetrics().height() + 6) + 4);  // header + 5 candidates
  models_->setMaximumHeight(models_->minimumHeight());
  models_->setToolTip(tr("Each candidate's R² is tuned by leave-one-out cross-validation (Rippa); of the "
                         "candidates within one standard error of the best score, the smoothest is kept, "
                         "as fieldcal-cli fit does"));
  auto* ruleRow = new QHBoxLayout;
  ruleRow->addWidget(new QLabel(tr("Rule"), modelBox));
  rule_ = new QComboBox(modelBox);
  rule_->setObjectName(QStringLiteral("selectionRule"));
  // Item data: the core rule, in the order of SelectionRule.
  rule_->addItem(tr("smoothest within one standard error"), int(SelectionRule::OneStandardError));
  rule_->addItem(tr("best score"), int(SelectionRule::Minimum));
  rule_->setToolTip(tr("How the scores become a choice (fieldcal-cli fit --selection-rule): the smoothest "
                       "candidate within one standard error of the best score (default; best on the "
                       "tracks), or the best score itself (a little better on a dense grid)"));
  ruleRow->addWidget(rule_, 1);
  modelLayout->addLayout(ruleRow);
  modelLayout->addWidget(modelLabel_);
  modelLayout->addWidget(models_);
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
  for (QComboBox* c : {kernel_, target_, poly_})
    connect(c, qOverload<int>(&QComboBox::currentIndexChanged), this, &ControlPanel::onChoices);
  connect(smoothing_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &ControlPanel::onChoices);
  connect(franke_, &QPushButton::clicked, this, [this] { doc_->selectR2(R2Method::Franke); });
  connect(loocv_, &QPushButton::clicked, this, [this] { doc_->selectR2(R2Method::Loocv); });
  connect(tracks_, &QPushButton::clicked, this, [this] { doc_->selectR2(R2Method::Tracks); });
  connect(auto_, &QPushButton::clicked, this, [this] { doc_->selectR2(R2Method::Auto); });
  connect(model_, &QPushButton::clicked, this, [this] { doc_->selectModel(); });
  connect(rule_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int index) {
    doc_->setSelectionRule(static_cast<SelectionRule>(rule_->itemData(index).toInt()));
    if (doc_->hasSnapshot()) doc_->selectModel();  // show what the other rule chooses
  });

  connect(doc_, &Document::snapshotChanged, this, [this] {
    rangeFor_ = nullptr;  // new snapshot: new slider range
    syncFromDocument();
  });
  connect(doc_, &Document::tracksChanged, this, &ControlPanel::syncFromDocument);
  connect(doc_, &Document::optionsChanged, this, &ControlPanel::syncFromDocument);
  connect(doc_, &Document::fitFinished, this, &ControlPanel::showFit);
  connect(doc_, &Document::snapshotChanged, this, [this] { showNode(-1); });
  connect(doc_, &Document::selectionStarted, this, [this](const QString& m) {
    selection_->setText(tr("Choosing R² (%1)…").arg(m));
  });
  connect(doc_, &Document::selectionFinished, this, [this](const QString& m, double r2) {
    if (m.startsWith(QLatin1String("model "))) {
      QString text = tr("Best model: %1").arg(m.mid(6));
      if (doc_->options().kernel.usesR2()) text += tr(", R² = %1 %2").arg(num(r2, 4), doc_->unitName() + QStringLiteral("²"));
      if (doc_->options().smoothing > 0) text += tr(", λ = %1").arg(num(doc_->options().smoothing, 3));
      const double rms = doc_->selectionInfo().objectiveValue;
      if (std::isfinite(rms))
        text += tr(" (%1 %2 %3)").arg(criterionText(doc_->selectionInfo().criterion), num(rms, 3), doc_->unitName());
      selection_->setText(text);
      return;
    }
    selection_->setText(tr("%1 chose R² = %2 %3").arg(m, num(r2, 4), doc_->unitName() + QStringLiteral("²")));
  });
  connect(doc_, &Document::selectionDropped, this, [this](const QString&) { selection_->clear(); });
  connect(doc_, &Document::selectionFailed, this, [this](const QString& m, const QString& msg) {
    selection_->setText(tr("<span style='color:#b00'>%1 failed: %2</span>").arg(m, msg.toHtmlEscaped()));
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

double ControlPanel::sliderToR2(int position) const {
  const double t = static_cast<double>(position) / kSliderSteps;
  return std::exp(std::log(lo_) + t * (std::log(hi_) - std::log(lo_)));
}

int ControlPanel::r2ToSlider(double r2) const {
  if (!(r2 > 0.0)) return 0;
  const double t = (std::log(r2) - std::log(lo_)) / (std::log(hi_) - std::log(lo_));
  return static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * kSliderSteps));
}

void ControlPanel::syncFromDocument() {
  const bool has = doc_->hasSnapshot();
  setEnabled(has);
  const FitOptions o = doc_->options();
  if (has) {
    // The slider spans the core's search range for this snapshot; it only grows (to
    // include a typed-in R^2), so it does not jump under the user's hand.
    const auto range = doc_->r2Range();
    if (doc_->problem() != rangeFor_) {
      rangeFor_ = doc_->problem();
      lo_ = range.first;
      hi_ = range.second;
    }
    if (o.r2 > 0.0) {
      lo_ = std::min(lo_, o.r2);
      hi_ = std::max(hi_, o.r2);
    }
    if (!(lo_ > 0.0) || !(hi_ > lo_)) { lo_ = 1.0; hi_ = 1e4; }
  }
  const QSignalBlocker b1(slider_), b2(spin_), b3(kernel_), b4(target_), b5(poly_), b6(smoothing_);
  slider_->setValue(r2ToSlider(o.r2));
  spin_->setSingleStep(std::max(o.r2 * 0.05, 1e-4));
  spin_->setValue(o.r2);
  const QString unit = doc_->unitName();
  unitLabel_->setText(unit + QStringLiteral("²"));
  const double h = doc_->nodeSpacing();
  ratio_->setText(h > 0 && o.kernel.usesR2() ? tr("R/h = %1").arg(fixed(std::sqrt(o.r2) / h)) : QString());
  ratio_->setToolTip(h > 0 ? tr("R relative to the mean nearest-neighbour node spacing h = %1 %2").arg(num(h), unit) : QString());
  const bool poly = o.kernel.family == KernelFamily::Polyharmonic;
  kernel_->setCurrentIndex(poly ? (o.kernel.exponent > 2.0 ? 3 : 2) : (o.kernel.exponent < 0 ? 1 : 0));
  // Polyharmonic kernels have no shape parameter: R² and its automatic choices do not apply.
  for (QWidget* w : {static_cast<QWidget*>(slider_), static_cast<QWidget*>(spin_),
                     static_cast<QWidget*>(franke_), static_cast<QWidget*>(loocv_),
                     static_cast<QWidget*>(auto_)})
    w->setEnabled(!poly);
  target_->setCurrentIndex(o.target == Target::Position ? 1 : 0);
  poly_->setCurrentIndex(static_cast<int>(o.poly) + 1);
  smoothing_->setValue(o.smoothing);
  tracks_->setEnabled(doc_->tracks() != nullptr && !poly);
}

void ControlPanel::onSlider(int position) {
  const double r2 = sliderToR2(position);
  {
    const QSignalBlocker b(spin_);
    spin_->setValue(r2);
  }
  doc_->setR2(r2);
}

void ControlPanel::onSpin(double value) {
  if (value > 0.0) doc_->setR2(value);
}

void ControlPanel::onChoices() {
  FitOptions o = doc_->options();
  switch (kernel_->currentIndex()) {
    case 1: o.kernel = Kernel::rmq(); break;
    case 2: o.kernel = Kernel::polyharmonic(1); break;
    case 3: o.kernel = Kernel::polyharmonic(3); break;
    default: o.kernel = Kernel::hmq(); break;
  }
  // r^3 needs at least the linear tail for a well-posed system.
  if (o.kernel.minimumPolyDegree() > static_cast<int>(o.poly)) o.poly = static_cast<PolyTail>(o.kernel.minimumPolyDegree());
  o.target = target_->currentIndex() == 1 ? Target::Position : Target::Displacement;
  o.poly = static_cast<PolyTail>(poly_->currentIndex() - 1);
  o.smoothing = smoothing_->value();
  doc_->setOptions(o);
}

void ControlPanel::showFit() {
  const auto state = doc_->fitState();
  const QString unit = doc_->unitName();
  if (!state) {
    status_->setText(doc_->hasSnapshot() ? tr("Fitting…") : tr("No snapshot loaded."));
  } else if (!state->ok()) {
    status_->setText(tr("<span style='color:#b00'>Fit failed: %1</span>").arg(state->error.toHtmlEscaped()));
  } else {
    const FitDiagnostics& d = state->fit->diagnostics;
    status_->setText(tr("Fit of %1 nodes in %2 ms · rcond %3 · node residual %4 %5")
                         .arg(doc_->problem()->size())
                         .arg(fixed(state->elapsedMs, 2), num(d.rcond, 2), num(d.maxNodeResidual, 2), unit));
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
