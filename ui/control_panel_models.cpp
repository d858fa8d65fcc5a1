// The control panel's model-choice table: what the last cross-validated choice compared
// (core ModelSelection, as recommendFit returned it) and which candidate its rule chose,
// with the do-no-harm note when that is a simple model (ControlPanel::showModelSelection).
#include "control_panel.h"

#include <QAbstractItemView>
#include <QColor>
#include <QFont>
#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QTimer>

#include <cmath>

#include "document.h"
#include "panel_text.h"

namespace fieldcal::ui {

using panel_text::criterionText;
using panel_text::num;
using panel_text::shortModelName;

namespace {

// λ as a multiple of the kernel at the node spacing h, as the candidates are built
// ("3h³" for r³, "1h" for r): short, and comparable across rooms and units.
QString smoothingText(const FitOptions& o, double h) {
  if (!(o.smoothing > 0)) return QStringLiteral("0");
  if (h > 0 && o.kernel.family == KernelFamily::Polyharmonic)
    return num(o.smoothing / o.kernel(h * h, 0.0), 2) +
           (o.kernel.exponent == 1 ? QStringLiteral("h") : QStringLiteral("h") + QChar(0x00B3));
  return num(o.smoothing, 3);
}

// One candidate's row: model, R², λ, held-out mean ± se, p95, max, DoF, error.
QStringList modelCells(const ModelCandidate& c, bool isChosen, double h) {
  const bool interpolant = c.form == ModelForm::Interpolant;
  const bool failed = !std::isfinite(c.heldOut.mean);
  // The chosen candidate is marked with a check and bold.
  return {(isChosen ? QStringLiteral("✔ ") : QString()) + shortModelName(c.name),
          interpolant && c.options.kernel.usesR2() ? num(c.options.r2, 4) : ControlPanel::tr("—"),
          interpolant ? smoothingText(c.options, h) : ControlPanel::tr("—"),
          // Three digits: the folds' own noise is in the second.
          failed ? ControlPanel::tr("not fitted") : num(c.heldOut.mean, 3) + QStringLiteral("\u2009±\u2009") + num(c.heldOut.se, 2),
          failed ? QString() : num(c.heldOut.p95, 3),
          failed ? QString() : num(c.heldOut.max, 3),
          failed ? QString() : num(c.effectiveDof, 3),
          failed ? QString::fromStdString(c.error) : QString()};
}

// A cell's tooltip: why it failed or was chosen, the fallback's best interpolant, the
// model's full name in the first column, the leave-one-out figures in the held-out one.
QString cellTip(const ModelCandidate& c, int col, bool isChosen, bool bestOfFallback, const QString& chosenTip,
                const QString& unit) {
  const bool failed = !std::isfinite(c.heldOut.mean);
  QString tip = failed ? QString::fromStdString(c.error) : (isChosen ? chosenTip : QString());
  if (bestOfFallback)
    tip += (tip.isEmpty() ? QString() : QStringLiteral("\n")) +
           ControlPanel::tr("the best interpolant, not better than the chosen simple model");
  if (col == 0) tip = QString::fromStdString(c.name) + (tip.isEmpty() ? QString() : QStringLiteral("\n") + tip);
  if (col == 3 && !failed && std::isfinite(c.loocvMean))
    tip = ControlPanel::tr("leave-one-out over all nodes: mean %1 %3, RMS %2 %3").arg(num(c.loocvMean, 4), num(c.loocvRms, 4), unit) +
          (tip.isEmpty() ? QString() : QStringLiteral("\n") + tip);
  return tip;
}

}  // namespace

void ControlPanel::showModelSelection() {
  const ModelSelection* ms = doc_->modelSelection();
  const QString unit = doc_->unitName();
  setModelTableHeaders(ms ? ms->folds : kDefaultFoldCount, unit);
  models_->setVisible(ms != nullptr);  // no empty table before the first selection
  if (!ms) {
    models_->setRowCount(0);
    modelNote_->hide();
    modelLabel_->setText(doc_->hasSnapshot() ? tr("No cross-validated choice yet: “Best model” compares the candidates.")
                                             : QString());
    return;
  }
  const bool stale = doc_->modelSelectionStale();
  fillModelTable(*ms, stale, unit);
  // The chosen row may be below the visible ones (planar sets have ten candidates): keep
  // it in view. Deferred: the table is laid out (and its scroll range known) only after
  // this returns.
  if (ms->chosen < ms->candidates.size()) {
    const int row = static_cast<int>(ms->chosen);
    QTimer::singleShot(0, models_, [this, row] {
      if (row < models_->rowCount()) models_->scrollToItem(models_->item(row, 0), QAbstractItemView::PositionAtCenter);
    });
  }
  showModelChoice(*ms, stale, unit);
}

// Short headers so the model names fit the dock; the units are in the tooltips.
void ControlPanel::setModelTableHeaders(int folds, const QString& unit) {
  models_->setHorizontalHeaderLabels(
      {tr("Model"), tr("R²"), tr("λ"), tr("Held-out"), tr("p95"), tr("Max"), tr("DoF"), tr("Error")});
  models_->horizontalHeaderItem(1)->setToolTip(tr("R² tuned by leave-one-out on all nodes, %1²").arg(unit));
  models_->horizontalHeaderItem(2)->setToolTip(
      tr("smoothing λ, as a multiple of the kernel at the node spacing h (h³ for r³, h for r)"));
  models_->horizontalHeaderItem(3)->setToolTip(
      tr("mean error at the held-out nodes of %1-fold cross-validation ± its standard error, %2: each node "
         "predicted by a fit that never saw it, with R² or λ tuned inside the training folds")
          .arg(folds).arg(unit));
  models_->horizontalHeaderItem(4)->setToolTip(tr("95th percentile of the held-out errors, %1").arg(unit));
  models_->horizontalHeaderItem(5)->setToolTip(tr("largest held-out error, %1").arg(unit));
  models_->horizontalHeaderItem(6)->setToolTip(
      tr("effective degrees of freedom: 0 for no correction, 6 rigid, 12 affine (9 in a plane), the number of "
         "nodes for an interpolant, fewer the more it smooths"));
}

// One row per candidate, the chosen one bold, all greyed out when stale.
void ControlPanel::fillModelTable(const ModelSelection& ms, bool stale, const QString& unit) {
  bool anyFailed = false;
  models_->setRowCount(static_cast<int>(ms.candidates.size()));
  QFont bold = models_->font();
  bold.setBold(true);
  const double h = doc_->problem() ? doc_->problem()->meanNearestNeighbour() : 0.0;
  const QString criterion = criterionText(ms.criterion);
  const QString chosenTip =
      ms.rule == "one_standard_error"
          ? tr("chosen: the simplest with %1 within one standard error of the smallest (%2 ≤ %3 %4)")
                .arg(criterion, num(ms.score, 4), num(ms.threshold, 4), unit)
          : tr("chosen: smallest %1").arg(criterion);
  for (std::size_t i = 0; i < ms.candidates.size(); ++i) {
    const ModelCandidate& c = ms.candidates[i];
    const bool isChosen = i == ms.chosen;
    const bool failed = !std::isfinite(c.heldOut.mean);
    anyFailed = anyFailed || failed;
    const QStringList cells = modelCells(c, isChosen, h);
    for (int col = 0; col < cells.size(); ++col) {
      auto* item = models_->item(static_cast<int>(i), col);
      if (!item) {
        item = new QTableWidgetItem;
        models_->setItem(static_cast<int>(i), col, item);
      }
      item->setText(cells[col]);
      item->setToolTip(cellTip(c, col, isChosen, i == ms.bestInterpolant && ms.fellBack, chosenTip, unit));
      item->setData(Qt::UserRole + 1, QString::fromStdString(c.name));
      item->setFont(isChosen ? bold : models_->font());
      item->setData(Qt::UserRole, isChosen);
      if (col >= 1 && col <= 6) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      item->setForeground(stale ? palette().color(QPalette::Disabled, QPalette::Text)
                                : (failed ? QColor(0xb0, 0, 0) : palette().color(QPalette::Text)));
    }
  }
  models_->setColumnHidden(kModelColumns - 1, !anyFailed);  // the error column only when a candidate failed
}

// The label over the table (what was chosen, by which rule) and the do-no-harm note.
void ControlPanel::showModelChoice(const ModelSelection& ms, bool stale, const QString& unit) {
  const auto last = doc_->lastSelection();
  const QString best =
      tr("%1, %2 %3 %4 (%5 folds, rule %6)")
          .arg(QString::fromStdString(modelName(last->spec)), criterionText(ms.criterion),
               num(ms.score, 4), unit)
          .arg(ms.folds)
          .arg(QString::fromStdString(ms.rule)) +
      (ms.score > ms.bestScore
           ? tr(", the simplest within one standard error of the best (%1 %2)").arg(num(ms.bestScore, 4), unit)
           : QString());
  modelLabel_->setText(stale ? tr("<span style='color:#a60'>Stale: the model was changed since cross-validation "
                                  "chose %1.</span>").arg(best.toHtmlEscaped())
                             : tr("Chosen: <b>%1</b>").arg(best.toHtmlEscaped()));
  // Do no harm, said where the table shows it: the chosen row is a simple model.
  const QString note = QString::fromStdString(last->record.note);
  modelNote_->setVisible(ms.fellBack && !note.isEmpty());
  modelNote_->setText(tr("<span style='color:#a60'><b>%1</b></span>").arg(note.toHtmlEscaped()));
}

}  // namespace fieldcal::ui
