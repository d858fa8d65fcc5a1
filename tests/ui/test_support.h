// Shared helpers of the GUI tests.
#pragma once

#include <QDir>
#include <QString>

namespace fieldcal::ui::test {

inline QString dataFile(const char* name) {
  return QDir(QStringLiteral(FIELDCAL_UI_TEST_DATA)).absoluteFilePath(QString::fromLatin1(name));
}

inline QString outputFile(const QString& name) {
  return QDir(QStringLiteral(FIELDCAL_UI_TEST_OUTPUT)).absoluteFilePath(name);
}

}  // namespace fieldcal::ui::test
