// Stable names of the 3D view's layers, in DistortionView::Layer order: the settings keys
// and the values of the command line's --hide and --show, with each layer's default.
#pragma once

namespace fieldcal::ui {

inline constexpr const char* kLayerKeys[] = {"measured", "true",        "vectors", "tracks",
                                             "comparison", "axes",      "transmitter",
                                             "orientation", "trust"};
// The orientation glyphs and the trust map are off until asked for.
inline constexpr bool kLayerDefaultVisible[] = {true, true, true, true, true, true, true, false, false};

}  // namespace fieldcal::ui
