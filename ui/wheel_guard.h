// The mouse wheel edits a combo box, spin box or slider of a panel only once the user has
// focused it (clicked or tabbed to it); over an unfocused one it scrolls the panel, as in
// 3D Slicer's module panels. Without this, scrolling the Calibration dock to reach its
// lower boxes changed the kernel (r3 -> rmq) and the smoothing under the pointer, and refit.
#pragma once

class QWidget;

namespace fieldcal::ui {

// Every QComboBox, QAbstractSpinBox and QSlider below `root` (now; call it after the
// panel is built) takes focus only by click or Tab (Qt::StrongFocus) and ignores the
// wheel while it has no focus: the event goes on to its parents, so the scroll area scrolls.
void takeWheelOnlyWhenFocused(QWidget* root);

}  // namespace fieldcal::ui
