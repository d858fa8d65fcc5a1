// Where the bundled sample sites live: $FIELDCAL_SAMPLES, then next to an installed
// binary (../share/fieldcal/samples), then the source tree this build came from.
#pragma once

#include <QString>
#include <QStringList>
#include <QVector>

namespace fieldcal::ui {

// One bundled site: the three simulated ones (snapshot and tracks) and the measured
// sets (a snapshot only) under measured/.
struct SampleSite {
  QString name;   // what --sample and openSample take: "ac", "fob-desk-left"
  QString dir;    // below the samples directory: "ac", "measured/fob-desk-left"
  QString title;  // for the menu
  bool measured = false;
};
// In menu order: ac, dc, ac-repeat, then the measured fob-desk-left,
// anser-duplo-standard, fob-freezer-right.
const QVector<SampleSite>& sampleSites();

QStringList sampleSearchPaths();
// Directory holding snapshot.csv of sample `site` (a name of sampleSites() or a
// directory below the samples directory, e.g. "measured/fob-desk-left"), or "".
QString findSampleSite(const QString& site = QStringLiteral("ac"));

}  // namespace fieldcal::ui
