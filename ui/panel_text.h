// Text formatting shared by the control panel's source files (numbers, the names of
// selection criteria and models as the narrow dock shows them).
#pragma once

#include <QObject>
#include <QString>

#include <string>

namespace fieldcal::ui::panel_text {

inline QString num(double v, int digits = 3) { return QString::number(v, 'g', digits); }
// Fixed-point with `decimals` places, for times and distances.
inline QString fixed(double v, int decimals = 2) { return QString::number(v, 'f', decimals); }

// What a selection criterion measures, for the labels.
inline QString criterionText(const std::string& criterion) {
  if (criterion == "kfold_mean_error") return QObject::tr("held-out mean error");
  if (criterion == "track_max_deviation") return QObject::tr("largest track deviation");
  if (criterion == "loocv_mean_error") return QObject::tr("leave-one-out mean error");
  return QString::fromStdString(criterion);
}

// "hmq/displacement/linear" -> "hmq disp lin": the model column is the narrowest part of
// the dock; the full name is the cell's tooltip.
inline QString shortModelName(const std::string& name) {
  QString s = QString::fromStdString(name);
  s.replace(QLatin1String("displacement"), QLatin1String("disp"));
  s.replace(QLatin1String("position"), QLatin1String("pos"));
  s.replace(QLatin1String("linear"), QLatin1String("lin"));
  s.replace(QLatin1String("constant"), QLatin1String("const"));
  s.replace(QLatin1Char('/'), QLatin1Char(' '));
  return s;
}

}  // namespace fieldcal::ui::panel_text
