/// \file
/// The bytes of each baked format (docs/FORMATS.md "Baked tables"). Numbers are written
/// with formatDouble (shortest text that reads back as the same double).
#pragma once

#include <string>

#include "fieldcal/bake/table.h"

namespace fieldcal::bake {

/// OpenCOVER's calib.asc: '%' comment lines (each of `comment`'s lines), DIM, MIN, MAX,
/// then one row "i j k  x y z  m00 m01 m02 m10 m11 m12 m20 m21 m22" per point, j counted
/// from MAX down (OpenCOVER's index (ny-1-j)), the rotation row-major.
std::string coviseCalibAsc(const Table& table, const std::string& comment);

/// VR Juggler 1.0's calibration.table: "xmin xmax ymin ymax zmin zmax", then per point
/// (x outermost, z innermost) "x y z  cx cy cz". No comments (the reader has none).
std::string vrJugglerTable(const Table& table);

/// A MetaImage (.mha) displacement field: text header, then the vectors as little-endian
/// doubles, x fastest, the three components of each point together.
std::string metaImage(const Table& table);

}  // namespace fieldcal::bake
