// Helpers the Document's source files share (not part of its interface).
#pragma once

#include <QString>

#include <string>

namespace fieldcal::ui {

// A path as the C++ library's file functions take it (the file system's encoding).
std::string toLocal(const QString& path);
// A core message in the GUI's words (core names command-line options where it says what
// to do instead; the window has controls for them).
QString inGuiWords(const char* what);

}  // namespace fieldcal::ui
