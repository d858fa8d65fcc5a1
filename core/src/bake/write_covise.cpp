// OpenCOVER's calib.asc (writers.h), as VRTracker::readInterpolationFile loads it.
#include <string>

#include "fieldcal/bake/writers.h"
#include "fieldcal/base/io_util.h"

namespace fieldcal::bake {

std::string coviseCalibAsc(const Table& table, const std::string& comment) {
  const Grid& g = table.grid;
  std::string out;
  out.reserve(g.count() * 260 + 512);
  // Comment lines start with '%' (the reader skips them, and lines of 5 characters or less).
  std::size_t pos = 0;
  while (pos <= comment.size() && !comment.empty()) {
    const std::size_t nl = std::min(comment.find('\n', pos), comment.size());
    out += "% " + comment.substr(pos, nl - pos) + "\n";
    pos = nl + 1;
  }
  const Eigen::Vector3d lo = g.origin, hi = g.upper();
  out += "DIM " + std::to_string(g.dims[0]) + " " + std::to_string(g.dims[1]) + " " + std::to_string(g.dims[2]) + "\n";
  out += "MIN " + formatDouble(lo[0]) + " " + formatDouble(lo[1]) + " " + formatDouble(lo[2]) + "\n";
  out += "MAX " + formatDouble(hi[0]) + " " + formatDouble(hi[1]) + " " + formatDouble(hi[2]) + "\n";
  // The reader puts row (i, j, k) at the true point MIN + step * (i, ny-1-j, k).
  for (int i = 0; i < g.dims[0]; ++i)
    for (int jf = 0; jf < g.dims[1]; ++jf)
      for (int k = 0; k < g.dims[2]; ++k) {
        const int j = g.dims[1] - 1 - jf;
        const std::size_t n = g.index(i, j, k);
        out += std::to_string(i) + ' ' + std::to_string(jf) + ' ' + std::to_string(k);
        for (int a = 0; a < 3; ++a) {
          out += ' ';
          appendDouble(out, table.values[n][a]);
        }
        const Eigen::Matrix3d& m = table.rotations[n];
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) {
            out += ' ';
            appendDouble(out, m(r, c));
          }
        out += '\n';
      }
  return out;
}

}  // namespace fieldcal::bake
