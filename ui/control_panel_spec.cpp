// The control panel's model rows (ControlPanel::syncFromDocument): the R^2 slider and
// field, the form, kernel, target, tail and smoothing as the document's resolvedSpec()
// has them, each labelled with where it came from, and the controls that do not apply
// to that model disabled. Editing them calls the document's edits (control_panel.cpp).
#include "control_panel.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGroupBox>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QStandardItemModel>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "document.h"
#include "panel_text.h"

namespace fieldcal::ui {

namespace {
using panel_text::fixed;
using panel_text::num;
}  // namespace

double ControlPanel::sliderToR2(int position) const {
  // lambda's left end is lambda = 0 (the interpolant), which a log scale cannot reach.
  if (param_ == FreeParameter::Smoothing && position <= 0) return 0.0;
  const double t = static_cast<double>(position) / kSliderSteps;
  return std::exp(std::log(lo_) + t * (std::log(hi_) - std::log(lo_)));
}

int ControlPanel::r2ToSlider(double r2) const {
  if (!(r2 > 0.0)) return 0;
  const double t = (std::log(r2) - std::log(lo_)) / (std::log(hi_) - std::log(lo_));
  // A positive lambda never lands on position 0, which means lambda = 0.
  const int first = param_ == FreeParameter::Smoothing ? 1 : 0;
  return std::max(first, static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * kSliderSteps)));
}

namespace {
// "Kernel" plus where the shown value came from: fixed by the user, or chosen (and by
// what); a default says nothing.
template <class T>
QString partLabel(const QString& name, const SpecPart<T>& part) {
  switch (part.origin) {
    case PartOrigin::User:
      return QStringLiteral("%1 <span style='color:#06c'>%2</span>").arg(name, QObject::tr("fixed"));
    case PartOrigin::Chosen:
      return QStringLiteral("%1 <span style='color:#777'>%2</span>").arg(name, QObject::tr("chosen"));
    case PartOrigin::Default: break;
  }
  return name;
}
QString originTip(PartOrigin origin, const std::string& criterion) {
  switch (origin) {
    case PartOrigin::Chosen: return QObject::tr("chosen by %1").arg(QString::fromStdString(criterion));
    case PartOrigin::User: return QObject::tr("fixed by you (Best model frees it)");
    case PartOrigin::Default: break;
  }
  return QObject::tr("the default");
}
}  // namespace

void ControlPanel::syncFromDocument() {
  const bool has = doc_->hasSnapshot();
  setEnabled(has);
  // The model as it stands (the last fit's resolved parts under what the user fixed).
  const ModelSpec s = doc_->resolvedSpec();
  const FitOptions o = s.fitOptions();
  const bool simple = s.form.value != ModelForm::Interpolant;
  const bool hasR2 = !simple && o.kernel.usesR2();
  const bool hasParameter = !simple;
  param_ = freeParameterOf(o.kernel);
  if (has) updateSliderRange(hasParameter, parameterValue(o, param_));
  const QSignalBlocker b1(slider_), b2(spin_), b3(kernel_), b4(target_), b5(poly_), b6(smoothing_), b7(form_),
      b8(rule_);
  syncR2Controls(s, o, hasParameter);
  syncPartControls(s, o, simple);
  rule_->setCurrentIndex(std::max(0, rule_->findData(int(s.rule))));

  // The slider drives R^2 or lambda; the simple models have neither. Franke's rule and the
  // leave-one-out and track choices are R^2's; auto chooses lambda too (with the model).
  slider_->setEnabled(hasParameter);
  spin_->setEnabled(hasParameter);
  auto_->setEnabled(hasParameter);
  franke_->setEnabled(hasR2);
  loocv_->setEnabled(hasR2);
  tracks_->setEnabled(doc_->tracks() != nullptr && hasR2);
}

// The slider spans core's range for the model's free parameter on this snapshot, narrowed
// to where the objective scan's fits succeeded once it arrives; otherwise it only grows
// (to include a typed-in value), so it does not jump under the user's hand.
void ControlPanel::updateSliderRange(bool hasParameter, double value) {
  const Kernel kernel = doc_->resolvedSpec().kernel.value;
  if (doc_->problem() != rangeFor_ || !(kernel == rangeKernel_)) {
    rangeFor_ = doc_->problem();
    rangeKernel_ = kernel;
    rangeNarrowed_ = false;
    std::tie(lo_, hi_) = doc_->parameterRange();
    applyUsableRange();
  }
  if (hasParameter && value > 0.0) {
    lo_ = std::min(lo_, value);
    hi_ = std::max(hi_, value);
  }
  if (!(lo_ > 0.0) || !(hi_ > lo_)) { lo_ = 1.0; hi_ = 1e4; }
}

// Once per snapshot and kernel: the range where the scan's leave-one-out fits succeeded
// (the top of HMQ's R^2 range fails on some snapshots), widened to the current value.
bool ControlPanel::applyUsableRange() {
  const CurvesOutcome& c = doc_->curves();
  if (rangeNarrowed_ || !rangeFor_ || !c.usable || !(c.base.kernel == rangeKernel_) ||
      c.parameter != freeParameterOf(rangeKernel_))
    return false;
  rangeNarrowed_ = true;
  lo_ = c.usable->first;
  hi_ = c.usable->second;
  return true;
}

void ControlPanel::narrowToUsableRange() {
  if (applyUsableRange()) syncFromDocument();
}

namespace {
// The unit of the free parameter: R^2 in length^2, lambda in the kernel's (length^k).
QString parameterUnit(FreeParameter p, const Kernel& k, const QString& unit) {
  if (p == FreeParameter::R2) return unit + QStringLiteral("²");
  return k.exponent > 2.0 ? unit + QStringLiteral("³") : unit;
}
}  // namespace

// The slider and field of the model's free parameter, its name, unit, R/h or
// lambda/phi(h), and where it came from.
void ControlPanel::syncR2Controls(const ModelSpec& s, const FitOptions& o, bool hasParameter) {
  const bool isR2 = param_ == FreeParameter::R2;
  const double value = parameterValue(o, param_);
  if (hasParameter) {
    slider_->setValue(r2ToSlider(value));
    spin_->setSingleStep(std::max(value * 0.05, 1e-4));
    spin_->setValue(value);
  }
  const QString unit = doc_->unitName();
  fitBox_->setTitle(isR2 ? tr("Shape parameter R²") : tr("Smoothing λ (the %1 spline has no R²)").arg(QString::fromStdString(o.kernel.name())));
  paramName_->setText(isR2 ? tr("R²") : tr("λ"));
  unitLabel_->setText(parameterUnit(param_, o.kernel, unit));
  const double h = doc_->nodeSpacing(), scale = doc_->parameterScale();
  if (!hasParameter || !(h > 0)) ratio_->clear();
  else if (isR2) ratio_->setText(tr("R/h = %1").arg(fixed(std::sqrt(value) / h)));
  else ratio_->setText(tr("λ/φ(h) = %1").arg(num(scale > 0 ? value / scale : 0.0)));
  ratio_->setToolTip(h > 0 ? (isR2 ? tr("R relative to the mean nearest-neighbour node spacing h = %1 %2").arg(num(h), unit)
                                   : tr("λ relative to the kernel at the mean node spacing, φ(h) = %1 %2").arg(num(scale), parameterUnit(param_, o.kernel, unit)))
                           : QString());
  const SpecPart<double>& part = isR2 ? s.r2 : s.smoothing;
  slider_->setToolTip(isR2 ? tr("R² on a logarithmic scale; drag to refit and watch the tracks (%1)").arg(originTip(part.origin, part.criterion))
                           : tr("λ on a logarithmic scale (left end: λ = 0, the interpolant); drag to refit and watch the tracks (%1)")
                                 .arg(originTip(part.origin, part.criterion)));
  spin_->setToolTip(isR2 ? tr("R² in the file's units squared") : tr("λ in the kernel's units (%1)").arg(parameterUnit(param_, o.kernel, unit)));
}

// The form, kernel, target, tail and smoothing rows, each labelled with its origin.
void ControlPanel::syncPartControls(const ModelSpec& s, const FitOptions& o, bool simple) {
  // The form: "auto" says what it chose.
  form_->setItemText(0, s.form.fixed() || !doc_->fitState() || !doc_->fitState()->ok()
                            ? tr("auto")
                            : tr("auto: %1").arg(QString::fromLatin1(modelFormName(s.form.value))));
  form_->setCurrentIndex(s.form.fixed() ? std::max(0, form_->findData(int(s.form.value))) : 0);
  formLabel_->setText(partLabel(tr("Model"), s.form));
  // A simple model has no kernel, target or tail of its own (its stored tail is how it
  // is evaluated): the boxes are blank until one is picked, which asks for an interpolant.
  const bool blank = simple;
  const bool polyharmonic = o.kernel.family == KernelFamily::Polyharmonic;
  const QString kernelKey = polyharmonic ? (o.kernel.exponent > 2.0 ? QStringLiteral("r3") : QStringLiteral("r"))
                                         : (o.kernel.exponent < 0 ? QStringLiteral("rmq") : QStringLiteral("hmq"));
  kernel_->setCurrentIndex(blank && !s.kernel.fixed() ? -1 : kernel_->findData(kernelKey));
  kernelLabel_->setText(partLabel(tr("Kernel"), s.kernel));
  target_->setCurrentIndex(blank && !s.target.fixed() ? -1 : (o.target == Target::Position ? 1 : 0));
  targetLabel_->setText(partLabel(tr("Target"), s.target));
  const int polyIndex = o.poly == PolyTail::Linear && o.tailInPlane ? 3 : static_cast<int>(o.poly) + 1;
  poly_->setCurrentIndex(blank && !s.tail.fixed() ? -1 : polyIndex);
  polyLabel_->setText(partLabel(tr("Tail"), s.tail));
  // The tail in the plane only means something for nodes in one plane.
  if (auto* items = qobject_cast<QStandardItemModel*>(poly_->model()))
    items->item(3)->setEnabled((doc_->problem() && doc_->problem()->planar()) || polyIndex == 3);
  smoothing_->setValue(simple ? 0.0 : o.smoothing);
  smoothingLabel_->setText(partLabel(tr("Smoothing λ"), s.smoothing));
  for (auto [w, origin, criterion] : {std::tuple<QWidget*, PartOrigin, std::string>{form_, s.form.origin, s.form.criterion},
                                      {kernel_, s.kernel.origin, s.kernel.criterion},
                                      {target_, s.target.origin, s.target.criterion},
                                      {poly_, s.tail.origin, s.tail.criterion},
                                      {smoothing_, s.smoothing.origin, s.smoothing.criterion}})
    w->setStatusTip(originTip(origin, criterion));
}

void ControlPanel::onSlider(int position) {
  const double value = sliderToR2(position);
  {
    const QSignalBlocker b(spin_);
    spin_->setValue(value);
  }
  doc_->setParameter(value);
}

void ControlPanel::onSpin(double value) {
  // R^2 must be positive; lambda = 0 is the interpolant.
  if (value > 0.0 || (param_ == FreeParameter::Smoothing && value == 0.0)) doc_->setParameter(value);
}

}  // namespace fieldcal::ui
