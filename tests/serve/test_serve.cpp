// fieldcal-cli serve end to end, all on 127.0.0.1 with free ports: a fake tracker server
// and fake viewers written with the OpenIGTLink library around the real binary. The
// ground truth for every corrected value is the real `fieldcal-cli correct` run on the
// float32 values that went on the wire.
//
// Tolerances (float32 on the wire):
// - positions and POSITION quaternions: within 1 float32 ulp of the reference rounded to
//   float32 (serve and `correct` compute the same doubles from the same inputs);
// - TRANSFORM / TDATA 3x3: within 1e-6 of the reference rotation matrix (about 8 ulp at
//   1.0): the reference goes through a quaternion of the float32 matrix sent, serve
//   computes G(p) R on the matrix itself (docs/USER_GUIDE.md).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>

#include <Eigen/Geometry>
#include <igtlImageMessage.h>
#include <igtlStatusMessage.h>
#include <igtlStringMessage.h>
#include <igtl_util.h>

#include "igtl_fakes.h"

using namespace serve_test;
using namespace std::chrono_literals;

namespace {

// SERVE_TEST_CLI overrides the binary under test (e.g. one built with a sanitizer).
const std::string kCli = std::getenv("SERVE_TEST_CLI") ? std::getenv("SERVE_TEST_CLI") : FIELDCAL_CLI;
const std::string kWork = SERVE_WORK_DIR;

// A work directory with calibrations: A (simulate ac seed 1, fitted with orientations)
// and B (dc seed 2), both in cm.
struct Work {
  std::string dir, calA, calB;
  explicit Work(const std::string& name) {
    ::mkdir(kWork.c_str(), 0755);
    dir = kWork + "/" + name;
    run({"/bin/rm", "-rf", dir});
    ::mkdir(dir.c_str(), 0755);
    calA = make("a", "ac", "1");
    calB = make("b", "dc", "2");
  }
  std::string make(const std::string& tag, const std::string& profile, const std::string& seed) {
    const std::string sim = dir + "/sim-" + tag, cal = dir + "/cal-" + tag + ".json";
    EXPECT_EQ(run({kCli, "simulate", "--profile", profile, "--seed", seed, "-o", sim}), 0);
    EXPECT_EQ(run({kCli, "fit", sim + "/snapshot.csv", "-o", cal}), 0);
    return cal;
  }
  std::string path(const std::string& f) const { return dir + "/" + f; }
};

struct Reading {
  double p[3];
  double q[4];  // w,x,y,z
};
struct Reference {
  double p[3];
  double q[4];
  double outside = 0, det = 1;
  bool fold = false;
  bool untrusted() const { return outside > 0 || fold; }
};

// `fieldcal-cli correct CAL IN.csv` (x,y,z,qw,qx,qy,qz, %.17g: the exact float32 values).
std::vector<Reference> referenceCorrect(const Work& w, const std::string& cal, const std::vector<Reading>& in,
                                        const std::string& unit, const std::string& tag, bool quality = false) {
  std::ostringstream csv;
  csv << "# units: " << unit << "\nx,y,z,qw,qx,qy,qz\n";
  char buf[400];
  for (const Reading& r : in) {
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", r.p[0], r.p[1], r.p[2], r.q[0],
                  r.q[1], r.q[2], r.q[3]);
    csv << buf;
  }
  const std::string inPath = w.path(tag + "-in.csv"), outPath = w.path(tag + "-out.csv");
  writeText(inPath, csv.str());
  std::vector<std::string> argv = {kCli, "correct", cal, inPath, "-o", outPath};
  if (quality) argv.push_back("--quality");
  EXPECT_EQ(run(argv, "/dev/null", w.path(tag + "-correct.err")), 0) << readText(w.path(tag + "-correct.err"));
  std::vector<Reference> out;
  std::istringstream lines(readText(outPath));
  std::string line;
  bool header = true;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    Reference r;
    double v[10] = {};
    std::istringstream f(line);
    std::string cell;
    for (int k = 0; k < 10 && std::getline(f, cell, ','); ++k) v[k] = std::stod(cell);
    for (int k = 0; k < 3; ++k) r.p[k] = v[k];
    for (int k = 0; k < 4; ++k) r.q[k] = v[3 + k];
    r.outside = v[7];
    r.det = v[8];
    r.fold = v[9] != 0;
    out.push_back(r);
  }
  EXPECT_EQ(out.size(), in.size());
  return out;
}

// Distance in float32 ulps.
long ulps(float a, float b) {
  if (a == b) return 0;
  if (std::isnan(a) || std::isnan(b)) return 1L << 40;
  long n = 0;
  float x = std::min(a, b), y = std::max(a, b);
  while (x < y && n < 1000000) {
    x = std::nextafter(x, y);
    ++n;
  }
  return n;
}

Eigen::Matrix3d rotationOf(const float m[12]) {
  Eigen::Matrix3d R;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) R(r, c) = m[3 * c + r];
  return R;
}

// The reading a float32 matrix on the wire stands for: its translation and the
// quaternion of its 3x3 (for the reference CSV).
Reading readingOf(const float m[12]) {
  Reading r;
  for (int k = 0; k < 3; ++k) r.p[k] = m[9 + k];
  Eigen::Quaterniond q(rotationOf(m));
  q.normalize();
  r.q[0] = q.w();
  r.q[1] = q.x();
  r.q[2] = q.y();
  r.q[3] = q.z();
  return r;
}

struct Deviation {
  long posUlps = 0;
  double rot = 0;
  long quatUlps = 0;
  void matrix(const float got[12], const Reference& ref) {
    for (int k = 0; k < 3; ++k) posUlps = std::max(posUlps, ulps(got[9 + k], float(ref.p[k])));
    const Eigen::Matrix3d Rref = Eigen::Quaterniond(ref.q[0], ref.q[1], ref.q[2], ref.q[3]).toRotationMatrix();
    rot = std::max(rot, (rotationOf(got) - Rref).cwiseAbs().maxCoeff());
  }
};

Reading randomReading(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> x(100, 2000), y(300, 2000), z(100, 2000), u(-1, 1);
  Reading r;
  r.p[0] = x(rng) * scale;
  r.p[1] = y(rng) * scale;
  r.p[2] = z(rng) * scale;
  Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  q.normalize();
  r.q[0] = q.w();
  r.q[1] = q.x();
  r.q[2] = q.y();
  r.q[3] = q.z();
  return r;
}

// A tracker, serve connected to it, and one viewer connected to serve.
struct Chain {
  FakeTracker tracker;
  std::unique_ptr<ServeProcess> serve;
  explicit Chain(const Work& w, std::vector<std::string> args, bool readClients = false)
      : tracker(0, readClients) {
    args.insert(args.end(), {"--connect", "127.0.0.1:" + std::to_string(tracker.port()), "--listen", "0"});
    serve = std::make_unique<ServeProcess>(kCli, args, w.path("serve.log"));
    EXPECT_GT(serve->port(), 0) << serve->log();
    EXPECT_TRUE(tracker.waitClients(1, 10s)) << serve->log();
  }
  std::unique_ptr<FakeViewer> viewer(int n = 1) {
    auto v = std::make_unique<FakeViewer>(serve->port());
    EXPECT_TRUE(v->connected());
    EXPECT_TRUE(serve->waitLog(" connected (", 10s, n)) << serve->log();
    return v;
  }
};

std::vector<Raw> ofType(const std::vector<Raw>& all, const std::string& type) {
  std::vector<Raw> out;
  for (const Raw& r : all)
    if (r.type() == type) out.push_back(r);
  return out;
}

void printMatrix(const char* what, const float m[12]) {
  std::printf("    %s t=(%.6g, %.6g, %.6g) R=[%.7f %.7f %.7f; %.7f %.7f %.7f; %.7f %.7f %.7f]\n", what, m[9], m[10],
              m[11], m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]);
}

// Sends TRANSFORM, POSITION (7 and 3 values) and TDATA (4 tools) readings in `unit` and
// checks every received value against `fieldcal-cli correct`.
void checkCorrection(const std::string& name, const std::string& unit, double scale) {
  Work w(name);
  std::vector<std::string> args = {w.calA};
  if (unit != "mm") args.insert(args.end(), {"--units", unit});
  Chain chain(w, args);
  auto viewer = chain.viewer();
  std::mt19937 rng(7);
  std::vector<std::string> sent;
  const int nT = 40, nP = 20, nP3 = 10, nD = 10;
  std::vector<Reading> tdTools;
  for (int i = 0; i < nT; ++i) {
    Reading r = randomReading(rng, scale);
    sent.push_back(transformMessage("Tool" + std::to_string(i % 4), 1000u + unsigned(i), 77u * unsigned(i), r.p, r.q));
  }
  for (int i = 0; i < nP; ++i) {
    Reading r = randomReading(rng, scale);
    sent.push_back(positionMessage("Pointer", 2000u + unsigned(i), 5u, r.p, r.q, true));
  }
  for (int i = 0; i < nP3; ++i) {
    Reading r = randomReading(rng, scale);
    sent.push_back(positionMessage("Dot", 2500u + unsigned(i), 5u, r.p, r.q, false));
  }
  for (int i = 0; i < nD; ++i) {
    std::vector<Tool> tools;
    for (int t = 0; t < 4; ++t) {
      Reading r = randomReading(rng, scale);
      Tool tool{"Stylus" + std::to_string(t), {r.p[0], r.p[1], r.p[2]}, {r.q[0], r.q[1], r.q[2], r.q[3]}};
      tools.push_back(tool);
    }
    sent.push_back(tdataMessage("Tracker", 3000u + unsigned(i), 9u, tools));
  }
  for (const std::string& m : sent) ASSERT_EQ(chain.tracker.send(m), 1u);
  const std::size_t poses = sent.size();
  // Every pose arrives (plus, possibly, trust STATUS messages).
  const auto until = Clock::now() + 15s;
  while (Clock::now() < until) {
    auto got = viewer->messages();
    if (got.size() - ofType(got, "STATUS").size() >= poses) break;
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(chain.serve->stop(), 0);
  viewer->join();
  std::vector<Raw> got = viewer->messages();
  std::vector<Raw> poseMsgs;
  for (const Raw& r : got)
    if (r.type() != "STATUS") poseMsgs.push_back(r);
  ASSERT_EQ(poseMsgs.size(), poses) << chain.serve->log();

  // What went on the wire, as the library decodes it, and the reference corrections.
  std::vector<Reading> matrixIn, posIn, pos3In;
  for (std::size_t i = 0; i < poses; ++i) {
    Raw s{sent[i], {}};
    if (s.type() == "TRANSFORM") {
      float m[12];
      ASSERT_TRUE(decodeTransform(s, m));
      matrixIn.push_back(readingOf(m));
    } else if (s.type() == "POSITION") {
      float p[3], q[4];
      ASSERT_TRUE(decodePosition(s, p, q));
      Reading r{{p[0], p[1], p[2]}, {q[3], q[0], q[1], q[2]}};
      if (s.bytes.size() == 58 + 28) posIn.push_back(r);
      else {
        r.q[0] = 1;
        r.q[1] = r.q[2] = r.q[3] = 0;
        pos3In.push_back(r);
      }
    } else {
      std::vector<std::pair<std::string, std::vector<float>>> el;
      ASSERT_TRUE(decodeTdata(s, el));
      for (auto& e : el) matrixIn.push_back(readingOf(e.second.data()));
    }
  }
  const auto matrixRef = referenceCorrect(w, w.calA, matrixIn, unit, "matrix");
  const auto posRef = referenceCorrect(w, w.calA, posIn, unit, "position");
  const auto pos3Ref = referenceCorrect(w, w.calA, pos3In, unit, "position3");

  Deviation dev;
  long posQuatUlps = 0, posPosUlps = 0;
  std::size_t mi = 0, pi = 0, p3i = 0;
  std::printf("serve.%s: %zu poses sent through serve (units %s), compared with fieldcal-cli correct:\n", name.c_str(),
              poses, unit.c_str());
  for (std::size_t i = 0; i < poses; ++i) {
    const Raw s{sent[i], {}};
    const Raw& r = poseMsgs[i];
    EXPECT_EQ(r.type(), s.type()) << i;
    EXPECT_EQ(r.device(), s.device()) << i;
    EXPECT_EQ(r.timestamp(), s.timestamp()) << i;
    EXPECT_TRUE(r.crcOk()) << i;
    EXPECT_EQ(r.bytes.size(), s.bytes.size()) << i;
    if (s.type() == "TRANSFORM") {
      float m[12], in[12];
      ASSERT_TRUE(decodeTransform(r, m));
      decodeTransform(s, in);
      if (mi < 2) {
        std::printf("  TRANSFORM '%s' ts %llu\n", r.device().c_str(), static_cast<unsigned long long>(r.timestamp()));
        printMatrix("sent    ", in);
        printMatrix("received", m);
        const Reference& ref = matrixRef[mi];
        std::printf("    correct: x,y,z=(%.9g, %.9g, %.9g) q=(%.9f, %.9f, %.9f, %.9f)\n", ref.p[0], ref.p[1], ref.p[2],
                    ref.q[0], ref.q[1], ref.q[2], ref.q[3]);
      }
      dev.matrix(m, matrixRef[mi++]);
    } else if (s.type() == "POSITION") {
      float p[3], q[4];
      ASSERT_TRUE(decodePosition(r, p, q));
      const bool full = s.bytes.size() == 58 + 28;
      const Reference& ref = full ? posRef[pi++] : pos3Ref[p3i++];
      for (int k = 0; k < 3; ++k) posPosUlps = std::max(posPosUlps, ulps(p[k], float(ref.p[k])));
      if (full) {
        const float want[4] = {float(ref.q[1]), float(ref.q[2]), float(ref.q[3]), float(ref.q[0])};
        for (int k = 0; k < 4; ++k) posQuatUlps = std::max(posQuatUlps, ulps(q[k], want[k]));
        if (pi == 1)
          std::printf("  POSITION '%s': received (%.9g, %.9g, %.9g) q(x,y,z,w)=(%.9f, %.9f, %.9f, %.9f); correct "
                      "(%.9g, %.9g, %.9g) (%.9f, %.9f, %.9f, %.9f)\n",
                      r.device().c_str(), p[0], p[1], p[2], q[0], q[1], q[2], q[3], ref.p[0], ref.p[1], ref.p[2],
                      ref.q[1], ref.q[2], ref.q[3], ref.q[0]);
      }
    } else {
      std::vector<std::pair<std::string, std::vector<float>>> el, elIn;
      ASSERT_TRUE(decodeTdata(r, el));
      decodeTdata(s, elIn);
      ASSERT_EQ(el.size(), elIn.size());
      for (std::size_t e = 0; e < el.size(); ++e) {
        EXPECT_EQ(el[e].first, elIn[e].first);
        dev.matrix(el[e].second.data(), matrixRef[mi++]);
      }
    }
  }
  std::printf("  max deviation from correct: TRANSFORM/TDATA position %ld ulp, 3x3 %.3g; POSITION position %ld ulp, "
              "quaternion %ld ulp\n",
              dev.posUlps, dev.rot, posPosUlps, posQuatUlps);
  EXPECT_LE(dev.posUlps, 1);
  EXPECT_LE(dev.rot, 1e-6);
  EXPECT_LE(posPosUlps, 1);
  EXPECT_LE(posQuatUlps, 1);
  // The correction is not the identity here (so the comparison can fail).
  double moved = 0;
  for (std::size_t i = 0; i < matrixIn.size(); ++i)
    for (int k = 0; k < 3; ++k) moved = std::max(moved, std::abs(matrixRef[i].p[k] - matrixIn[i].p[k]));
  std::printf("  largest correction applied: %.4g %s\n", moved, unit.c_str());
  EXPECT_GT(moved, 10 * scale);
  const std::string log = chain.serve->log();
  EXPECT_NE(log.find(std::to_string(poses) + " messages corrected"), std::string::npos) << log;
}

}  // namespace

TEST(Serve, CorrectsTransformPositionTdata) { checkCorrection("correction", "mm", 1.0); }

TEST(Serve, UnitsCentimetre) { checkCorrection("units_cm", "cm", 0.1); }

TEST(Serve, PassesOtherMessagesByteForByte) {
  Work w("passthrough");
  Chain chain(w, {w.calA}, true);
  auto viewer = chain.viewer();
  igtl::StatusMessage::Pointer st = igtl::StatusMessage::New();
  st->SetDeviceName("Plus");
  st->SetCode(igtl::StatusMessage::STATUS_OK);
  st->SetStatusString("all fine");
  igtl::StringMessage::Pointer str = igtl::StringMessage::New();
  str->SetDeviceName("Reply");
  str->SetString("<Command Name=\"Echo\"/>");
  igtl::ImageMessage::Pointer img = igtl::ImageMessage::New();
  img->SetDeviceName("Video");
  int size[3] = {8, 6, 1};
  img->SetDimensions(size);
  img->SetScalarType(igtl::ImageMessage::TYPE_UINT8);
  img->AllocateScalars();
  auto* pix = static_cast<unsigned char*>(img->GetScalarPointer());
  for (int i = 0; i < 48; ++i) pix[i] = static_cast<unsigned char>(i * 5);
  std::string unknown = packed(str.GetPointer());
  std::memcpy(&unknown[2], "FOOBAR\0\0\0\0\0\0", 12);  // a type serve does not know
  const double p[3] = {1000, 1200, 1000}, q[4] = {1, 0, 0, 0};
  std::string badCrc = transformMessage("Bad", 1, 2, p, q);
  badCrc[70] ^= 0x10;
  // Header version 2 (OpenIGTLink 3): extended header (12 bytes: its size, metadata
  // header size 0, metadata size 0, message id 7) + the same 48-byte content, CRC anew.
  std::string version2 = transformMessage("V2", 3, 4, p, q);
  {
    const std::string content = version2.substr(58);
    const char ext[12] = {0, 12, 0, 0, 0, 0, 0, 0, 0, 0, 0, 7};
    version2 = version2.substr(0, 58) + std::string(ext, 12) + content;
    version2[1] = 2;
    for (int i = 0; i < 8; ++i) version2[size_t(42 + i)] = char((std::uint64_t(60) >> (56 - 8 * i)) & 0xff);
    auto* b = reinterpret_cast<unsigned char*>(&version2[58]);
    const std::uint64_t crc = crc64(b, 60, 0ULL);
    for (int i = 0; i < 8; ++i) version2[size_t(50 + i)] = char((crc >> (56 - 8 * i)) & 0xff);
  }
  std::string version3 = transformMessage("V3", 1, 2, p, q);
  version3[1] = 3;
  const std::vector<std::string> pass = {packed(st.GetPointer()), packed(str.GetPointer()), packed(img.GetPointer()), unknown};
  for (const auto& m : pass) ASSERT_EQ(chain.tracker.send(m), 1u);
  ASSERT_EQ(chain.tracker.send(badCrc), 1u);
  ASSERT_EQ(chain.tracker.send(version3), 1u);
  ASSERT_EQ(chain.tracker.send(version2), 1u);
  ASSERT_EQ(chain.tracker.send(transformMessage("Marker", 3, 4, p, q)), 1u);
  ASSERT_TRUE(viewer->waitCount(pass.size() + 2, 10s)) << chain.serve->log();
  // Viewer -> tracker: commands go up byte for byte.
  igtl::StringMessage::Pointer cmd = igtl::StringMessage::New();
  cmd->SetDeviceName("CMD_1");
  cmd->SetString("<Command Name=\"StartRecording\"/>");
  const std::vector<std::string> up = {packed(cmd.GetPointer()), unknown};
  for (const auto& m : up) ASSERT_TRUE(viewer->send(m));
  ASSERT_TRUE(chain.tracker.waitReceived(up.size(), 10s)) << chain.serve->log();
  EXPECT_EQ(chain.serve->stop(), 0);
  viewer->join();
  const auto got = viewer->messages();
  std::printf("serve.passthrough: sent STATUS, STRING, IMAGE (%zu bytes), FOOBAR, a TRANSFORM with a bad CRC, one "
              "with header version 3, one with version 2 and a version 1 one; the viewer got %zu messages\n",
              pass[2].size(), got.size());
  ASSERT_EQ(got.size(), pass.size() + 2);
  for (std::size_t i = 0; i < pass.size(); ++i) {
    std::printf("  %-9s %5zu bytes: %s\n", Raw{pass[i], {}}.type().c_str(), pass[i].size(),
                got[i].bytes == pass[i] ? "identical" : "DIFFERENT");
    EXPECT_TRUE(got[i].bytes == pass[i]) << i;
  }
  // The version 2 TRANSFORM is corrected like the version 1 one of the same pose, its
  // extended header kept.
  const Raw& v2 = got[pass.size()];
  const Raw& v1 = got.back();
  EXPECT_EQ(v2.device(), "V2");
  EXPECT_EQ(v1.device(), "Marker");
  ASSERT_EQ(v2.bytes.size(), version2.size());
  EXPECT_TRUE(v2.crcOk());
  EXPECT_EQ(v2.bytes.substr(0, 50), version2.substr(0, 50));
  EXPECT_EQ(v2.bytes.substr(58, 12), version2.substr(58, 12));
  EXPECT_EQ(v2.bytes.substr(70), v1.bytes.substr(58)) << "same pose, same correction";
  EXPECT_NE(v2.bytes.substr(70), version2.substr(70)) << "corrected";
  const auto fromViewer = chain.tracker.received();
  ASSERT_EQ(fromViewer.size(), up.size());
  for (std::size_t i = 0; i < up.size(); ++i) EXPECT_TRUE(fromViewer[i].bytes == up[i]) << i;
  std::printf("  viewer -> tracker: %zu messages, identical: %s\n", up.size(),
              fromViewer[0].bytes == up[0] && fromViewer[1].bytes == up[1] ? "yes" : "no");
  const std::string log = chain.serve->log();
  std::printf("  serve log:\n%s", log.c_str());
  EXPECT_NE(log.find("dropped TRANSFORM 'Bad': bad CRC"), std::string::npos);
  EXPECT_NE(log.find("dropped TRANSFORM 'V3': header version 3"), std::string::npos);
  EXPECT_NE(log.find("2 messages corrected, 4 passed through, 2 dropped"), std::string::npos);
  EXPECT_NE(log.find("2 viewer messages forwarded upstream"), std::string::npos);
}

// Finite but absurd readings (issue 16): the same checks as `correct` and the C API, in the
// calibration's units (cm here; 10^6 m = 10^9 mm on the wire), and a correction that would
// not fit in float32. Each is dropped and logged by reason; the good one after them passes.
TEST(Serve, DropsReadingsBeyondAnyTrackersRange) {
  Work w("absurd");
  Chain chain(w, {w.calA});
  auto viewer = chain.viewer();
  const double good[3] = {1000, 1200, 1000}, id[4] = {1, 0, 0, 0};
  const double far[3] = {2e9, 0, 0}, huge[3] = {0, 0, 3e38};
  std::vector<std::string> bad = {
      transformMessage("Far", 1, 0, far, id),
      transformMessage("Huge", 1, 1, huge, id),
      positionMessage("FarPos", 1, 2, far, id, true),
      tdataMessage("Tracker", 1, 3, {{"Tool1", {1000, 1200, 1000}, {1, 0, 0, 0}}, {"Tool2", {0, -5e9, 0}, {1, 0, 0, 0}}}),
  };
  // A POSITION whose quaternion is finite but 1e30 long (x,y,z,w on the wire).
  {
    const double q[4] = {0, 1e30, 0, 0};
    bad.push_back(positionMessage("LongQuat", 1, 4, good, q, true));
  }
  // A TRANSFORM at a good position whose 3x3 has every entry at float32's maximum: G(p) R
  // leaves float32's range (a rotation of (1,1,1) has a component above 1).
  {
    std::string m = transformMessage("BigMatrix", 1, 5, good, id);
    const float big = std::numeric_limits<float>::max();
    std::uint32_t bits;
    std::memcpy(&bits, &big, 4);
    for (int i = 0; i < 9; ++i)
      for (int b = 0; b < 4; ++b) m[size_t(58 + 4 * i + b)] = char((bits >> (24 - 8 * b)) & 0xff);
    auto* body = reinterpret_cast<unsigned char*>(&m[58]);
    const std::uint64_t crc = crc64(body, 48, 0ULL);
    for (int i = 0; i < 8; ++i) m[size_t(50 + i)] = char((crc >> (56 - 8 * i)) & 0xff);
    bad.push_back(m);
  }
  for (const auto& m : bad) ASSERT_EQ(chain.tracker.send(m), 1u);
  ASSERT_EQ(chain.tracker.send(transformMessage("Good", 2, 0, good, id)), 1u);
  ASSERT_TRUE(viewer->waitCount(1, 10s)) << chain.serve->log();
  EXPECT_EQ(chain.serve->stop(), 0);
  viewer->join();
  const auto got = viewer->messages();
  const std::string log = chain.serve->log();
  std::printf("serve.absurd_values: sent %zu pose messages with absurd values and one good TRANSFORM; the viewer "
              "got %zu message(s)%s%s\n  serve log:\n%s",
              bad.size(), got.size(), got.empty() ? "" : ", the first from ", got.empty() ? "" : got[0].device().c_str(),
              log.c_str());
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].device(), "Good");
  float m[12];
  ASSERT_TRUE(decodeTransform(got[0], m));
  for (float v : m) EXPECT_TRUE(std::isfinite(v));
  const char* reasons[] = {
      "dropped TRANSFORM 'Far': position is beyond any tracker's range",
      "dropped TRANSFORM 'Huge': position is beyond any tracker's range",
      "dropped POSITION 'FarPos': position is beyond any tracker's range",
      "dropped TDATA 'Tracker': position is beyond any tracker's range (|coordinate| over 1e6 m) in element 'Tool2'",
      "dropped POSITION 'LongQuat': orientation quaternion is too long",
      "dropped TRANSFORM 'BigMatrix': the corrected rotation matrix does not fit in float32",
  };
  for (const char* r : reasons) EXPECT_NE(log.find(r), std::string::npos) << r;
  EXPECT_NE(log.find("1 messages corrected, 0 passed through, 6 dropped"), std::string::npos);
}

TEST(Serve, FlagsReadingsOutsideTheTrustedRegion) {
  Work w("flag");
  Chain chain(w, {w.calA, "--flag-device", "_OUT"});
  auto viewer = chain.viewer();
  const double q[4] = {1, 0, 0, 0};
  // Probe: in, in, out, out, in. TDATA: Tool1 inside, Tool2 outside.
  const std::vector<std::array<double, 3>> probe = {
      {1000, 1200, 1000}, {1100, 1100, 900}, {4000, 1200, 1000}, {4200, 1300, 1000}, {1000, 1200, 1000}};
  std::vector<Reading> in;
  for (const auto& p : probe) in.push_back(Reading{{p[0], p[1], p[2]}, {1, 0, 0, 0}});
  in.push_back(Reading{{1000, 1000, 1000}, {1, 0, 0, 0}});
  in.push_back(Reading{{1000, 1000, 5000}, {1, 0, 0, 0}});
  const auto ref = referenceCorrect(w, w.calA, in, "mm", "quality", true);
  std::printf("serve.flag: readings and their trust by fieldcal-cli correct --quality:\n");
  for (std::size_t i = 0; i < in.size(); ++i)
    std::printf("  (%g, %g, %g) mm: outside %.4g mm, jacobian det %.4g, fold %d -> %s\n", in[i].p[0], in[i].p[1],
                in[i].p[2], ref[i].outside, ref[i].det, int(ref[i].fold), ref[i].untrusted() ? "untrusted" : "trusted");
  const bool expectFlag[7] = {false, false, true, true, false, false, true};
  for (int i = 0; i < 7; ++i) ASSERT_EQ(ref[std::size_t(i)].untrusted(), expectFlag[i]) << "test points chosen badly";
  for (std::size_t i = 0; i < probe.size(); ++i)
    ASSERT_EQ(chain.tracker.send(transformMessage("Probe", 10u + unsigned(i), 0, probe[i].data(), q)), 1u);
  std::vector<Tool> tools = {{"Tool1", {1000, 1000, 1000}, {1, 0, 0, 0}}, {"Tool2", {1000, 1000, 5000}, {1, 0, 0, 0}}};
  ASSERT_EQ(chain.tracker.send(tdataMessage("Tracker", 20, 0, tools)), 1u);
  // Expected: T, T, T(_OUT), STATUS Probe 13, T(_OUT), T, STATUS Probe 1, TDATA, STATUS Tool2 13.
  ASSERT_TRUE(viewer->waitCount(9, 10s)) << chain.serve->log();
  EXPECT_EQ(chain.serve->stop(), 0);
  viewer->join();
  const auto got = viewer->messages();
  ASSERT_EQ(got.size(), 9u);
  std::printf("  received:\n");
  std::vector<std::string> seen;
  for (const Raw& r : got) {
    std::string s = r.type() + " " + r.device();
    if (r.type() == "STATUS") {
      igtl::StatusMessage::Pointer m = igtl::StatusMessage::New();
      igtl::MessageHeader::Pointer h = igtl::MessageHeader::New();
      h->InitPack();
      std::memcpy(h->GetPackPointer(), r.bytes.data(), 58);
      h->Unpack();
      m->SetMessageHeader(h);
      m->AllocatePack();
      std::memcpy(m->GetPackBodyPointer(), r.bytes.data() + 58, r.bytes.size() - 58);
      EXPECT_TRUE(m->Unpack(1) & igtl::MessageHeader::UNPACK_BODY);
      s += " code " + std::to_string(m->GetCode()) + " " + m->GetErrorName();
      std::printf("    %s: %s\n", s.c_str(), m->GetStatusString());
    } else if (r.type() == "TDATA") {
      std::vector<std::pair<std::string, std::vector<float>>> el;
      EXPECT_TRUE(decodeTdata(r, el));
      for (auto& e : el) s += " " + e.first;
      std::printf("    %s\n", s.c_str());
    } else {
      std::printf("    %s\n", s.c_str());
    }
    seen.push_back(s);
  }
  const std::vector<std::string> want = {"TRANSFORM Probe",
                                         "TRANSFORM Probe",
                                         "TRANSFORM Probe_OUT",
                                         "STATUS Probe code 13 fieldcal:untrusted",
                                         "TRANSFORM Probe_OUT",
                                         "TRANSFORM Probe",
                                         "STATUS Probe code 1 fieldcal:trusted",
                                         "TDATA Tracker Tool1 Tool2_OUT",
                                         "STATUS Tool2 code 13 fieldcal:untrusted"};
  EXPECT_EQ(seen, want);
  // Flagged readings are still corrected: the renamed ones match `correct` too.
  float m[12];
  ASSERT_TRUE(decodeTransform(got[2], m));
  for (int k = 0; k < 3; ++k) EXPECT_LE(ulps(m[9 + k], float(ref[2].p[k])), 1);
}

TEST(Serve, ReconnectsToTheTracker) {
  Work w("reconnect");
  auto tracker = std::make_unique<FakeTracker>(0);
  const int port = tracker->port();
  ServeProcess serve(kCli, {w.calA, "--connect", "127.0.0.1:" + std::to_string(port), "--listen", "0"},
                     w.path("serve.log"));
  ASSERT_GT(serve.port(), 0) << serve.log();
  ASSERT_TRUE(tracker->waitClients(1, 10s));
  FakeViewer viewer(serve.port());
  ASSERT_TRUE(serve.waitLog(" connected (", 10s));
  const double p[3] = {1000, 1200, 1000}, q[4] = {1, 0, 0, 0};
  for (unsigned i = 0; i < 5; ++i) tracker->send(transformMessage("Before", i, 0, p, q));
  ASSERT_TRUE(viewer.waitCount(5, 10s));
  tracker.reset();  // the tracker goes away
  ASSERT_TRUE(serve.waitLog("disconnected; reconnecting", 10s)) << serve.log();
  std::this_thread::sleep_for(1s);  // serve retries meanwhile (refused: logged)
  for (int attempt = 0; attempt < 50 && !tracker; ++attempt) {
    try {
      tracker = std::make_unique<FakeTracker>(port);
    } catch (const std::exception&) {
      std::this_thread::sleep_for(100ms);
    }
  }
  ASSERT_TRUE(tracker) << "could not listen on port " << port << " again";
  ASSERT_TRUE(tracker->waitClients(1, 15s)) << serve.log();
  ASSERT_TRUE(serve.waitLog("connected again", 5s)) << serve.log();
  for (unsigned i = 0; i < 5; ++i) tracker->send(transformMessage("After", i, 0, p, q));
  ASSERT_TRUE(viewer.waitCount(10, 10s)) << serve.log();
  EXPECT_EQ(serve.stop(), 0);
  viewer.join();
  const auto got = viewer.messages();
  ASSERT_EQ(got.size(), 10u);
  EXPECT_EQ(got[4].device(), "Before");
  EXPECT_EQ(got[5].device(), "After");
  const std::string log = serve.log();
  std::printf("serve.reconnect: 5 messages before the tracker went away, 5 after it came back on port %d; the "
              "viewer got %zu\n  serve log:\n%s",
              port, got.size(), log.c_str());
  EXPECT_NE(log.find("cannot connect"), std::string::npos);
  EXPECT_NE(log.find("10 messages corrected"), std::string::npos);
}

TEST(Serve, OneViewerVanishingDoesNotDisturbTheOther) {
  Work w("two_viewers");
  Chain chain(w, {w.calA});
  FakeViewer a(chain.serve->port(), false);
  ASSERT_TRUE(a.connected());
  ASSERT_TRUE(chain.serve->waitLog(" connected (", 10s, 1));
  auto b = chain.viewer(2);
  const int total = 300;
  std::thread sender([&] {
    std::mt19937 rng(3);
    for (int i = 0; i < total; ++i) {
      Reading r = randomReading(rng, 1.0);
      chain.tracker.send(transformMessage("Tool", unsigned(i), 0, r.p, r.q));
      std::this_thread::sleep_for(2ms);
    }
  });
  int readByA = 0;
  for (Raw r; readByA < 50 && a.readOne(r);)
    if (r.type() == "TRANSFORM") ++readByA;
  a.closeAbruptly();  // mid-stream, with unread data: the connection is reset
  sender.join();
  const auto until = Clock::now() + 15s;
  while (Clock::now() < until && ofType(b->messages(), "TRANSFORM").size() < std::size_t(total))
    std::this_thread::sleep_for(10ms);
  EXPECT_EQ(chain.serve->stop(), 0);
  b->join();
  const auto got = ofType(b->messages(), "TRANSFORM");
  std::printf("serve.two_viewers: %d TRANSFORM sent; viewer A read %d and vanished; viewer B got %zu\n", total,
              readByA, got.size());
  ASSERT_EQ(got.size(), std::size_t(total));
  for (int i = 0; i < total; ++i) EXPECT_EQ(got[std::size_t(i)].timestamp() >> 32, std::uint64_t(i)) << i;
  const std::string log = chain.serve->log();
  std::printf("  serve log:\n%s", log.c_str());
  EXPECT_EQ(readByA, 50);
  // Seen by its reader (EOF/reset) or by a write that failed, whichever comes first.
  EXPECT_TRUE(log.find("dropped: disconnected") != std::string::npos ||
              log.find("dropped: write failed (disconnected)") != std::string::npos);
}

TEST(Serve, DropsAViewerThatDoesNotKeepUp) {
  Work w("slow_viewer");
  Chain chain(w, {w.calA, "--queue", "32"});
  FakeViewer slow(chain.serve->port(), false);  // connects, never reads
  ASSERT_TRUE(slow.connected());
  ASSERT_TRUE(chain.serve->waitLog(" connected (", 10s, 1));
  auto fast = chain.viewer(2);
  // 60 images of 1 MiB, 20 ms apart: far more than the slow viewer's socket buffers and
  // queue (32) hold; the other keeps up.
  igtl::ImageMessage::Pointer img = igtl::ImageMessage::New();
  img->SetDeviceName("Video");
  int size[3] = {1024, 1024, 1};
  img->SetDimensions(size);
  img->SetScalarType(igtl::ImageMessage::TYPE_UINT8);
  img->AllocateScalars();
  std::memset(img->GetScalarPointer(), 7, 1024 * 1024);
  const std::string frame = packed(img.GetPointer());
  const int total = 60;
  for (int i = 0; i < total; ++i) {
    ASSERT_EQ(chain.tracker.send(frame), 1u);
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_TRUE(fast->waitCount(std::size_t(total), 20s)) << chain.serve->log();
  ASSERT_TRUE(chain.serve->waitLog("too slow", 10s)) << chain.serve->log();
  EXPECT_EQ(chain.serve->stop(), 0);
  fast->join();
  const auto got = fast->messages();
  std::size_t identical = 0;
  for (const Raw& r : got) identical += r.bytes == frame;
  const std::string log = chain.serve->log();
  std::printf("serve.slow_viewer: %d IMAGE messages of %zu bytes; the viewer that reads got %zu (%zu identical), the "
              "one that never reads was dropped\n  serve log:\n%s",
              total, frame.size(), got.size(), identical, log.c_str());
  EXPECT_EQ(identical, std::size_t(total));
  EXPECT_NE(log.find("1 viewers dropped as too slow"), std::string::npos);
}

TEST(Serve, ReloadsTheCalibration) {
  Work w("reload");
  const std::string live = w.path("live.json");
  writeText(live, readText(w.calA));
  Chain chain(w, {live, "--reload"});
  auto viewer = chain.viewer();
  std::mt19937 rng(11);
  std::size_t expected = 0;
  // Sends 10 readings and returns the largest position deviation (mm) from `correct` with `cal`.
  auto phase = [&](const std::string& cal, const std::string& tag) {
    std::vector<Reading> in;
    for (int i = 0; i < 10; ++i) {
      Reading r = randomReading(rng, 1.0);
      in.push_back(r);
      const std::string msg = transformMessage("Tool", 100u + unsigned(expected), 0, r.p, r.q);
      float m[12];
      decodeTransform(Raw{msg, {}}, m);
      in.back() = readingOf(m);
      chain.tracker.send(msg);
      ++expected;
    }
    const auto until = Clock::now() + 10s;
    while (Clock::now() < until && ofType(viewer->messages(), "TRANSFORM").size() < expected)
      std::this_thread::sleep_for(10ms);
    auto got = ofType(viewer->messages(), "TRANSFORM");
    EXPECT_EQ(got.size(), expected);
    const auto ref = referenceCorrect(w, cal, in, "mm", tag);
    double worst = 0;
    for (std::size_t i = 0; i < in.size() && expected - 10 + i < got.size(); ++i) {
      float m[12];
      decodeTransform(got[expected - 10 + i], m);
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(double(m[9 + k]) - ref[i].p[k]));
    }
    return worst;
  };
  const double a1 = phase(w.calA, "a1");
  // A new valid calibration, replaced by rename.
  writeText(live + ".tmp", readText(w.calB));
  ASSERT_EQ(std::rename((live + ".tmp").c_str(), live.c_str()), 0);
  ASSERT_TRUE(chain.serve->waitLog("swapped in", 10s)) << chain.serve->log();
  const double b2 = phase(w.calB, "b2");
  const double b2asA = phase(w.calA, "b2-as-a");  // the same calibration B is in use: far from A
  // A corrupt file, rewritten in place: the old (B) is kept.
  const std::string text = readText(w.calB);
  writeText(live, text.substr(0, text.size() / 2));
  ASSERT_TRUE(chain.serve->waitLog("keeping the current calibration", 10s)) << chain.serve->log();
  const double b3 = phase(w.calB, "b3");
  EXPECT_EQ(chain.serve->stop(), 0);
  const std::string log = chain.serve->log();
  std::printf("serve.reload: max position deviation from correct (mm): with A %.3g; after the swap to B %.3g (vs A: "
              "%.3g); after the corrupt rewrite, vs B %.3g\n  serve log:\n%s",
              a1, b2, b2asA, b3, log.c_str());
  const double tol = 0.001;  // ~1 ulp at 2000 mm is 0.000122
  EXPECT_LE(a1, tol);
  EXPECT_LE(b2, tol);
  EXPECT_GT(b2asA, 1.0);
  EXPECT_LE(b3, tol);
  EXPECT_NE(log.find("live.json:"), std::string::npos) << "the loader's file:line message";
  EXPECT_NE(log.find("1 reloads"), std::string::npos);
}

TEST(Serve, CommandLineErrors) {
  Work w("cli");
  const std::string err = w.path("err.txt");
  EXPECT_EQ(run({kCli, "serve"}, "/dev/null", err), 2);
  EXPECT_EQ(run({kCli, "serve", w.calA, "--connect", "localhost", "--listen", "0"}, "/dev/null", err), 2);
  EXPECT_NE(readText(err).find("--connect needs HOST:PORT"), std::string::npos) << readText(err);
  EXPECT_EQ(run({kCli, "serve", w.calA, "--connect", "localhost:70000", "--listen", "0"}, "/dev/null", err), 2);
  EXPECT_EQ(run({kCli, "serve", w.calA, "--connect", "localhost:1", "--listen", "x"}, "/dev/null", err), 2);
  EXPECT_NE(readText(err).find("--listen needs a port number"), std::string::npos) << readText(err);
  EXPECT_EQ(run({kCli, "serve", w.calA, "--connect", "localhost:1", "--listen", "0", "--units", "furlong"},
                "/dev/null", err),
            2);
  EXPECT_EQ(run({kCli, "serve", w.path("missing.json"), "--connect", "localhost:1", "--listen", "0"}, "/dev/null", err),
            1);
  writeText(w.path("bad.json"), "{\n  \"format\": \"fieldcal-calibration\",\n  oops\n}\n");
  EXPECT_EQ(run({kCli, "serve", w.path("bad.json"), "--connect", "localhost:1", "--listen", "0"}, "/dev/null", err), 1);
  EXPECT_NE(readText(err).find("bad.json:3:"), std::string::npos) << readText(err);
  FakeTracker busy(0);
  EXPECT_EQ(run({kCli, "serve", w.calA, "--connect", "localhost:1", "--listen", std::to_string(busy.port())},
                "/dev/null", err),
            1);
  EXPECT_NE(readText(err).find("is in use"), std::string::npos) << readText(err);
  std::printf("serve.cli: last message: %s", readText(err).c_str());
}

int main(int argc, char** argv) {
  ::signal(SIGPIPE, SIG_IGN);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
