// Labels for File > Open Recent: sample sites and repeat measurements share file names
// (every site has a snapshot.csv), so each label carries as many parent folders as it
// takes to tell it from the others, as editors do for tabs of equal name.
#pragma once

#include <QString>
#include <QStringList>

namespace fieldcal::ui {

// One label a path, in order: "parent/file" at the least (the site's folder names it),
// more of the path where two labels would otherwise be the same, the whole path at most.
QStringList recentFileLabels(const QStringList& paths);

// Where the user guide is: docs/USER_GUIDE.md of the source tree the app was built from,
// or share/doc/fieldcal/USER_GUIDE.md of the installation next to `applicationDir`.
// Empty when neither exists.
QString findUserGuide(const QString& applicationDir);

}  // namespace fieldcal::ui
