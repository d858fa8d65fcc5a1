#include "control_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QGroupBox>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <string>

#include "document.h"
#include "panel_text.h"
#include "wheel_guard.h"
#include "fieldcal/quality/evaluate.h"

namespace fieldcal::ui {

namespace {
using panel_text::fixed;
using panel_text::num;
}  // namespace

ControlPanel::ControlPanel(Document* document, QWidget* parent) : QWidget(parent), doc_(document) {
  // Top to bottom; each box is built in control_panel_boxes.cpp.
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(buildFitBox());
  layout->addWidget(buildModelBox());
  layout->addWidget(buildTrustBox());
  layout->addWidget(buildDeviationBox(), 1);
  layout->addWidget(buildNodeBox());
  takeWheelOnlyWhenFocused(this);  // the dock scrolls under the wheel; a control edits only when focused
  connectControls();
  connectDocument();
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

QPushButton* ControlPanel::methodButton(R2Method method) const {
  switch (method) {
    case R2Method::Franke: return franke_;
    case R2Method::Loocv: return loocv_;
    case R2Method::Tracks: return tracks_;
    case R2Method::Auto: return auto_;
    case R2Method::Fixed: break;
  }
  return nullptr;
}

void ControlPanel::showFit() {
  const auto state = doc_->fitState();
  const QString unit = doc_->unitName();
  showFitSummary(state.get(), unit);
  table_->setHorizontalHeaderLabels({tr("Line"), tr("Axis"), tr("Raw max"), tr("Corr. max"), tr("Corr. RMS")});
  table_->setToolTip(tr("Deviation from the true line in the two fixed coordinates, in %1").arg(unit));
  showTrustWarnings(state.get(), unit);
  showDeviation(state.get(), unit);
}

// What the model is and where each part came from, and how the fit went.
void ControlPanel::showFitSummary(const FitState* state, const QString& unit) {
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
}

// Trust of the correction (core TrustEstimator), said plainly.
void ControlPanel::showTrustWarnings(const FitState* state, const QString& unit) {
  const TrackSet* tracks = doc_->tracks();
  if (!state || !state->ok()) {
    trust_->clear();
    return;
  }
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
}

// The straight-line deviation per line and overall, before and after the correction.
void ControlPanel::showDeviation(const FitState* state, const QString& unit) {
  const TrackSet* tracks = doc_->tracks();
  if (!tracks || !state || !state->evaluation) {
    table_->setRowCount(0);
    if (!tracks) overall_->setText(tr("Open a tracks file to see how straight lines come out."));
    else if (state && !state->ok()) overall_->setText(tr("No corrected tracks: the fit failed."));
    else overall_->setText(tr("Waiting for a fit…"));
    return;
  }
  const TrackEvaluation& ev = *state->evaluation;
  table_->setRowCount(static_cast<int>(ev.lines.size()) + 1);
  for (std::size_t i = 0; i < ev.lines.size(); ++i) {
    const LineEvaluation& l = ev.lines[i];
    setDeviationRow(static_cast<int>(i), QString::fromStdString(l.name), QString(QChar("xyz"[l.axis])), l.before, l.after);
  }
  setDeviationRow(static_cast<int>(ev.lines.size()), tr("overall"), QString(), ev.before, ev.after);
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

void ControlPanel::setDeviationRow(int row, const QString& name, const QString& axis, const DeviationStats& before,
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
