#include "scene_builders.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkContourFilter.h>
#include <vtkPoints.h>

#include "fieldcal/base/rotation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

namespace fieldcal::ui {

namespace {

vtkIdType toId(std::size_t i) { return static_cast<vtkIdType>(i); }

vtkSmartPointer<vtkDoubleArray> makeArray(const char* name, int components, std::size_t n) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(toId(n));
  return a;
}

void appendVertices(vtkCellArray* verts, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const vtkIdType id = toId(i);
    verts->InsertNextCell(1, &id);
  }
}

void addVertices(vtkPolyData* pd, std::size_t n) {
  auto verts = vtkSmartPointer<vtkCellArray>::New();
  appendVertices(verts, n);
  pd->SetVerts(verts);
}

// `pd`'s points emptied for refilling, made (double) when it has none.
vtkPoints* reusedPoints(vtkPolyData* pd) {
  if (!pd->GetPoints()) {
    auto pts = vtkSmartPointer<vtkPoints>::New();
    pts->SetDataTypeToDouble();
    pd->SetPoints(pts);
  }
  pd->GetPoints()->Reset();
  return pd->GetPoints();
}

// A vtkPolyData without verts or lines answers GetVerts()/GetLines() with one shared
// empty array, which must never be filled: compare with a fresh one's.
bool isShared(vtkCellArray* cells) {
  static const vtkSmartPointer<vtkPolyData> fresh = vtkSmartPointer<vtkPolyData>::New();
  return cells == fresh->GetLines() || cells == fresh->GetVerts();
}

// `pd`'s line (or vertex) cells emptied for refilling, made when it has none.
vtkCellArray* reusedCells(vtkPolyData* pd, bool verts) {
  vtkCellArray* cells = verts ? pd->GetVerts() : pd->GetLines();
  if (!cells || isShared(cells)) {
    auto made = vtkSmartPointer<vtkCellArray>::New();
    if (verts) pd->SetVerts(made);
    else pd->SetLines(made);
    return made;
  }
  cells->Reset();
  return cells;
}

// What changed in a refilled `pd`, for the mapper to see.
void markRefilled(vtkPolyData* pd, vtkCellArray* cells) {
  pd->GetPoints()->Modified();
  cells->Modified();
  pd->Modified();
}

// Appends a 2-point line cell.
void addSegment(vtkPoints* pts, vtkCellArray* lines, const Eigen::Vector3d& a,
                const Eigen::Vector3d& b) {
  const vtkIdType ids[2] = {pts->InsertNextPoint(a.data()), pts->InsertNextPoint(b.data())};
  lines->InsertNextCell(2, ids);
}

// Dash pattern as (length factor, drawn) pairs.
std::vector<std::pair<double, bool>> pattern(DashStyle style) {
  switch (style) {
    case DashStyle::Dashed:
      return {{1.0, true}, {0.6, false}};
    case DashStyle::DashDot:
      return {{1.0, true}, {0.35, false}, {0.15, true}, {0.35, false}};
    case DashStyle::Solid:
      break;
  }
  return {{1.0, true}};
}

void appendDashed(vtkPoints* pts, vtkCellArray* lines, const std::vector<Eigen::Vector3d>& p,
                  DashStyle style, double dash) {
  if (p.size() < 2) return;
  if (style == DashStyle::Solid || !(dash > 0.0)) {
    std::vector<vtkIdType> ids;
    for (const auto& q : p) ids.push_back(pts->InsertNextPoint(q.data()));
    lines->InsertNextCell(toId(ids.size()), ids.data());
    return;
  }
  const auto pat = pattern(style);
  std::size_t element = 0;
  double left = pat[0].first * dash;  // remaining length of the current pattern element
  for (std::size_t s = 0; s + 1 < p.size(); ++s) {
    const Eigen::Vector3d a = p[s], b = p[s + 1];
    const double len = (b - a).norm();
    double t = 0.0;  // arc length consumed on this segment
    while (len - t > 1e-12) {
      const double step = std::min(left, len - t);
      if (pat[element].second) addSegment(pts, lines, a + (b - a) * (t / len), a + (b - a) * ((t + step) / len));
      t += step;
      left -= step;
      if (left <= 1e-12) {
        element = (element + 1) % pat.size();
        left = pat[element].first * dash;
      }
    }
  }
}

}  // namespace

vtkSmartPointer<vtkPolyData> makeLattice(const Snapshot& snapshot, LatticeSide side, double scale) {
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  for (const SnapshotNode& n : snapshot.nodes) {
    const Eigen::Vector3d p = (side == LatticeSide::Measured ? n.measPos : n.truePos) * scale;
    pts->InsertNextPoint(p.data());
  }
  pd->SetPoints(pts);
  addVertices(pd, snapshot.nodes.size());
  if (snapshot.hasLattice()) {
    std::map<std::array<int, 3>, std::size_t> index;
    for (std::size_t i = 0; i < snapshot.nodes.size(); ++i) index.emplace(*snapshot.nodes[i].ijk, i);
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    for (std::size_t i = 0; i < snapshot.nodes.size(); ++i) {
      const std::array<int, 3> c = *snapshot.nodes[i].ijk;
      for (int axis = 0; axis < 3; ++axis) {
        std::array<int, 3> nb = c;
        ++nb[static_cast<std::size_t>(axis)];
        auto it = index.find(nb);
        if (it == index.end()) continue;
        const vtkIdType ids[2] = {toId(i), toId(it->second)};
        lines->InsertNextCell(2, ids);
      }
    }
    pd->SetLines(lines);
  }
  return pd;
}

vtkSmartPointer<vtkPolyData> makeErrorVectors(const Snapshot& snapshot) {
  const std::size_t n = snapshot.nodes.size();
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  auto vec = makeArray("error", 3, n);
  auto mag = makeArray("error_magnitude", 1, n);
  for (std::size_t i = 0; i < n; ++i) {
    const SnapshotNode& node = snapshot.nodes[i];
    const Eigen::Vector3d e = node.truePos - node.measPos;
    pts->InsertNextPoint(node.measPos.data());
    vec->SetTuple(toId(i), e.data());
    mag->SetValue(toId(i), e.norm());
  }
  pd->SetPoints(pts);
  addVertices(pd, n);
  pd->GetPointData()->SetVectors(vec);
  pd->GetPointData()->SetScalars(mag);
  return pd;
}

std::vector<double> errorMagnitudes(const Snapshot& snapshot) {
  std::vector<double> out;
  out.reserve(snapshot.nodes.size());
  for (const SnapshotNode& n : snapshot.nodes) out.push_back((n.truePos - n.measPos).norm());
  return out;
}

vtkSmartPointer<vtkPolyData> makeDashedPolyline(const std::vector<Eigen::Vector3d>& points,
                                                DashStyle style, double dash) {
  return makePolylines({points}, style, dash);
}

vtkSmartPointer<vtkPolyData> makePolylines(const std::vector<std::vector<Eigen::Vector3d>>& lines,
                                           DashStyle style, double dash) {
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  fillPolylines(pd, lines, style, dash);
  return pd;
}

void fillPolylines(vtkPolyData* pd, const std::vector<std::vector<Eigen::Vector3d>>& lines, DashStyle style,
                   double dash) {
  vtkPoints* pts = reusedPoints(pd);
  vtkCellArray* cells = reusedCells(pd, false);
  for (const auto& line : lines) appendDashed(pts, cells, line, style, dash);
  markRefilled(pd, cells);
}

vtkSmartPointer<vtkPolyData> makePointSet(const std::vector<Eigen::Vector3d>& points) {
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  fillPointSet(pd, points);
  return pd;
}

void fillPointSet(vtkPolyData* pd, const std::vector<Eigen::Vector3d>& points) {
  vtkPoints* pts = reusedPoints(pd);
  for (const auto& p : points) pts->InsertNextPoint(p.data());
  vtkCellArray* verts = reusedCells(pd, true);
  appendVertices(verts, points.size());
  markRefilled(pd, verts);
}

vtkSmartPointer<vtkPolyData> makeRawTracks(const TrackSet& tracks, DashStyle style, double dash) {
  std::vector<std::vector<Eigen::Vector3d>> lines;
  for (const Track& t : tracks.tracks) {
    std::vector<Eigen::Vector3d> line;
    for (const TrackSample& s : t.samples) line.push_back(s.meas);
    lines.push_back(std::move(line));
  }
  return makePolylines(lines, style, dash);
}

std::vector<std::vector<Eigen::Vector3d>> trueTrackPoints(const TrackSet& tracks) {
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (const Track& t : tracks.tracks) {
    if (t.samples.empty()) continue;
    const int axis = t.axis;
    Eigen::Vector3d fixed = t.samples.front().truth;
    double lo = INFINITY, hi = -INFINITY;
    for (const TrackSample& s : t.samples) {
      const double v = std::isfinite(s.truth[axis]) ? s.truth[axis] : s.meas[axis];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    Eigen::Vector3d a = fixed, b = fixed;
    a[axis] = lo;
    b[axis] = hi;
    out.push_back({a, b});
  }
  return out;
}

vtkSmartPointer<vtkPolyData> makeTrueTrackLines(const TrackSet& tracks) {
  return makePolylines(trueTrackPoints(tracks), DashStyle::Solid, 0.0);
}

vtkSmartPointer<vtkPolyData> makeComparisonLinks(const Snapshot& a, const Snapshot& b,
                                                 const SnapshotComparison& comparison) {
  const double f = unitFactor(b.unit, a.unit);
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  auto diff = makeArray("difference", 1, comparison.pairs.size());
  vtkIdType c = 0;
  for (const auto& pair : comparison.pairs) {
    addSegment(pts, cells, a.nodes[pair.a].measPos, b.nodes[pair.b].measPos * f);
    diff->SetValue(c++, pair.distance);
  }
  pd->SetPoints(pts);
  pd->SetLines(cells);
  pd->GetCellData()->SetScalars(diff);
  return pd;
}

vtkSmartPointer<vtkPolyData> makeComparisonNodes(const Snapshot& a, const Snapshot& b,
                                                 const SnapshotComparison& comparison) {
  const double f = unitFactor(b.unit, a.unit);
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  auto diff = makeArray("difference", 1, comparison.pairs.size());
  vtkIdType c = 0;
  for (const auto& pair : comparison.pairs) {
    const Eigen::Vector3d p = b.nodes[pair.b].measPos * f;
    pts->InsertNextPoint(p.data());
    diff->SetValue(c++, pair.distance);
  }
  pd->SetPoints(pts);
  addVertices(pd, comparison.pairs.size());
  pd->GetPointData()->SetScalars(diff);
  return pd;
}

vtkSmartPointer<vtkPolyData> makeDistortionPolyData(const Snapshot& snapshot,
                                                    const std::vector<Eigen::Vector3d>* corrected) {
  auto pd = makeLattice(snapshot, LatticeSide::Measured);
  const std::size_t n = snapshot.nodes.size();
  auto truth = makeArray("true_position", 3, n);
  auto vec = makeArray("error", 3, n);
  auto mag = makeArray("error_magnitude", 1, n);
  for (std::size_t i = 0; i < n; ++i) {
    const SnapshotNode& node = snapshot.nodes[i];
    const Eigen::Vector3d e = node.truePos - node.measPos;
    truth->SetTuple(toId(i), node.truePos.data());
    vec->SetTuple(toId(i), e.data());
    mag->SetValue(toId(i), e.norm());
  }
  pd->GetPointData()->AddArray(truth);
  pd->GetPointData()->SetVectors(vec);
  pd->GetPointData()->SetScalars(mag);
  if (corrected && corrected->size() == n) {
    auto corr = makeArray("corrected_position", 3, n);
    for (std::size_t i = 0; i < n; ++i) corr->SetTuple(toId(i), (*corrected)[i].data());
    pd->GetPointData()->AddArray(corr);
  }
  return pd;
}

vtkSmartPointer<vtkPolyData> makeOrientationErrors(const Snapshot& snapshot, double maxLength) {
  std::vector<std::size_t> nodes;
  std::vector<Eigen::Vector3d> rotation;
  double largest = 0.0;
  for (std::size_t i = 0; i < snapshot.nodes.size(); ++i) {
    const SnapshotNode& n = snapshot.nodes[i];
    if (!n.measQuat || !n.trueQuat) continue;
    nodes.push_back(i);
    rotation.push_back(orientationError(*n.measQuat, *n.trueQuat));
    largest = std::max(largest, rotation.back().norm());
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  auto rv = makeArray("rotation_vector", 3, nodes.size());
  auto deg = makeArray("angle_deg", 1, nodes.size());
  auto glyph = makeArray("glyph", 3, nodes.size());
  auto index = makeArray("node", 1, nodes.size());
  const double scale = largest > 0.0 && maxLength > 0.0 ? maxLength / largest : 0.0;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    pts->InsertNextPoint(snapshot.nodes[nodes[k]].measPos.data());
    const Eigen::Vector3d& r = rotation[k];
    const Eigen::Vector3d g = r * scale;
    rv->SetTuple(toId(k), r.data());
    deg->SetValue(toId(k), r.norm() * (180.0 / 3.14159265358979323846));
    glyph->SetTuple(toId(k), g.data());
    index->SetValue(toId(k), static_cast<double>(nodes[k]));
  }
  pd->SetPoints(pts);
  addVertices(pd, nodes.size());
  pd->GetPointData()->AddArray(rv);
  pd->GetPointData()->AddArray(index);
  pd->GetPointData()->SetScalars(deg);
  pd->GetPointData()->SetVectors(glyph);
  return pd;
}

vtkSmartPointer<vtkPolyData> makeTrustSlicePolyData(const TrustSlice& slice) {
  const int nu = slice.spec.nu, nv = slice.spec.nv;
  const std::size_t n = std::size_t(std::max(nu, 0)) * std::size_t(std::max(nv, 0));
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  if (nu < 2 || nv < 2 || slice.estimatedError.size() != n || slice.outsideDistance.size() != n ||
      slice.jacobianDet.size() != n || slice.fold.size() != n)
    return pd;
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(toId(n));
  auto err = makeArray("estimated_error", 1, n);
  auto out = makeArray("outside_distance", 1, n);
  auto det = makeArray("jacobian_det", 1, n);
  auto fold = makeArray("fold", 1, n);
  for (int iv = 0; iv < nv; ++iv)
    for (int iu = 0; iu < nu; ++iu) {
      const std::size_t i = slice.index(iu, iv);
      const Eigen::Vector3d p = slice.point(iu, iv);
      pts->SetPoint(toId(i), p.data());
      err->SetValue(toId(i), slice.estimatedError[i]);
      out->SetValue(toId(i), slice.outsideDistance[i]);
      det->SetValue(toId(i), slice.jacobianDet[i]);
      fold->SetValue(toId(i), slice.fold[i] ? 1.0 : 0.0);
    }
  auto quads = vtkSmartPointer<vtkCellArray>::New();
  for (int iv = 0; iv + 1 < nv; ++iv)
    for (int iu = 0; iu + 1 < nu; ++iu) {
      const vtkIdType ids[4] = {toId(slice.index(iu, iv)), toId(slice.index(iu + 1, iv)),
                                toId(slice.index(iu + 1, iv + 1)), toId(slice.index(iu, iv + 1))};
      quads->InsertNextCell(4, ids);
    }
  pd->SetPoints(pts);
  pd->SetPolys(quads);
  pd->GetPointData()->AddArray(out);
  pd->GetPointData()->AddArray(det);
  pd->GetPointData()->AddArray(fold);
  pd->GetPointData()->SetScalars(err);
  return pd;
}

vtkSmartPointer<vtkPolyData> makeSliceContour(vtkPolyData* slice, const char* array, double value) {
  auto empty = vtkSmartPointer<vtkPolyData>::New();
  if (!slice || slice->GetNumberOfPoints() == 0 || !slice->GetPointData()->GetArray(array)) return empty;
  auto contour = vtkSmartPointer<vtkContourFilter>::New();
  contour->SetInputData(slice);
  contour->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, array);
  contour->SetValue(0, value);
  contour->ComputeScalarsOff();
  contour->Update();
  vtkSmartPointer<vtkPolyData> result = contour->GetOutput();
  return result ? result : empty;
}

vtkSmartPointer<vtkPolyData> makeFoldSamples(const TrustSlice& slice) {
  std::vector<Eigen::Vector3d> points;
  for (int iv = 0; iv < slice.spec.nv; ++iv)
    for (int iu = 0; iu < slice.spec.nu; ++iu) {
      const std::size_t i = slice.index(iu, iv);
      if (i < slice.fold.size() && slice.fold[i]) points.push_back(slice.point(iu, iv));
    }
  return makePointSet(points);
}

}  // namespace fieldcal::ui
