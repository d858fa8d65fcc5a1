// Where the bundled sample sites live: $FIELDCAL_SAMPLES, then next to an installed
// binary (../share/fieldcal/samples), then the source tree this build came from.
#pragma once

#include <QString>
#include <QStringList>

namespace fieldcal::ui {

QStringList sampleSearchPaths();
// Directory of sample `site` ("ac", "dc", "ac-repeat") holding snapshot.csv, or "".
QString findSampleSite(const QString& site = QStringLiteral("ac"));

}  // namespace fieldcal::ui
