// Stable names of the 3D view's layers, in DistortionView::Layer order: the settings keys
// and the values of the command line's --hide.
#pragma once

namespace fieldcal::ui {

inline constexpr const char* kLayerKeys[] = {"measured", "true", "vectors", "tracks",
                                             "comparison", "axes", "transmitter"};

}  // namespace fieldcal::ui
