// The command line's model options applied to the window's document: checked before
// anything opens, set before the snapshot opens (so that its first fit is the one asked
// for, and opening commits it, as a model the app remembered would be), and set again on
// top of what a restored session brought back (its unexported choices).
#pragma once

#include "options.h"

namespace fieldcal::ui {
class Document;
}

namespace fieldcal::gui {

// False (after a message on stderr naming the option, in fieldcal-cli fit's words) when
// an option's value or a combination is bad.
bool checkModelRequest(const ModelRequest& request);

void applyModelRequestBeforeOpening(const ModelRequest& request, ui::Document& doc);

// False (after a message) for --r2 tracks without tracks.
bool applyModelRequestAfterOpening(const ModelRequest& request, ui::Document& doc);

}  // namespace fieldcal::gui
