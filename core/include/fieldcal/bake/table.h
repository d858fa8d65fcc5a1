/// \file
/// Baking: the calibration sampled on a regular grid in what a runtime loads
/// (docs/FORMATS.md "Baked tables"). Each format decides which space the grid is in and
/// what its values are:
/// - Covise (OpenCOVER's calib.asc): the grid is in TRUE space; each row holds the reading
///   whose correction is that grid point (f^-1, found by Newton's method) and G there;
/// - VrJuggler (VR Juggler 1.0 aFlock calibration.table): grid in reading space, step 1
///   unit of the file, values the corrected positions f(p);
/// - Mha (ITK/Slicer displacement field): grid in reading space, values f(p) - p.
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "fieldcal/bake/field.h"
#include "fieldcal/bake/grid.h"
#include "fieldcal/base/enum_names.h"
#include "fieldcal/io/calibration.h"

namespace fieldcal::bake {

/// The table formats.
enum class Format { Covise, VrJuggler, Mha };
/// The formats' names, in the order the messages list them.
inline constexpr NameTable<Format> kFormatNames[] = {
    {Format::Covise, "covise"}, {Format::VrJuggler, "vrjuggler"}, {Format::Mha, "mha"}};
/// "covise", "vrjuggler", "mha".
const char* formatName(Format format);
/// The format of a name written by formatName; nullopt for anything else.
std::optional<Format> parseFormat(std::string_view text);

/// VR Juggler 1.0's CalStruct holds at most 15 x 10 x 15 points (aFlock.h).
inline constexpr std::array<int, 3> kVrJugglerMaxDims = {15, 10, 15};
/// OpenCOVER refuses a calib.asc smaller than 3 x 3 x 3 (VRTracker::readInterpolationFile).
inline constexpr int kCoviseMinDim = 3;

/// A baked table, in the output frame.
struct Table {
  Format format = Format::Mha;
  Grid grid;  ///< Covise: true space; the others: reading space
  /// Per grid point: Covise the reading r with f(r) = grid point; VrJuggler f(p); Mha
  /// f(p) - p.
  std::vector<Eigen::Vector3d> values;
  /// Covise only: G at each row's reading (identity without an orientation model).
  std::vector<Eigen::Matrix3d> rotations;
  /// Grid points whose reading (the grid point, or for Covise the row's reading) lies
  /// outside the nodes' hull: they still hold the calibration's (extrapolated) correction.
  std::size_t outsideHull = 0;
};

/// The box a format's grid covers, in the output frame: the nodes' readings' bounds
/// (Calibration::boundsMin/Max) for VrJuggler and Mha, the bounds of the corrected nodes
/// (Calibration::nodeValues) for Covise, whose grid is in true space.
Box trustedBox(const Calibration& calibration, Format format, const Frame& frame);

/// The grid of `format` over `box` grown by `margin` (output units): from the grown box's
/// lower corner with `step`, except VrJuggler: integer corners (floor/ceil) and step 1,
/// which it requires (Error otherwise), and at most kVrJugglerMaxDims. Covise needs at
/// least kCoviseMinDim points per axis. Throws Error with the reason.
Grid formatGrid(Format format, const Box& box, double step, double margin);

/// Samples `field` on `grid` for `format` (see Table). Covise: throws Error naming the
/// grid point where f cannot be inverted (a fold, or a point the correction never
/// reaches).
Table bakeTable(Format format, const Grid& grid, const FrameField& field, unsigned threads = 0);

/// The reading r with f_out(r) = t, by Newton's method from t - (f_out(t) - t) with a
/// central-difference Jacobian; nullopt when it does not converge to |f_out(r) - t| <=
/// tolerance within 50 iterations.
std::optional<Eigen::Vector3d> invertAt(const FrameField& field, const Eigen::Vector3d& t, double tolerance);

}  // namespace fieldcal::bake
