#include "file_peek.h"

#include <QFile>
#include <QFileInfo>

namespace fieldcal::ui {

bool isRegularFile(const QString& path) { return QFileInfo(path).isFile(); }

QStringList csvColumns(const QString& path) {
  if (!isRegularFile(path)) return {};
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly | QIODevice::Text)) return {};
  for (int i = 0; i < 1000 && !f.atEnd(); ++i) {
    const QString line = QString::fromUtf8(f.readLine(1 << 20)).trimmed();  // the CSV line limit
    if (line.isEmpty() || line.startsWith(QLatin1Char('#'))) continue;
    QStringList columns = line.split(QLatin1Char(','));
    for (QString& c : columns) c = c.trimmed().toLower();
    return columns;
  }
  return {};
}

bool looksLikeTracks(const QString& path) {
  const QStringList columns = csvColumns(path);
  return columns.contains(QStringLiteral("track")) && columns.contains(QStringLiteral("axis"));
}

QByteArray fileHead(const QString& path, qint64 bytes) {
  if (!isRegularFile(path)) return {};
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return {};
  return file.read(bytes);
}

}  // namespace fieldcal::ui
