#include "exports.h"

#include <vtkXMLPolyDataWriter.h>

#include "fieldcal/base/errors.h"
#include "fieldcal/quality/evaluate.h"
#include "fieldcal/base/io_util.h"
#include "scene_builders.h"

namespace fieldcal::ui {

namespace {
void appendRow(std::string& out, const Eigen::Vector3d& v) {
  for (int a = 0; a < 3; ++a) {
    out += ',';
    if (std::isfinite(v[a])) appendDouble(out, v[a]);  // unknown true coordinate stays empty
  }
}
}  // namespace

std::string correctedTracksCsv(const TrackSet& tracks, const FitState& state) {
  std::string out = "# units: ";
  out += unitName(tracks.unit);
  out += "\ntrack,axis,meas_x,meas_y,meas_z,x,y,z,true_x,true_y,true_z,deviation_raw,deviation\n";
  for (std::size_t t = 0; t < tracks.tracks.size(); ++t) {
    const Track& track = tracks.tracks[t];
    for (std::size_t s = 0; s < track.samples.size(); ++s) {
      const TrackSample& sample = track.samples[s];
      const Eigen::Vector3d corrected =
          t < state.correctedTracks.size() && s < state.correctedTracks[t].size()
              ? state.correctedTracks[t][s]
              : sample.meas;
      out += track.name;
      out += ',';
      out += "xyz"[track.axis];
      appendRow(out, sample.meas);
      appendRow(out, corrected);
      appendRow(out, sample.truth);
      out += ',';
      appendDouble(out, lineDeviation(sample.meas, sample, track.axis));
      out += ',';
      appendDouble(out, lineDeviation(corrected, sample, track.axis));
      out += '\n';
    }
  }
  return out;
}

void writeCorrectedTracksFile(const TrackSet& tracks, const FitState& state, const std::string& path) {
  writeFileAtomically(path, correctedTracksCsv(tracks, state));
}

std::string distortionVtp(const Snapshot& snapshot, const FitState* state) {
  std::vector<Eigen::Vector3d> corrected;
  if (state && state->corrector) {
    for (const SnapshotNode& n : snapshot.nodes) corrected.push_back(state->corrector->correct(n.measPos));
  }
  auto pd = makeDistortionPolyData(snapshot, corrected.empty() ? nullptr : &corrected);
  auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
  writer->SetInputData(pd);
  writer->SetWriteToOutputString(true);
  writer->SetDataModeToBinary();
  if (writer->Write() != 1) throw Error("could not encode the lattice as VTK PolyData");
  return writer->GetOutputString();
}

void writeDistortionVtp(const Snapshot& snapshot, const FitState* state, const std::string& path) {
  writeFileAtomically(path, distortionVtp(snapshot, state));
}

}  // namespace fieldcal::ui
