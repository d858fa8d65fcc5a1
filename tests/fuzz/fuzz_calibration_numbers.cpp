// libFuzzer harness: mutates the NUMBERS of a valid calibration, not its bytes (issue 16).
// Input: a calibration's JSON text, a NUL byte, then a mutation program: groups of 4 bytes
// (operation, number index high, low, argument). The i-th number of the text is multiplied
// by a factor (1e300, 50, -1, 0, 1 +- 1e-12 .. 1e-6, ...), set to a value, or swapped with
// another number. The original must load (else the input is skipped). The mutated text must
// then be refused (InputError), or correct a fixed set of probe readings inside the original's
// bounds to within 1e-3 of the scale (the box diagonal) of the original's corrections, and
// rotate probe orientations to within 1e-4 rad. Anything else aborts.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "fieldcal/base/errors.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"

#include <Eigen/Geometry>

namespace {

struct Token {
  std::size_t begin, end;
};

// The numbers of a JSON text (outside strings).
std::vector<Token> numberTokens(std::string_view t) {
  std::vector<Token> out;
  bool inString = false, escape = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (inString) {
      if (escape) escape = false;
      else if (c == '\\') escape = true;
      else if (c == '"') inString = false;
      continue;
    }
    if (c == '"') {
      inString = true;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      std::size_t j = i;
      while (j < t.size() && (std::strchr("+-.eE", t[j]) || (t[j] >= '0' && t[j] <= '9'))) ++j;
      out.push_back({i, j});
      i = j - 1;
    }
  }
  return out;
}

std::string show(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

constexpr double kFactors[] = {1e300, 1e-300, 1e30, 1e-30, 50, -1, 0, 2, 0.5, -50,
                               1 + 1e-12, 1 - 1e-12, 1 + 1e-9, 1 - 1e-9, 1 + 1e-6, 1 - 1e-6, 1 + 1e-3, 1e10};
constexpr double kValues[] = {0, 1, -1, 1e307, -1e307, 1e-307, 2000, 1e30, 1e300, 3, 0.5, 100};

double factor(std::uint8_t a) { return kFactors[a % (sizeof kFactors / sizeof kFactors[0])]; }
double value(std::uint8_t a) { return kValues[a % (sizeof kValues / sizeof kValues[0])]; }

// Applies the program to `text`; returns the mutated text.
std::string mutate(std::string text, const std::uint8_t* p, std::size_t size) {
  for (std::size_t at = 0; at + 4 <= size && at < 4 * 16; at += 4) {
    std::vector<Token> toks = numberTokens(text);
    if (toks.empty()) break;
    const std::size_t i = ((std::size_t(p[at + 1]) << 8) | p[at + 2]) % toks.size();
    const std::uint8_t op = p[at] % 3, arg = p[at + 3];
    const std::string old = text.substr(toks[i].begin, toks[i].end - toks[i].begin);
    const double v = std::strtod(old.c_str(), nullptr);
    if (op == 2) {  // swap with another number
      const std::size_t k = (i + 1 + arg) % toks.size();
      if (k == i) continue;
      const std::size_t a = std::min(i, k), b = std::max(i, k);
      const std::string ta = text.substr(toks[a].begin, toks[a].end - toks[a].begin);
      const std::string tb = text.substr(toks[b].begin, toks[b].end - toks[b].begin);
      text.replace(toks[b].begin, tb.size(), ta);  // the later one first: offsets stay valid
      text.replace(toks[a].begin, ta.size(), tb);
      continue;
    }
    const double nv = op == 0 ? v * factor(arg) : value(arg);
    if (!std::isfinite(nv)) continue;
    // An integer stays an integer where it was one (node_count, version, indices).
    const bool integer = old.find_first_of(".eE") == std::string::npos;
    std::string repl = integer && std::abs(nv) < 9e15 && nv == std::floor(nv) ? std::to_string(static_cast<long long>(nv)) : show(nv);
    text.replace(toks[i].begin, toks[i].end - toks[i].begin, repl);
  }
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = all.find('\0');
  if (nul == std::string_view::npos) return 0;
  const std::string base(all.substr(0, nul));
  fieldcal::Calibration original;
  try {
    original = fieldcal::parseCalibration(base, "base.json");
  } catch (const fieldcal::InputError&) {
    return 0;  // not a valid base: nothing to compare against
  }
  const std::string text = mutate(base, data + nul + 1, size - nul - 1);
  fieldcal::Calibration altered;
  try {
    altered = fieldcal::parseCalibration(text, "mutated.json");
  } catch (const fieldcal::InputError&) {
    return 0;  // refused: fine
  }
  // Accepted: every probe inside the original's bounds must correct as the original does.
  const Eigen::Vector3d lo = original.boundsMin, hi = original.boundsMax;
  const double scale = std::max(1.0, (hi - lo).norm());
  fieldcal::Corrector a(original.model), b(altered.model);
  const bool rotations = original.model.orientation.has_value() && altered.model.orientation.has_value();
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j)
      for (int k = 0; k <= 4; ++k) {
        const Eigen::Vector3d t(i / 4.0, j / 4.0, k / 4.0);
        const Eigen::Vector3d p = lo + (hi - lo).cwiseProduct(t);
        const Eigen::Vector3d pa = a.correct(p), pb = b.correct(p);
        const double err = (pa - pb).norm();
        if (!pb.allFinite() || !(err <= 1e-3 * scale)) {
          std::fprintf(stderr, "accepted a mutated calibration whose correction at (%g, %g, %g) is off by %g (scale %g)\n",
                       p.x(), p.y(), p.z(), err, scale);
          std::abort();
        }
        if (rotations) {
          const Eigen::Quaterniond q = Eigen::Quaterniond(0.9, 0.1, -0.3, 0.2).normalized();
          const double in[4] = {q.w(), q.x(), q.y(), q.z()};
          double outA[4], outB[4], pos[3];
          a.correctPose(p.data(), in, pos, outA);
          b.correctPose(p.data(), in, pos, outB);
          const Eigen::Quaterniond qa(outA[0], outA[1], outA[2], outA[3]), qb(outB[0], outB[1], outB[2], outB[3]);
          const double ang = qa.angularDistance(qb);
          if (!(ang <= 1e-4)) {
            std::fprintf(stderr, "accepted a mutated calibration whose rotation at (%g, %g, %g) is off by %g rad\n",
                         p.x(), p.y(), p.z(), ang);
            std::abort();
          }
        }
      }
  return 0;
}
