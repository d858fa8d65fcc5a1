// The control panel's model rows (ControlPanel::syncFromDocument): the R^2 slider and
// field, the form, kernel, target, tail and smoothing as the document's resolvedSpec()
// has them, each labelled with where it came from, and the controls that do not apply
// to that model disabled. Editing them calls the document's edits (control_panel.cpp).
#include "control_panel.h"

#include <QComboBox>
#include <QDoubleSpinBox>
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
  const double t = static_cast<double>(position) / kSliderSteps;
  return std::exp(std::log(lo_) + t * (std::log(hi_) - std::log(lo_)));
}

int ControlPanel::r2ToSlider(double r2) const {
  if (!(r2 > 0.0)) return 0;
  const double t = (std::log(r2) - std::log(lo_)) / (std::log(hi_) - std::log(lo_));
  return static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * kSliderSteps));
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
  if (has) updateSliderRange(hasR2, o.r2);
  const QSignalBlocker b1(slider_), b2(spin_), b3(kernel_), b4(target_), b5(poly_), b6(smoothing_), b7(form_),
      b8(rule_);
  syncR2Controls(s, o, hasR2);
  syncPartControls(s, o, simple);
  rule_->setCurrentIndex(std::max(0, rule_->findData(int(s.rule))));

  // Polyharmonic kernels and the simple models have no shape parameter: R² and its
  // automatic choices do not apply.
  for (QWidget* w : {static_cast<QWidget*>(slider_), static_cast<QWidget*>(spin_),
                     static_cast<QWidget*>(franke_), static_cast<QWidget*>(loocv_),
                     static_cast<QWidget*>(auto_)})
    w->setEnabled(hasR2);
  tracks_->setEnabled(doc_->tracks() != nullptr && hasR2);
}

// The slider spans the core's search range for this snapshot; it only grows (to include
// a typed-in R^2), so it does not jump under the user's hand.
void ControlPanel::updateSliderRange(bool hasR2, double r2) {
  const auto range = doc_->r2Range();
  if (doc_->problem() != rangeFor_) {
    rangeFor_ = doc_->problem();
    lo_ = range.first;
    hi_ = range.second;
  }
  if (hasR2 && r2 > 0.0) {
    lo_ = std::min(lo_, r2);
    hi_ = std::max(hi_, r2);
  }
  if (!(lo_ > 0.0) || !(hi_ > lo_)) { lo_ = 1.0; hi_ = 1e4; }
}

// The R^2 slider and field, the unit, R/h, and where R^2 came from.
void ControlPanel::syncR2Controls(const ModelSpec& s, const FitOptions& o, bool hasR2) {
  if (hasR2) {
    slider_->setValue(r2ToSlider(o.r2));
    spin_->setSingleStep(std::max(o.r2 * 0.05, 1e-4));
    spin_->setValue(o.r2);
  }
  const QString unit = doc_->unitName();
  unitLabel_->setText(unit + QStringLiteral("²"));
  const double h = doc_->nodeSpacing();
  ratio_->setText(h > 0 && hasR2 ? tr("R/h = %1").arg(fixed(std::sqrt(o.r2) / h)) : QString());
  ratio_->setToolTip(h > 0 ? tr("R relative to the mean nearest-neighbour node spacing h = %1 %2").arg(num(h), unit) : QString());
  slider_->setToolTip(tr("R² on a logarithmic scale; drag to refit and watch the tracks (%1)")
                          .arg(originTip(s.r2.origin, s.r2.criterion)));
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

}  // namespace fieldcal::ui
