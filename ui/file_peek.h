// Looking at the first lines of a file the user opens, to tell a snapshot from a tracks
// file or a peer's table before core reads it. Only a regular file is peeked at: opening a
// FIFO blocks the GUI thread until a writer comes, and a device such as /dev/zero has no
// end and no newline. Anything else is left to core's reader, which refuses it with a
// message (io_util readFileBytes).
#pragma once

#include <QByteArray>
#include <QString>
#include <QStringList>

namespace fieldcal::ui {

// Whether `path` names a regular file (after following symbolic links).
bool isRegularFile(const QString& path);

// The header's column names of a CSV file (the first line that is neither empty nor a
// '#' comment, within the first 1000 lines; a line read up to the CSV limit of 1 MiB),
// trimmed and lower-case; empty when the file is not a regular file or cannot be read.
QStringList csvColumns(const QString& path);

// Whether the file's header is a tracks file's (core's isTracksHeader: the `track` and
// `axis` columns).
bool looksLikeTracks(const QString& path);
bool looksLikeTracks(const QStringList& columns);

// The first `bytes` bytes of a regular file; empty otherwise.
QByteArray fileHead(const QString& path, qint64 bytes);

}  // namespace fieldcal::ui
