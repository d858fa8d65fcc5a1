#include "plot_panel.h"

#include <QHBoxLayout>

#include <cmath>

#include "document.h"
#include "fieldcal/quality/compare.h"
#include "plot_widget.h"
#include "scene_builders.h"

namespace fieldcal::ui {

namespace {

PlotWidget::Bars toBars(const Histogram& h, const QColor& color) {
  PlotWidget::Bars bars;
  bars.color = color;
  for (double e : h.edges) bars.edges.push_back(e);
  for (std::size_t c : h.counts) bars.counts.push_back(static_cast<double>(c));
  return bars;
}

QStringList statsNotes(const DistanceStats& s, const QString& unit) {
  auto f = [](double v) { return QString::number(v, 'f', 2); };
  return {QObject::tr("n = %1").arg(s.count),
          QObject::tr("mean %1 %2").arg(f(s.mean), unit),
          QObject::tr("median %1 %2").arg(f(s.median), unit),
          QObject::tr("95th pct %1 %2").arg(f(s.p95), unit),
          QObject::tr("max %1 %2").arg(f(s.max), unit)};
}

QVector<QPointF> toPoints(const R2Curve& c) {
  QVector<QPointF> pts;
  for (std::size_t i = 0; i < c.r2.size() && i < c.objective.size(); ++i) pts.push_back({c.r2[i], c.objective[i]});
  return pts;
}

}  // namespace

PlotPanel::PlotPanel(Document* document, QWidget* parent) : QWidget(parent), doc_(document) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  distortion_ = new PlotWidget(this);
  distortion_->setObjectName(QStringLiteral("distortionHistogram"));
  distortion_->setTitle(tr("Distortion |true − measured|"));
  objective_ = new PlotWidget(this);
  objective_->setObjectName(QStringLiteral("objectivePlot"));
  objective_->setTitle(tr("Choosing R²"));
  objective_->setToolTip(tr("Click to set the parameter to the value under the cursor"));
  objective_->setLogX(true);
  objective_->setLogY(true);
  objective_->setEmptyText(tr("Scanning R²…"));
  repeatability_ = new PlotWidget(this);
  repeatability_->setObjectName(QStringLiteral("repeatabilityHistogram"));
  repeatability_->setTitle(tr("Repeatability |A − B|"));
  layout->addWidget(distortion_, 1);
  layout->addWidget(objective_, 1);
  layout->addWidget(repeatability_, 1);

  connect(doc_, &Document::snapshotChanged, this, &PlotPanel::updateDistortion);
  connect(doc_, &Document::snapshotChanged, this, &PlotPanel::updateObjective);
  connect(doc_, &Document::curvesChanged, this, &PlotPanel::updateObjective);
  connect(doc_, &Document::specChanged, this, &PlotPanel::updateMarker);
  connect(doc_, &Document::fitFinished, this, &PlotPanel::updateMarker);
  connect(doc_, &Document::modelSelectionChanged, this, &PlotPanel::updateMarker);
  connect(doc_, &Document::comparisonChanged, this, &PlotPanel::updateRepeatability);
  // A click on the objective plot sets the parameter there (as the slider would).
  connect(objective_, &PlotWidget::clickedAt, this, [this](double x) { doc_->setParameter(x); });
  connect(doc_, &Document::comparisonChanged, this, &PlotPanel::updateDistortion);
  updateDistortion();
  updateObjective();
  updateRepeatability();
}

void PlotPanel::updateDistortion() {
  const Snapshot* snap = doc_->snapshot();
  const QString unit = doc_->unitName();
  distortion_->clear();
  distortion_->setAxisLabels(tr("distance (%1)").arg(unit), tr("nodes"));
  if (!snap) return;
  const std::vector<double> d = errorMagnitudes(*snap);
  distortion_->setBars(toBars(makeHistogram(d, 20), QColor(70, 120, 200)));
  QStringList notes = statsNotes(summarizeDistances(d), unit);
  // Compare mode (figure 6): B's distortion as a step outline over A's bars.
  if (const Snapshot* other = doc_->comparisonSnapshot()) {
    std::vector<double> b = errorMagnitudes(*other);
    for (double& v : b) v *= unitFactor(other->unit, snap->unit);
    const Histogram hb = makeHistogram(b, 20);
    QVector<QPointF> step;
    for (std::size_t i = 0; i < hb.counts.size(); ++i) {
      const double c = static_cast<double>(hb.counts[i]);
      step.push_back({hb.edges[i], c});
      step.push_back({hb.edges[i + 1], c});
    }
    distortion_->setSeries({{tr("B (comparison)"), step, QColor(200, 30, 150), Qt::SolidLine}});
    const DistanceStats sb = summarizeDistances(b);
    notes[0] = tr("A: n = %1, B: n = %2").arg(d.size()).arg(b.size());
    notes[1] = tr("mean A %1, B %2 %3").arg(QString::number(summarizeDistances(d).mean, 'f', 2), QString::number(sb.mean, 'f', 2), unit);
    notes[2] = tr("median A %1, B %2 %3").arg(QString::number(summarizeDistances(d).median, 'f', 2), QString::number(sb.median, 'f', 2), unit);
    notes[4] = tr("max A %1, B %2 %3").arg(QString::number(summarizeDistances(d).max, 'f', 2), QString::number(sb.max, 'f', 2), unit);
    notes.removeAt(3);
  }
  distortion_->setNotes(notes);
}

namespace {
// The name and unit of the free parameter the objective plot is over.
QString parameterName(FreeParameter p) { return p == FreeParameter::R2 ? QStringLiteral("R²") : QStringLiteral("λ"); }
QString parameterUnit(FreeParameter p, const Kernel& k, const QString& unit) {
  if (p == FreeParameter::R2) return unit + QStringLiteral("²");
  return k.exponent > 2.0 ? unit + QStringLiteral("³") : unit;
}
}  // namespace

void PlotPanel::updateObjective() {
  const CurvesOutcome& c = doc_->curves();
  const QString unit = doc_->unitName();
  const QString name = parameterName(c.parameter);
  objective_->setTitle(tr("Choosing %1 (%2)").arg(name, QString::fromStdString(c.base.kernel.name())));
  objective_->setAxisLabels(tr("%1 (%2), log scale").arg(name, parameterUnit(c.parameter, c.base.kernel, unit)),
                            tr("error (%1)").arg(unit));
  QVector<PlotWidget::Series> series;
  if (!c.loocv.r2.empty())
    series.push_back({tr("leave-one-out RMS"), toPoints(c.loocv), QColor(40, 90, 190), Qt::SolidLine});
  if (!c.tracks.r2.empty())
    series.push_back({tr("track max deviation"), toPoints(c.tracks), QColor(10, 140, 60), Qt::DashLine});
  // The scanned values whose fit failed (or was refused as ill-conditioned).
  QVector<double> failed;
  for (const R2Curve* curve : {&c.loocv, &c.tracks})
    for (std::size_t k = 0; k < curve->r2.size() && k < curve->objective.size(); ++k)
      if (!std::isfinite(curve->objective[k])) failed.push_back(curve->r2[k]);
  objective_->setFailedX(failed, tr("fit failed"));
  // A simple model (no correction, rigid, affine) has no parameter: nothing was scanned.
  const bool simple = c.form != ModelForm::Interpolant;
  const bool allFailed = !c.loocv.r2.empty() && !c.usable;
  objective_->setEmptyText(simple ? tr("No parameter to choose: the model is %1").arg(QString::fromLatin1(modelFormName(c.form)))
                           : allFailed ? tr("Every scanned %1 failed to fit").arg(name)
                                       : tr("Scanning %1…").arg(name));
  objective_->setSeries(series);
  updateMarker();
}

void PlotPanel::updateMarker() {
  const ModelSpec s = doc_->resolvedSpec();
  const CurvesOutcome& c = doc_->curves();
  const FreeParameter p = freeParameterOf(s.kernel.value);
  // The marks belong to the plotted curves: none for a simple model or while the curves
  // are another kernel's (a new scan is running).
  const bool plotted = doc_->hasSnapshot() && s.form.value == ModelForm::Interpolant && c.form == ModelForm::Interpolant &&
                       c.base.kernel == s.kernel.value && c.parameter == p;
  objective_->setClickable(plotted);
  if (!plotted) {
    objective_->setMarker(std::nullopt);
    objective_->setGuides({});
    return;
  }
  const double value = parameterValue(s.fitOptions(), p);
  const QString name = parameterName(p);
  QVector<PlotWidget::Guide> guides;
  // The automatic choice: the last cross-validated choice when it chose this kernel
  // (named on the marker when the current value is that choice).
  bool isAuto = false;
  if (auto sel = doc_->lastSelection(); sel && sel->spec.kernel.value == s.kernel.value &&
                                         sel->spec.form.value == ModelForm::Interpolant) {
    const double chosen = parameterValue(sel->spec.fitOptions(), p);
    isAuto = std::abs(chosen - value) <= 1e-9 * std::abs(chosen);
    if (!isAuto) guides.push_back({chosen, tr("auto"), QColor(120, 60, 170), Qt::DashDotLine});
  }
  objective_->setMarker(value, isAuto ? tr("%1 = %2 (auto)").arg(name, QString::number(value, 'g', 3))
                                      : tr("%1 = %2").arg(name, QString::number(value, 'g', 4)));
  if (std::isfinite(c.loocvBest))
    guides.push_back({c.loocvBest, tr("LOO min"), QColor(40, 90, 190), Qt::DotLine});
  objective_->setGuides(guides);
}

void PlotPanel::updateRepeatability() {
  const SnapshotComparison* cmp = doc_->comparison();
  repeatability_->setVisible(cmp != nullptr);
  repeatability_->clear();
  if (!cmp) return;
  const QString unit = doc_->unitName();
  repeatability_->setAxisLabels(tr("|A − B| per node (%1)").arg(unit), tr("nodes"));
  repeatability_->setBars(toBars(cmp->histogram, QColor(170, 60, 150)));
  QStringList notes = statsNotes(cmp->stats, unit);
  notes.prepend(tr("matched by %1").arg(QString::fromStdString(cmp->matchedBy)));
  if (cmp->unmatchedA + cmp->unmatchedB > 0)
    notes.append(tr("unmatched %1 / %2").arg(cmp->unmatchedA).arg(cmp->unmatchedB));
  repeatability_->setNotes(notes);
}

}  // namespace fieldcal::ui
