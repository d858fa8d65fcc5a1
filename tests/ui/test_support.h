// Shared helpers of the GUI tests.
#pragma once

#include <QByteArray>
#include <QDir>
#include <QString>

#include "fieldcal/model/model_spec.h"

namespace fieldcal {
// QCOMPARE of two specifications prints them (found by argument-dependent lookup).
inline char* toString(const ModelSpec& spec) { return qstrdup(modelSpecToJson(spec).c_str()); }
}  // namespace fieldcal

namespace fieldcal::ui::test {

inline QString dataFile(const char* name) {
  return QDir(QStringLiteral(FIELDCAL_UI_TEST_DATA)).absoluteFilePath(QString::fromLatin1(name));
}

// A file of the bundled sample sites, e.g. "ac/snapshot.csv", "measured/fob-desk-left/snapshot.csv".
inline QString sampleFile(const char* name) {
  return QDir(QStringLiteral(FIELDCAL_SAMPLES_DIR)).absoluteFilePath(QString::fromLatin1(name));
}

inline QString outputFile(const QString& name) {
  return QDir(QStringLiteral(FIELDCAL_UI_TEST_OUTPUT)).absoluteFilePath(name);
}

}  // namespace fieldcal::ui::test
