// Helpers the Document's source files share (not part of its interface).
#pragma once

#include <QString>

#include <exception>
#include <string>

namespace fieldcal::ui {

// A path as the C++ library's file functions take it (the file system's encoding).
std::string toLocal(const QString& path);
// A core error's message, with what would fix a fit error in the window's words (core's
// FitRemedy: a control, not a command-line option).
QString inGuiWords(const std::exception& e);

}  // namespace fieldcal::ui
