#include "sample_data.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>

namespace fieldcal::ui {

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
  for (const QString& base : sampleSearchPaths()) {
    const QString dir = QDir(base).absoluteFilePath(site);
    if (QFileInfo::exists(QDir(dir).absoluteFilePath(QStringLiteral("snapshot.csv")))) return QDir::cleanPath(dir);
  }
  return {};
}

}  // namespace fieldcal::ui
