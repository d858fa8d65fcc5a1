// Scene builders: core data -> vtkPolyData, with no window and no renderer, so the
// geometry the 3D view shows can be tested on its own. Coordinates are the snapshot's
// (tracker space, the file's units).
#pragma once

#include <Eigen/Core>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <vector>

#include "fieldcal/quality/compare.h"
#include "fieldcal/io/snapshot.h"
#include "fieldcal/io/tracks.h"
#include "fieldcal/select/trust_map.h"

namespace fieldcal::ui {

enum class LatticeSide { Measured, True };

// Nodes as vertices, joined along lattice edges (i+1, j+1, k+1 neighbours) when every
// node has i,j,k; nodes only otherwise. `scale` converts to the display unit.
vtkSmartPointer<vtkPolyData> makeLattice(const Snapshot& snapshot, LatticeSide side,
                                         double scale = 1.0);

// Points at the measured positions with point data "error" (true - measured, a vector)
// and "error_magnitude" (its length), the active vectors and scalars for glyphing.
vtkSmartPointer<vtkPolyData> makeErrorVectors(const Snapshot& snapshot);

// |true - measured| per node, in the snapshot's units (the distortion histogram's data).
std::vector<double> errorMagnitudes(const Snapshot& snapshot);

enum class DashStyle { Solid, Dashed, DashDot };
// A polyline broken into line cells following a dash pattern by arc length (OpenGL2 has
// no line stipple). `dash` is the length of a long dash in world units.
vtkSmartPointer<vtkPolyData> makeDashedPolyline(const std::vector<Eigen::Vector3d>& points,
                                                DashStyle style, double dash);

// Points as vertices (e.g. the readings flagged as untrusted).
vtkSmartPointer<vtkPolyData> makePointSet(const std::vector<Eigen::Vector3d>& points);

// The same two into an existing vtkPolyData, in place, for data that change with every
// fit (the corrected tracks, their untrusted readings): its vtkPoints and cell array are
// refilled and marked Modified, so the mapper that draws it keeps its input and only
// uploads the new values. `pd` is empty or was made by the same builder; the result is
// what makePolylines / makePointSet would build from the same input.
void fillPolylines(vtkPolyData* pd, const std::vector<std::vector<Eigen::Vector3d>>& lines, DashStyle style,
                   double dash);
void fillPointSet(vtkPolyData* pd, const std::vector<Eigen::Vector3d>& points);

// Raw track readings (one polyline per track) in the given style.
vtkSmartPointer<vtkPolyData> makeRawTracks(const TrackSet& tracks, DashStyle style, double dash);
// Corrected readings, same shape as tracks.tracks[t].samples.
vtkSmartPointer<vtkPolyData> makePolylines(const std::vector<std::vector<Eigen::Vector3d>>& lines,
                                           DashStyle style, double dash);
// The true straight lines: the two fixed coordinates from the samples' truth, extent
// along the axis from the known true values (measured values where unknown).
vtkSmartPointer<vtkPolyData> makeTrueTrackLines(const TrackSet& tracks);
std::vector<std::vector<Eigen::Vector3d>> trueTrackPoints(const TrackSet& tracks);

// Segments from A's measured node to the matched B node (B converted to A's units), with
// cell data "difference" (the core's distance), for the comparison overlay.
vtkSmartPointer<vtkPolyData> makeComparisonLinks(const Snapshot& a, const Snapshot& b,
                                                 const SnapshotComparison& comparison);

// B's matched nodes (converted to A's units) as vertices with point data "difference",
// so the comparison can colour each node by how far it moved.
vtkSmartPointer<vtkPolyData> makeComparisonNodes(const Snapshot& a, const Snapshot& b,
                                                 const SnapshotComparison& comparison);

// Orientation error at the nodes (core orientationError: G = R_true R_measured^T as a
// rotation vector), for nodes with both orientations: points at the measured positions
// with point data "rotation_vector" (axis * angle, radians), "angle_deg" (the active
// scalars) and "glyph" (the active vectors: along the axis, the largest `maxLength` long,
// the others in proportion to their angle) and "node" (the node's index). Empty without
// orientations.
vtkSmartPointer<vtkPolyData> makeOrientationErrors(const Snapshot& snapshot, double maxLength);

// A trust slice (core computeTrustSlice) as a grid of quads: point (iu, iv) is
// slice.point(iu, iv), point id slice.index(iu, iv), with point data "estimated_error"
// (the active scalars), "outside_distance", "jacobian_det" and "fold" (0 or 1).
vtkSmartPointer<vtkPolyData> makeTrustSlicePolyData(const TrustSlice& slice);
// Iso-lines of a point array of such a slice (marching squares, vtkContourFilter): the
// hull boundary is "outside_distance" at kHullContourFraction * h, the fold outline
// "fold" at 0.5. Empty when the array never crosses the value.
vtkSmartPointer<vtkPolyData> makeSliceContour(vtkPolyData* slice, const char* array, double value);
inline constexpr double kHullContourFraction = 0.01;
// The slice's samples in a fold, as vertices.
vtkSmartPointer<vtkPolyData> makeFoldSamples(const TrustSlice& slice);

// The export for ParaView: measured lattice (vertices + edges) with point data
// "true_position", "error", "error_magnitude" and, when given, "corrected_position".
vtkSmartPointer<vtkPolyData> makeDistortionPolyData(
    const Snapshot& snapshot, const std::vector<Eigen::Vector3d>* corrected = nullptr);

}  // namespace fieldcal::ui
