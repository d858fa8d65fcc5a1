// Peeking at the head of a file the user opens, before core reads it (file_peek.h).
#include "file_peek.h"

#include <QFile>
#include <QFileInfo>

#include <string>
#include <vector>

#include "fieldcal/io/csv_reader.h"
#include "fieldcal/io/tracks.h"

namespace fieldcal::ui {

bool isRegularFile(const QString& path) { return QFileInfo(path).isFile(); }

QStringList csvColumns(const QString& path) {
  if (!isRegularFile(path)) return {};
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly | QIODevice::Text)) return {};
  for (int i = 0; i < 1000 && !f.atEnd(); ++i) {
    const QByteArray raw = f.readLine(qint64(kCsvMaxLineBytes));
    const QByteArray line = raw.trimmed();
    if (line.isEmpty() || line.startsWith('#')) continue;
    // The names as core's CSV reader takes them (quotes, blanks, case): one dialect.
    QStringList columns;
    for (const std::string& name : csvHeaderNames(std::string_view(line.constData(), std::size_t(line.size()))))
      columns << QString::fromStdString(name);
    return columns;
  }
  return {};
}

bool looksLikeTracks(const QStringList& columns) {
  std::vector<std::string> names;
  for (const QString& c : columns) names.push_back(c.toStdString());
  return isTracksHeader(names);  // core's rule (io/tracks.h)
}

bool looksLikeTracks(const QString& path) { return looksLikeTracks(csvColumns(path)); }

QByteArray fileHead(const QString& path, qint64 bytes) {
  if (!isRegularFile(path)) return {};
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return {};
  return file.read(bytes);
}

}  // namespace fieldcal::ui
