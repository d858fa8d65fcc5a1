// VR Juggler 1.0's calibration.table (writers.h), as aFlock::initCorrectionTable loads it.
#include <string>

#include "fieldcal/bake/writers.h"
#include "fieldcal/base/io_util.h"

namespace fieldcal::bake {

std::string vrJugglerTable(const Table& table) {
  const Grid& g = table.grid;
  const Eigen::Vector3d lo = g.origin, hi = g.upper();
  std::string out;
  out.reserve(g.count() * 120 + 128);
  // xmin xmax ymin ymax zmin zmax: the reader makes (max - min + 1) points per axis.
  for (int a = 0; a < 3; ++a) {
    if (a) out += ' ';
    appendDouble(out, lo[a]);
    out += ' ';
    appendDouble(out, hi[a]);
  }
  out += '\n';
  // x outermost, z innermost; the first three numbers of a row are read and dropped.
  for (int i = 0; i < g.dims[0]; ++i)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int k = 0; k < g.dims[2]; ++k) {
        const Eigen::Vector3d p = g.point(i, j, k);
        const Eigen::Vector3d& v = table.values[g.index(i, j, k)];
        for (int a = 0; a < 3; ++a) {
          appendDouble(out, p[a]);
          out += ' ';
        }
        for (int a = 0; a < 3; ++a) {
          out += ' ';
          appendDouble(out, v[a]);
        }
        out += '\n';
      }
  return out;
}

}  // namespace fieldcal::bake
