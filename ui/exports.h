// File exports of the desktop application. All writes are atomic (core's
// writeFileAtomically: temporary file + rename), so a failure never clobbers a file.
#pragma once

#include <string>

#include "fieldcal/io/snapshot.h"
#include "fieldcal/io/tracks.h"
#include "fit_state.h"

namespace fieldcal::ui {

// CSV with one row per track sample:
// track,axis,meas_x,meas_y,meas_z,x,y,z,true_x,true_y,true_z,deviation_raw,deviation
// where x,y,z is the corrected reading (the same column names `fieldcal-cli correct`
// writes) and the deviations are the paper's line metric (core lineDeviation).
std::string correctedTracksCsv(const TrackSet& tracks, const FitState& state);
void writeCorrectedTracksFile(const TrackSet& tracks, const FitState& state,
                              const std::string& path);

// VTK XML PolyData (.vtp) of the measured lattice with true positions, error vectors and,
// when `state` holds a fit, corrected node positions. Throws Error on failure.
std::string distortionVtp(const Snapshot& snapshot, const FitState* state);
void writeDistortionVtp(const Snapshot& snapshot, const FitState* state, const std::string& path);

}  // namespace fieldcal::ui
