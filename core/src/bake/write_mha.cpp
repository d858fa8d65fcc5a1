// A MetaImage displacement field (writers.h): what ITK's MetaImageIO and VTK's
// vtkMetaImageReader read, and what 3D Slicer loads as a grid transform.
#include <cstdint>
#include <cstring>
#include <string>

#include "fieldcal/bake/writers.h"
#include "fieldcal/base/io_util.h"

namespace fieldcal::bake {

namespace {
std::string triple(const Eigen::Vector3d& v) {
  return formatDouble(v[0]) + " " + formatDouble(v[1]) + " " + formatDouble(v[2]);
}

void appendLittleEndian(std::string& out, double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  for (int b = 0; b < 8; ++b) out += char((bits >> (8 * b)) & 0xff);
}
}  // namespace

std::string metaImage(const Table& table) {
  const Grid& g = table.grid;
  std::string out;
  out += "ObjectType = Image\n";
  out += "NDims = 3\n";
  out += "BinaryData = True\n";
  out += "BinaryDataByteOrderMSB = False\n";
  out += "CompressedData = False\n";
  out += "TransformMatrix = 1 0 0 0 1 0 0 0 1\n";
  out += "Offset = " + triple(g.origin) + "\n";
  out += "CenterOfRotation = 0 0 0\n";
  out += "ElementSpacing = " + triple(Eigen::Vector3d::Constant(g.step)) + "\n";
  out += "DimSize = " + std::to_string(g.dims[0]) + " " + std::to_string(g.dims[1]) + " " +
         std::to_string(g.dims[2]) + "\n";
  out += "ElementNumberOfChannels = 3\n";
  out += "ElementType = MET_DOUBLE\n";
  out += "ElementDataFile = LOCAL\n";
  out.reserve(out.size() + g.count() * 24);
  for (const auto& v : table.values)
    for (int a = 0; a < 3; ++a) appendLittleEndian(out, v[a]);
  return out;
}

}  // namespace fieldcal::bake
