#include "recent_files.h"

#include <QDir>
#include <QFileInfo>
#include <QHash>

#include <algorithm>
#include <vector>

namespace fieldcal::ui {

namespace {
// The last `depth` components of `path` (the file and its depth - 1 parent folders).
QString tail(const QStringList& parts, int depth) {
  const int n = static_cast<int>(parts.size());
  const int first = std::max(0, n - depth);
  return QStringList(parts.mid(first)).join(QLatin1Char('/'));
}
}  // namespace

QStringList recentFileLabels(const QStringList& paths) {
  std::vector<QStringList> parts;
  std::vector<int> depth;
  for (const QString& p : paths) {
    parts.push_back(QDir::cleanPath(QFileInfo(p).absoluteFilePath()).split(QLatin1Char('/'), Qt::SkipEmptyParts));
    depth.push_back(2);
  }
  QStringList labels;
  for (bool changed = true; changed;) {
    changed = false;
    labels.clear();
    QHash<QString, int> count;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      labels << tail(parts[i], depth[i]);
      ++count[labels.back()];
    }
    for (std::size_t i = 0; i < parts.size(); ++i)
      if (count[labels[static_cast<int>(i)]] > 1 && depth[i] < parts[i].size()) {
        ++depth[i];
        changed = true;
      }
  }
  return labels;
}

QString findUserGuide(const QString& applicationDir) {
#ifdef FIELDCAL_SOURCE_DOCS
  const QString source = QStringLiteral(FIELDCAL_SOURCE_DOCS "/USER_GUIDE.md");
  if (QFileInfo::exists(source)) return source;
#endif
#ifdef FIELDCAL_INSTALL_DOCS_REL
  const QString installed =
      QDir(applicationDir).absoluteFilePath(QStringLiteral(FIELDCAL_INSTALL_DOCS_REL "/USER_GUIDE.md"));
  if (QFileInfo::exists(installed)) return QDir::cleanPath(installed);
#else
  (void)applicationDir;
#endif
  return {};
}

}  // namespace fieldcal::ui
