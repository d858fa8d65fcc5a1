#include "message_correction.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <Eigen/Geometry>

#include "fieldcal/runtime/reading_checks.h"
#include "wire.h"

namespace fieldcal::serve {

ActiveCalibration::ActiveCalibration(const Calibration& cal, std::string path)
    : unit(cal.unit), corrector(cal.model), trust(corrector), file(std::move(path)) {}

bool isPoseType(const std::string& type) { return type == "TRANSFORM" || type == "POSITION" || type == "TDATA"; }

MessageCorrector::MessageCorrector(Unit wireUnit, std::string flagSuffix)
    : wireUnit_(wireUnit), suffix_(std::move(flagSuffix)) {}

std::string MessageCorrector::flaggedName(const std::string& name) const {
  const std::size_t keep = suffix_.size() >= kDeviceNameSize ? 0 : kDeviceNameSize - suffix_.size();
  return name.substr(0, keep) + suffix_;
}

namespace {
// What goes back on the wire is float32: a finite double beyond its range would become
// infinity there, so a correction is forwarded only when every value fits.
bool fitsFloat(double v) { return std::isfinite(v) && std::abs(v) <= double(std::numeric_limits<float>::max()); }

std::string refusal(const ReadingCheck& c) { return readingProblemText(c.problem); }

// The trust of a corrected reading; the outside distance back in wire units.
void setFlag(const ReadingQuality& q, double toCal, ReadingFlag& flag) {
  flag.untrusted = !q.trusted();
  flag.outside = q.outsideDistance / toCal;
  flag.fold = q.fold;
}
}  // namespace

// TRANSFORM matrix (also a TDATA element's): the position as Corrector::correctPose, the
// 3x3 as R' = G(p) R with G(p) the field's rotation at p (correctPose of the identity), so
// a matrix that is not exactly orthonormal is not re-orthonormalised. The reading passes
// the same checks as in `correct` and the C API (reading_checks.h, in the calibration's
// units), and the result must be finite in float32; otherwise the reason is returned.
std::string MessageCorrector::correctMatrix(unsigned char* m, const ActiveCalibration& cal, ReadingFlag& flag) const {
  const double toCal = unitFactor(wireUnit_, cal.unit);
  float f[12];
  for (int i = 0; i < 12; ++i) {
    f[i] = getFloat(m + 4 * i);
    if (!std::isfinite(f[i])) return i < 9 ? "rotation matrix is not finite" : "position is not finite";
  }
  const double p[3] = {double(f[9]) * toCal, double(f[10]) * toCal, double(f[11]) * toCal};
  if (const ReadingCheck c = checkPosition(p, cal.unit); !c) return refusal(c);
  const double identity[4] = {1, 0, 0, 0};
  double out[3], g[4];
  cal.corrector.correctPose(p, identity, out, g);
  if (const ReadingCheck c = checkCorrected(out, 3); !c) return refusal(c);
  if (const ReadingCheck c = checkCorrected(g, 4); !c) return refusal(c);
  const Eigen::Matrix3d G = Eigen::Quaterniond(g[0], g[1], g[2], g[3]).normalized().toRotationMatrix();
  Eigen::Matrix3d R;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) R(r, c) = f[3 * c + r];
  const Eigen::Matrix3d Rc = G * R;
  for (int k = 0; k < 9; ++k)
    if (!fitsFloat(Rc(k % 3, k / 3))) return "the corrected rotation matrix does not fit in float32";
  for (int k = 0; k < 3; ++k)
    if (!fitsFloat(out[k] / toCal)) return "the corrected position does not fit in float32";
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) putFloat(m + 4 * (3 * c + r), float(Rc(r, c)));
  for (int k = 0; k < 3; ++k) putFloat(m + 4 * (9 + k), float(out[k] / toCal));
  setFlag(cal.trust.assess(p), toCal, flag);
  return {};
}

// POSITION: x,y,z then the quaternion as ox,oy,oz,w (OpenIGTLink's order; 3 components
// mean w = sqrt(1 - |v|^2) >= 0). The orientation is corrected as `correct` does: G(p) q.
std::string MessageCorrector::correctPosition(unsigned char* body, std::size_t size, const ActiveCalibration& cal,
                                              ReadingFlag& flag) const {
  const double toCal = unitFactor(wireUnit_, cal.unit);
  const std::size_t n = size / 4;
  float f[7];
  for (std::size_t i = 0; i < n; ++i) f[i] = getFloat(body + 4 * i);
  const double p[3] = {double(f[0]) * toCal, double(f[1]) * toCal, double(f[2]) * toCal};
  double out[3], q[4] = {1, 0, 0, 0}, qo[4];
  if (n >= 6) {
    q[1] = f[3];
    q[2] = f[4];
    q[3] = f[5];
    q[0] = n == 7 ? double(f[6]) : std::sqrt(std::max(0.0, 1.0 - q[1] * q[1] - q[2] * q[2] - q[3] * q[3]));
    if (const ReadingCheck c = checkPose(p, q, cal.unit); !c) return refusal(c);
    cal.corrector.correctPose(p, q, out, qo);
    if (const ReadingCheck c = checkCorrected(qo, 4); !c) return refusal(c);
    if (n == 6 && qo[0] < 0)  // w is implied non-negative: send the same rotation as -q
      for (double& c : qo) c = -c;
  } else {
    if (const ReadingCheck c = checkPosition(p, cal.unit); !c) return refusal(c);
    cal.corrector.correct(p, out);
  }
  if (const ReadingCheck c = checkCorrected(out, 3); !c) return refusal(c);
  for (int k = 0; k < 3; ++k)
    if (!fitsFloat(out[k] / toCal)) return "the corrected position does not fit in float32";
  // The quaternion is unit length (the corrector normalises it): it always fits.
  if (n >= 6) {
    for (int k = 1; k <= 3; ++k) putFloat(body + 4 * (2 + k), float(qo[k]));  // f[3..5]
    if (n == 7) putFloat(body + 4 * 6, float(qo[0]));                         // f[6]
  }
  for (int k = 0; k < 3; ++k) putFloat(body + 4 * k, float(out[k] / toCal));
  setFlag(cal.trust.assess(p), toCal, flag);
  return {};
}

CorrectionResult MessageCorrector::correct(std::string& message, const Header& h, const ActiveCalibration& cal) const {
  CorrectionResult res;
  auto* raw = reinterpret_cast<unsigned char*>(message.data());
  if (h.version != 1 && h.version != 2) {
    res.reason = "header version " + std::to_string(h.version) + " (versions 1 and 2 are corrected)";
    return res;
  }
  unsigned char* whole = raw + kHeaderSize;
  const std::size_t wholeSize = message.size() - kHeaderSize;
  if (bodyCrc(whole, wholeSize) != h.crc) {
    res.reason = "bad CRC";
    return res;
  }
  // Version 2 (OpenIGTLink 3): extended header (its size first, then the metadata
  // header's size and the metadata's size), content, metadata header, metadata (wire.h).
  unsigned char* body = whole;
  std::size_t size = wholeSize;
  if (h.version == 2) {
    auto be = [&](std::size_t at, int bytes) {
      std::uint64_t v = 0;
      for (int i = 0; i < bytes; ++i) v = (v << 8) | whole[at + std::size_t(i)];
      return v;
    };
    if (wholeSize < kExtendedHeaderMinSize) {
      res.reason = "version 2 body shorter than its extended header";
      return res;
    }
    const std::uint64_t ext = be(0, 2), metaHeader = be(2, 2), meta = be(4, 4);
    if (ext < kExtendedHeaderMinSize || ext + metaHeader + meta > wholeSize) {
      res.reason = "version 2 extended header does not fit the body";
      return res;
    }
    body = whole + ext;
    size = wholeSize - std::size_t(ext + metaHeader + meta);
  }
  if (h.type == "TRANSFORM" || h.type == "POSITION") {  // one reading, named in the header
    const bool matrix = h.type == "TRANSFORM";
    if (matrix && size != kTransformSize) {
      res.reason = "TRANSFORM body of " + std::to_string(size) + " bytes (expected " +
                   std::to_string(kTransformSize) + ")";
      return res;
    }
    if (!matrix && size != kPositionOnlySize && size != kPositionQuat3Size && size != kPositionSize) {
      res.reason = "POSITION body of " + std::to_string(size) + " bytes (expected " +
                   std::to_string(kPositionOnlySize) + ", " + std::to_string(kPositionQuat3Size) + " or " +
                   std::to_string(kPositionSize) + ")";
      return res;
    }
    ReadingFlag flag;
    flag.device = h.device;
    if (const std::string why = matrix ? correctMatrix(body, cal, flag) : correctPosition(body, size, cal, flag);
        !why.empty()) {
      res.reason = why;
      return res;
    }
    if (flag.untrusted && !suffix_.empty()) putName(raw + kDeviceNameOffset, kDeviceNameSize, flaggedName(h.device));
    res.flags.push_back(flag);
  } else if (h.type == "TDATA") {
    if (size % kTdataElementSize != 0) {
      res.reason = "TDATA body of " + std::to_string(size) + " bytes (not a multiple of " +
                   std::to_string(kTdataElementSize) + ")";
      return res;
    }
    for (std::size_t e = 0; e < size / kTdataElementSize; ++e) {
      unsigned char* el = body + e * kTdataElementSize;
      ReadingFlag flag;
      flag.device = getName(el, kDeviceNameSize);
      if (const std::string why = correctMatrix(el + kTdataMatrixOffset, cal, flag); !why.empty()) {
        res.reason = why + " in element '" + flag.device + "'";
        res.flags.clear();
        return res;  // the message is refused whole (the caller drops it)
      }
      if (flag.untrusted && !suffix_.empty()) putName(el, kDeviceNameSize, flaggedName(flag.device));
      res.flags.push_back(flag);
    }
  } else {
    res.reason = "not a pose type";
    return res;
  }
  refreshCrc(message);
  res.ok = true;
  return res;
}

}  // namespace fieldcal::serve
