// The control panel's widgets, one builder per group box (top to bottom: R^2 and the
// model's parts, the cross-validated model choice, the trust map, the straight-line
// deviation, the picked node), and the connections of the controls to the document's
// edits and of the document's signals to the panel's views. The constructor
// (control_panel.cpp) only assembles them.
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
#include <QSlider>
#include <QTableWidget>
#include <QVBoxLayout>

#include <optional>

#include "document.h"

namespace fieldcal::ui {

// --- R^2 and the fit's options

QGroupBox* ControlPanel::buildFitBox() {
  auto* box = new QGroupBox(tr("Shape parameter R²"), this);
  fitBox_ = box;
  auto* grid = new QGridLayout(box);
  addR2Rows(box, grid);
  grid->addLayout(buildPartsForm(box), 2, 0, 1, 4);
  grid->addLayout(buildMethodButtons(box), 3, 0, 1, 4);
  selection_ = new QLabel(box);
  selection_->setObjectName(QStringLiteral("modelDescription"));
  selection_->setWordWrap(true);
  status_ = new QLabel(box);
  status_->setObjectName(QStringLiteral("fitStatus"));
  status_->setWordWrap(true);
  grid->addWidget(selection_, 4, 0, 1, 4);
  grid->addWidget(status_, 5, 0, 1, 4);
  return box;
}

// The free parameter's name and slider (row 0) and its field with the unit and R/h or
// lambda/phi(h) (row 1); syncParameterControls names them for the model.
void ControlPanel::addR2Rows(QGroupBox* box, QGridLayout* grid) {
  paramName_ = new QLabel(tr("R²"), box);
  paramName_->setObjectName(QStringLiteral("parameterName"));
  slider_ = new QSlider(Qt::Horizontal, box);
  slider_->setObjectName(QStringLiteral("r2Slider"));
  slider_->setRange(0, kSliderSteps);
  slider_->setPageStep(kSliderSteps / 20);
  slider_->setToolTip(tr("R² on a logarithmic scale; drag to refit and watch the tracks"));
  spin_ = new QDoubleSpinBox(box);
  spin_->setObjectName(QStringLiteral("r2SpinBox"));
  spin_->setDecimals(4);
  spin_->setRange(0.0, 1e12);
  spin_->setKeyboardTracking(false);
  spin_->setToolTip(tr("R² in the file's units squared"));
  unitLabel_ = new QLabel(box);
  ratio_ = new QLabel(box);
  ratio_->setObjectName(QStringLiteral("r2RatioLabel"));
  ratio_->setToolTip(tr("R relative to the mean nearest-neighbour node spacing h"));
  paramName_->setBuddy(slider_);
  grid->addWidget(paramName_, 0, 0);
  grid->addWidget(slider_, 0, 1, 1, 3);
  grid->addWidget(spin_, 1, 1);
  grid->addWidget(unitLabel_, 1, 2);
  grid->addWidget(ratio_, 1, 3);
  grid->setColumnStretch(3, 1);
}

// The model's parts, one row each, labelled with where the part came from.
QFormLayout* ControlPanel::buildPartsForm(QGroupBox* box) {
  auto* form = new QFormLayout;
  createPartBoxes(box);
  formLabel_ = new QLabel(box);
  kernelLabel_ = new QLabel(box);
  targetLabel_ = new QLabel(box);
  polyLabel_ = new QLabel(box);
  smoothingLabel_ = new QLabel(box);
  form->addRow(formLabel_, form_);
  form->addRow(kernelLabel_, kernel_);
  form->addRow(targetLabel_, target_);
  form->addRow(polyLabel_, poly_);
  form->addRow(smoothingLabel_, smoothing_);
  return form;
}

void ControlPanel::createPartBoxes(QGroupBox* box) {
  form_ = new QComboBox(box);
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
  kernel_ = new QComboBox(box);
  kernel_->setObjectName(QStringLiteral("kernel"));
  kernel_->addItem(tr("Hardy multiquadric (hmq)"), QStringLiteral("hmq"));
  kernel_->addItem(tr("reciprocal multiquadric (rmq)"), QStringLiteral("rmq"));
  kernel_->addItem(tr("polyharmonic r (no R²)"), QStringLiteral("r"));
  kernel_->addItem(tr("polyharmonic r³ (no R²)"), QStringLiteral("r3"));
  target_ = new QComboBox(box);
  target_->setObjectName(QStringLiteral("target"));
  target_->addItem(tr("displacement Q − P"), QStringLiteral("displacement"));
  target_->addItem(tr("position Q (paper)"), QStringLiteral("position"));
  poly_ = new QComboBox(box);
  poly_->setObjectName(QStringLiteral("tail"));
  poly_->addItem(tr("none (paper)"), QStringLiteral("none"));
  poly_->addItem(tr("constant"), QStringLiteral("constant"));
  poly_->addItem(tr("linear"), QStringLiteral("linear"));
  poly_->addItem(tr("linear in plane"), QStringLiteral("plane"));
  poly_->setItemData(3, tr("For nodes in one plane (a board, a desk): the linear terms in the plane only, so the "
                           "correction does not change along its normal (fit --poly plane)"), Qt::ToolTipRole);
  smoothing_ = new QDoubleSpinBox(box);
  smoothing_->setObjectName(QStringLiteral("smoothing"));
  smoothing_->setDecimals(6);
  // λ has the kernel's units: the automatic choice gives up to 30 h^3 for r^3, which is
  // 3·10^6 cm^3 at 48 cm spacing and 3·10^9 in mm; a lower limit would silently clamp it.
  smoothing_->setRange(0.0, 1e15);
  smoothing_->setKeyboardTracking(false);
  smoothing_->setToolTip(tr("λ ≥ 0: solves (A + sλI), s the kernel's definiteness sign, trading exactness at the "
                            "nodes for a smoother correction; 0 interpolates exactly. In the kernel's units "
                            "(about h³ for r³, h for r)"));
}

// The automatic choices: R^2 by a method (Franke, LOOCV, Tracks, Auto), the whole model.
QGridLayout* ControlPanel::buildMethodButtons(QGroupBox* box) {
  auto* buttons = new QGridLayout;
  franke_ = new QPushButton(tr("Franke"), box);
  franke_->setToolTip(tr("R² by Franke's rule R = 1.25 D / √N, the rest of the model kept (fit --r2 franke)"));
  loocv_ = new QPushButton(tr("LOOCV"), box);
  loocv_->setToolTip(tr("R² minimising the leave-one-out error (Rippa), the rest of the model kept (fit --r2 loocv)"));
  tracks_ = new QPushButton(tr("Tracks"), box);
  tracks_->setToolTip(tr("R² minimising the corrected tracks' deviation from their lines (the paper), the rest "
                         "of the model kept (fit --r2 tracks --tracks)"));
  auto_ = new QPushButton(tr("Auto"), box);
  auto_->setToolTip(tr("R², and every part you have not fixed, chosen by cross-validation (fit --r2 auto)"));
  int col = 0;
  for (QPushButton* b : {franke_, loocv_, tracks_, auto_}) {
    b->setObjectName(QStringLiteral("method_") + b->text().toLower());
    buttons->addWidget(b, 0, col++);
  }
  model_ = new QPushButton(tr("Best model (form, kernel, target, tail, λ and R²)"), box);
  model_->setObjectName(QStringLiteral("method_model"));
  model_->setToolTip(tr("Forget what you fixed and choose the whole model by 10-fold cross-validation: hmq on "
                        "the true points (the paper), hmq, r and r³ on the displacement with a linear tail, each "
                        "with its R² or λ tuned inside the training folds, against no correction, a rigid and an "
                        "affine transform (do no harm) — what fieldcal-cli fit does with no options"));
  buttons->addWidget(model_, 1, 0, 1, 4);
  return buttons;
}

// --- the model selection's candidates (what "Best model" and opening a snapshot chose)

QGroupBox* ControlPanel::buildModelBox() {
  auto* box = new QGroupBox(tr("Model choice (cross-validation)"), this);
  auto* layout = new QVBoxLayout(box);
  modelLabel_ = new QLabel(box);
  modelLabel_->setObjectName(QStringLiteral("modelLabel"));
  modelLabel_->setWordWrap(true);
  buildModelTable(box);
  auto* ruleRow = new QHBoxLayout;
  ruleRow->addWidget(new QLabel(tr("Rule"), box));
  rule_ = new QComboBox(box);
  rule_->setObjectName(QStringLiteral("selectionRule"));
  // Item data: the core rule.
  rule_->addItem(tr("best score (minimum, default)"), int(SelectionRule::Minimum));
  rule_->addItem(tr("simplest within 1 SE (1se)"), int(SelectionRule::OneStandardError));
  rule_->setToolTip(tr("How the scores become a choice (fieldcal-cli fit --selection-rule): the smallest held-out "
                       "mean error (default), or the simplest candidate (none < rigid < affine < interpolants by "
                       "degrees of freedom) within one standard error of it"));
  ruleRow->addWidget(rule_, 1);
  modelNote_ = new QLabel(box);
  modelNote_->setObjectName(QStringLiteral("modelNote"));
  modelNote_->setWordWrap(true);
  modelNote_->hide();
  layout->addLayout(ruleRow);
  layout->addWidget(modelLabel_);
  layout->addWidget(models_);
  layout->addWidget(modelNote_);
  return box;
}

void ControlPanel::buildModelTable(QGroupBox* box) {
  models_ = new QTableWidget(0, kModelColumns, box);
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
}

// --- trust map: where the correction can be trusted, on a slice

QGroupBox* ControlPanel::buildTrustBox() {
  auto* box = new QGroupBox(tr("Trust map"), this);
  auto* grid = new QGridLayout(box);
  trustCheck_ = new QCheckBox(tr("Show the trust map"), box);
  trustCheck_->setObjectName(QStringLiteral("trustMapCheck"));
  trustCheck_->setToolTip(tr("A slice coloured by the estimated correction error (the nodes' leave-one-out "
                             "errors spread by inverse-distance weighting), with the nodes' hull and folds "
                             "marked: add nodes where it is red or outside the hull"));
  trustAxis_ = new QComboBox(box);
  trustAxis_->setObjectName(QStringLiteral("trustAxis"));
  trustAxis_->addItem(tr("x slice"), 0);
  trustAxis_->addItem(tr("y slice"), 1);
  trustAxis_->addItem(tr("z slice"), 2);
  trustAxis_->setToolTip(tr("The axis the slice is normal to"));
  trustPos_ = new QSlider(Qt::Horizontal, box);
  trustPos_->setObjectName(QStringLiteral("trustPosition"));
  trustPos_->setRange(0, kTrustSliderSteps);
  trustPos_->setPageStep(kTrustSliderSteps / 10);
  trustPos_->setToolTip(tr("Position of the slice in the nodes' box padded by one node spacing"));
  trustInfo_ = new QLabel(box);
  trustInfo_->setObjectName(QStringLiteral("trustMapInfo"));
  trustInfo_->setWordWrap(true);
  grid->addWidget(trustCheck_, 0, 0, 1, 2);
  grid->addWidget(trustAxis_, 1, 0);
  grid->addWidget(trustPos_, 1, 1);
  grid->addWidget(trustInfo_, 2, 0, 1, 2);
  grid->setColumnStretch(1, 1);
  return box;
}

// --- straight-line deviation (docs/METHOD.md, "Accuracy metric")

QGroupBox* ControlPanel::buildDeviationBox() {
  auto* box = new QGroupBox(tr("Straight-line deviation"), this);
  auto* layout = new QVBoxLayout(box);
  overall_ = new QLabel(box);
  overall_->setObjectName(QStringLiteral("overallDeviation"));
  QFont big = overall_->font();
  big.setBold(true);
  overall_->setFont(big);
  overall_->setWordWrap(true);
  table_ = new QTableWidget(0, 5, box);
  table_->setObjectName(QStringLiteral("deviationTable"));
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
  table_->setMinimumHeight(140);
  trust_ = new QLabel(box);
  trust_->setObjectName(QStringLiteral("trustLabel"));
  trust_->setWordWrap(true);
  trust_->setToolTip(tr("Where a correction can be trusted: readings outside the convex hull of the "
                        "snapshot's measured nodes are extrapolated; where the measured lattice folds "
                        "over itself the map is not one-to-one (Jacobian determinant ≤ 0.2 or ≥ 5)"));
  layout->addWidget(overall_);
  layout->addWidget(trust_);
  layout->addWidget(table_);
  return box;
}

// --- the node picked in the 3D view

QGroupBox* ControlPanel::buildNodeBox() {
  auto* box = new QGroupBox(tr("Picked node"), this);
  auto* layout = new QVBoxLayout(box);
  node_ = new QLabel(tr("Click a node in the 3D view."), box);
  node_->setObjectName(QStringLiteral("nodeInfo"));
  node_->setWordWrap(true);
  node_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(node_);
  return box;
}

// --- connections

// Each control fixes its own part of the specification; the document chooses the rest.
void ControlPanel::connectControls() {
  connect(slider_, &QSlider::valueChanged, this, &ControlPanel::onSlider);
  connect(spin_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &ControlPanel::onSpin);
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
  connect(trustCheck_, &QCheckBox::toggled, this, [this](bool on) { doc_->setTrustMapEnabled(on); });
  connect(trustAxis_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int axis) {
    doc_->setTrustSlice(axis, static_cast<double>(trustPos_->value()) / kTrustSliderSteps);
  });
  connect(trustPos_, &QSlider::valueChanged, this, [this](int pos) {
    doc_->setTrustSlice(trustAxis_->currentIndex(), static_cast<double>(pos) / kTrustSliderSteps);
  });
}

void ControlPanel::connectDocument() {
  connect(doc_, &Document::snapshotChanged, this, [this] {
    rangeFor_ = nullptr;  // new snapshot: new slider range
    syncFromDocument();
  });
  connect(doc_, &Document::tracksChanged, this, &ControlPanel::syncFromDocument);
  connect(doc_, &Document::specChanged, this, &ControlPanel::syncFromDocument);
  connect(doc_, &Document::fitFinished, this, &ControlPanel::syncFromDocument);
  connect(doc_, &Document::fitFinished, this, &ControlPanel::showFit);
  connect(doc_, &Document::curvesChanged, this, &ControlPanel::narrowToUsableRange);
  connect(doc_, &Document::snapshotChanged, this, [this] { showNode(-1); });
  connect(doc_, &Document::fitStarted, this, &ControlPanel::showRunningChoice);
  connect(doc_, &Document::modelSelectionChanged, this, &ControlPanel::showModelSelection);
  connect(doc_, &Document::trustMapSettingsChanged, this, &ControlPanel::syncTrustControls);
  connect(doc_, &Document::trustMapChanged, this, &ControlPanel::showTrustMap);
}

// What the running fit chooses; the live R^2 preview chooses nothing, and neither does
// evaluating the shown fit on newly opened tracks: keep quiet then.
void ControlPanel::showRunningChoice() {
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
}

}  // namespace fieldcal::ui
