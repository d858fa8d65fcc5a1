// The control panel's model-choice table: what the last model selection compared and
// which candidate its rule chose (ControlPanel::showModelSelection).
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

void ControlPanel::showModelSelection() {
  const auto& ms = doc_->modelSelection();
  const QString unit = doc_->unitName();
  // Short headers so the model names fit the dock; the units are in the tooltips.
  models_->setHorizontalHeaderLabels(
      {tr("Model"), tr("R²"), tr("λ"), tr("LOOCV"), tr("Planes"), tr("DoF"), tr("Error")});
  models_->horizontalHeaderItem(1)->setToolTip(tr("R² tuned by leave-one-out, %1²").arg(unit));
  models_->horizontalHeaderItem(2)->setToolTip(
      tr("smoothing λ, as a multiple of the kernel at the node spacing h (h³ for r³, h for r)"));
  models_->horizontalHeaderItem(3)->setToolTip(
      tr("leave-one-out RMS error over the interior nodes (not on the lattice's hull), %1; the "
         "cell's tooltip has it over all nodes").arg(unit));
  models_->horizontalHeaderItem(4)->setToolTip(
      tr("RMS error at the interior nodes of fits that leave out one inner lattice plane at a "
         "time, %1: it tests the middle of the cells, and is what the choice ranks by when the "
         "snapshot has lattice indices (else the interior leave-one-out)").arg(unit));
  models_->horizontalHeaderItem(5)->setToolTip(
      tr("effective degrees of freedom (the number of nodes for an interpolant, fewer the "
         "more it smooths): of the candidates within one standard error of the best score, "
         "the choice takes the fewest"));
  models_->setVisible(ms.has_value());  // no empty table before the first selection
  if (!ms) {
    models_->setRowCount(0);
    modelLabel_->setText(doc_->hasSnapshot() ? tr("No model selection yet: “Best model” compares the candidates.")
                                             : QString());
    return;
  }
  const bool stale = doc_->modelSelectionStale();
  bool anyFailed = false;
  models_->setRowCount(static_cast<int>(ms->candidates.size()));
  const std::string chosen = modelName(ms->best);
  QFont bold = models_->font();
  bold.setBold(true);
  // λ as a multiple of the kernel at the node spacing h, as the candidates are built
  // ("3h³" for r³, "1h" for r): short, and comparable across rooms and units.
  const double h = doc_->problem() ? doc_->problem()->meanNearestNeighbour() : 0.0;
  auto smoothingText = [h](const FitOptions& o) {
    if (!(o.smoothing > 0)) return QStringLiteral("0");
    if (h > 0 && o.kernel.family == KernelFamily::Polyharmonic)
      return num(o.smoothing / o.kernel(h * h, 0.0), 2) +
             (o.kernel.exponent == 1 ? QStringLiteral("h") : QStringLiteral("h") + QChar(0x00B3));
    return num(o.smoothing, 3);
  };
  const QString criterion = QString::fromStdString(ms->criterion);
  const QString chosenTip =
      ms->rule == "one_standard_error"
          ? tr("chosen: the fewest degrees of freedom with %1 within one standard error of the "
               "smallest (%2 ≤ %3 %4)").arg(criterion, num(ms->score, 4), num(ms->threshold, 4), unit)
          : tr("chosen: smallest %1").arg(criterion);
  for (std::size_t i = 0; i < ms->candidates.size(); ++i) {
    const ModelCandidate& c = ms->candidates[i];
    const bool isBest = i == ms->chosen;
    const bool failed = !std::isfinite(c.loocvRms);
    anyFailed = anyFailed || failed;
    // The chosen candidate is marked with a check and bold.
    const QStringList cells = {(isBest ? QStringLiteral("✔ ") : QString()) + shortModelName(c.name),
                               c.options.kernel.usesR2() ? num(c.options.r2, 4) : tr("—"),
                               smoothingText(c.options),
                               failed ? tr("not fitted") : num(c.loocvInteriorRms, 4),
                               failed || !std::isfinite(c.planeOutRms) ? tr("—") : num(c.planeOutRms, 4),
                               failed ? QString() : num(c.effectiveDof, 3),
                               failed ? QString::fromStdString(c.error) : QString()};
    for (int col = 0; col < cells.size(); ++col) {
      auto* item = models_->item(static_cast<int>(i), col);
      if (!item) {
        item = new QTableWidgetItem;
        models_->setItem(static_cast<int>(i), col, item);
      }
      item->setText(cells[col]);
      QString tip = failed ? QString::fromStdString(c.error) : (isBest ? chosenTip : QString());
      if (col == 0) tip = QString::fromStdString(c.name) + (tip.isEmpty() ? QString() : QStringLiteral("\n") + tip);
      if (col == 3 && !failed)
        tip = tr("leave-one-out RMS over all nodes %1 %2").arg(num(c.loocvRms, 4), unit) +
              (tip.isEmpty() ? QString() : QStringLiteral("\n") + tip);
      item->setToolTip(tip);
      item->setData(Qt::UserRole + 1, QString::fromStdString(c.name));
      item->setFont(isBest ? bold : models_->font());
      item->setData(Qt::UserRole, isBest);
      if (col >= 1 && col <= 5) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      item->setForeground(stale ? palette().color(QPalette::Disabled, QPalette::Text)
                                : (failed ? QColor(0xb0, 0, 0) : palette().color(QPalette::Text)));
    }
  }
  models_->setColumnHidden(6, !anyFailed);  // the error column only when a candidate failed
  // The chosen row is often a smoothed candidate below the first five: keep it in view.
  // Deferred: the table is laid out (and its scroll range known) only after this returns.
  if (ms->chosen < ms->candidates.size()) {
    const int row = static_cast<int>(ms->chosen);
    QTimer::singleShot(0, models_, [this, row] {
      if (row < models_->rowCount()) models_->scrollToItem(models_->item(row, 0), QAbstractItemView::PositionAtCenter);
    });
  }
  const QString best = tr("%1%2%3, %4 %5 %6")
                           .arg(QString::fromStdString(chosen),
                                ms->best.kernel.usesR2() ? tr(", R² = %1 %2²").arg(num(ms->best.r2, 4), unit) : QString(),
                                ms->best.smoothing > 0 ? tr(", λ = %1").arg(num(ms->best.smoothing, 3)) : QString(),
                                criterionText(ms->criterion),
                                num(ms->score, 4), unit) +
                       (ms->score > ms->bestScore
                            ? tr(", the smoothest within one standard error of the best (%1 %2)")
                                  .arg(num(ms->bestScore, 4), unit)
                            : QString());
  modelLabel_->setText(stale ? tr("<span style='color:#a60'>Stale: the model was changed since the selection "
                                  "chose %1.</span>").arg(best.toHtmlEscaped())
                             : tr("Chosen: <b>%1</b>").arg(best.toHtmlEscaped()));
}

}  // namespace fieldcal::ui
