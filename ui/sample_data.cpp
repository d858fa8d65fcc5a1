#include "sample_data.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>

namespace fieldcal::ui {

const QVector<SampleSite>& sampleSites() {
  static const QVector<SampleSite> sites = {
      {QStringLiteral("ac"), QStringLiteral("ac"), QStringLiteral("AC tracker in a simulated cave"), false},
      {QStringLiteral("dc"), QStringLiteral("dc"), QStringLiteral("DC tracker in the same cave"), false},
      {QStringLiteral("ac-repeat"), QStringLiteral("ac-repeat"), QStringLiteral("AC tracker, measured again"), false},
      {QStringLiteral("fob-desk-left"), QStringLiteral("measured/fob-desk-left"),
       QStringLiteral("Flock of Birds on a desk (measured, planar)"), true},
      {QStringLiteral("anser-duplo-standard"), QStringLiteral("measured/anser-duplo-standard"),
       QStringLiteral("Anser EM on a Duplo board (measured, planar)"), true},
      {QStringLiteral("fob-freezer-right"), QStringLiteral("measured/fob-freezer-right"),
       QStringLiteral("Flock of Birds in a freezer (measured, extreme)"), true},
  };
  return sites;
}

QStringList sampleSearchPaths() {
  QStringList paths;
  const QString env = qEnvironmentVariable("FIELDCAL_SAMPLES");
  if (!env.isEmpty()) paths << env;
  if (QCoreApplication::instance())
    paths << QDir(QCoreApplication::applicationDirPath()).absoluteFilePath(QStringLiteral(FIELDCAL_INSTALL_SAMPLES_REL));
  paths << QStringLiteral(FIELDCAL_SOURCE_SAMPLES);
  return paths;
}

QString findSampleSite(const QString& site) {
  QString rel = site;
  for (const SampleSite& s : sampleSites())
    if (s.name == site) rel = s.dir;
  for (const QString& base : sampleSearchPaths()) {
    const QString dir = QDir(base).absoluteFilePath(rel);
    if (QFileInfo::exists(QDir(dir).absoluteFilePath(QStringLiteral("snapshot.csv")))) return QDir::cleanPath(dir);
  }
  return {};
}

}  // namespace fieldcal::ui
