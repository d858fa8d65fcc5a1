#include "fieldcal/sim/site.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fieldcal/base/io_util.h"
#include "fieldcal/sim/dipole.h"
#include "fieldcal/sim/random.h"

namespace fieldcal::sim {

namespace {

constexpr double kCmPerM = 100.0;

Eigen::Vector3d normal3(NormalRng& rng) {
  const double x = rng.normal();
  const double y = rng.normal();
  const double z = rng.normal();
  return Eigen::Vector3d(x, y, z);
}

Eigen::Matrix3d normal33(NormalRng& rng) {
  Eigen::Matrix3d m;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m(r, c) = rng.normal();
  return m;
}

double lerp(double a, double b, double t) { return a + (b - a) * t; }

// Rounds to 1/perUnit; dividing the integer by perUnit gives the double nearest to the
// decimal, so the shortest round-trip text is the short decimal.
double roundTo(double value, double perUnit) { return std::round(value * perUnit) / perUnit; }

double latticeCoordinate(const SiteOptions& o, int axis, int index) {
  const int n = o.lattice[static_cast<std::size_t>(axis)];
  // Nominal nodes are recorded to 1e-4 cm (what one would write down).
  if (n == 1) return roundTo(0.5 * (o.latticeMin + o.latticeMax), 1e4);
  return roundTo(
      lerp(o.latticeMin, o.latticeMax, static_cast<double>(index) / static_cast<double>(n - 1)),
      1e4);
}

Eigen::Quaterniond canonical(Eigen::Quaterniond q) {
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

// Sign-aligned quaternion mean (adequate for the small spread of averaged readings).
Eigen::Quaterniond meanQuaternion(const std::vector<Eigen::Quaterniond>& qs) {
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (const Eigen::Quaterniond& q : qs) {
    const double sign = q.coeffs().dot(qs.front().coeffs()) < 0.0 ? -1.0 : 1.0;
    sum += sign * q.coeffs();
  }
  Eigen::Quaterniond mean;
  mean.coeffs() = sum;
  return canonical(mean);
}

// One tracker reading: the exact coil fields at the sensor's actual pose plus Gaussian
// noise on all nine coil couplings, solved with the undistorted model.
struct Reading {
  Eigen::Vector3d positionCm;
  Eigen::Quaterniond quat;
};

Reading readOnce(const TrackerModel& model, const Eigen::Matrix3d& clean, double noiseSd,
                 NormalRng& rng) {
  const Eigen::Matrix3d s = clean + noiseSd * normal33(rng);
  const PoseSolution sol = solvePose(model, s);
  return Reading{sol.pose.position * kCmPerM, canonical(Eigen::Quaterniond(sol.pose.rotation))};
}

Eigen::Vector3d roundCm(const Eigen::Vector3d& v) {
  return Eigen::Vector3d(roundTo(v.x(), 1e4), roundTo(v.y(), 1e4), roundTo(v.z(), 1e4));
}

Eigen::Quaterniond roundQuat(const Eigen::Quaterniond& q) {
  return Eigen::Quaterniond(roundTo(q.w(), 1e9), roundTo(q.x(), 1e9), roundTo(q.y(), 1e9),
                            roundTo(q.z(), 1e9));
}

// The fixed orientation of the sensor on the plummet during the lattice measurement.
Eigen::Quaterniond latticeMount() {
  return canonical(Eigen::Quaterniond(Eigen::AngleAxisd(0.30, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(-0.12, Eigen::Vector3d::UnitX())));
}

// A fixed, non-trivial sensor orientation for track number `index`.
Eigen::Quaterniond trackMount(int index) {
  const double t = static_cast<double>(index);
  const Eigen::Vector3d axis =
      Eigen::Vector3d(1.0, 0.6 * std::cos(1.7 * t), 0.8 * std::sin(1.3 * t) + 0.3).normalized();
  return canonical(Eigen::Quaterniond(Eigen::AngleAxisd(0.5 + 0.37 * t, axis)));
}

void validate(const SiteOptions& o) {
  for (int n : o.lattice)
    if (n < 1 || n > 100) throw std::invalid_argument("lattice sizes must be between 1 and 100");
  if (!(o.latticeMax > o.latticeMin)) throw std::invalid_argument("lattice span must be positive");
  if (o.latticeMin < 0.0 || o.latticeMax > kCaveSize * kCmPerM)
    throw std::invalid_argument("the lattice must lie inside the cave (0..240 cm)");
  if (o.samples < 1 || o.samples > 100000)
    throw std::invalid_argument("samples must be between 1 and 100000");
  if (!(o.placementSd >= 0.0) || !std::isfinite(o.placementSd))
    throw std::invalid_argument("placement sd must be finite and >= 0");
  if (!(o.noise >= 0.0) || !std::isfinite(o.noise) || o.noise > 0.1)
    throw std::invalid_argument("noise must be between 0 and 0.1");
  if (o.tracksPerAxis < 0 || o.tracksPerAxis > 100)
    throw std::invalid_argument("tracks per axis must be 0..100");
  if (o.tracksPerAxis > 0 && (o.trackPoints < 2 || o.trackPoints > 100000))
    throw std::invalid_argument("track points must be between 2 and 100000");
}

const char* axisName(int axis) { return axis == 0 ? "x" : (axis == 1 ? "y" : "z"); }

std::string fmt(double v) { return formatDouble(roundTo(v, 1e2)); }

}  // namespace

Site simulateSite(const SiteOptions& options) {
  validate(options);
  Site site;
  site.options = options;
  site.room = makeCaveRoom(options.profile, options.metal);
  rearrangeRoom(site.room, options.arrangement);
  const TrackerModel model = makeTrackerModel(site.room);
  // Noise relative to the equatorial field of one coil at 1 m, (mu0/4pi) m / (1 m)^3.
  const double noiseSd = options.noise * kMu0Over4Pi * site.room.transmitter.moment;

  NormalRng placementRng(deriveSeed(options.seed, 1));
  NormalRng noiseRng(deriveSeed(options.seed, 2));
  NormalRng trackRng(deriveSeed(options.seed, 3));

  const Eigen::Quaterniond mount = latticeMount();
  const Eigen::Matrix3d mountRotation = mount.toRotationMatrix();
  for (int i = 0; i < options.lattice[0]; ++i) {
    for (int j = 0; j < options.lattice[1]; ++j) {
      for (int k = 0; k < options.lattice[2]; ++k) {
        SiteNode node;
        node.ijk = {{i, j, k}};
        node.nominal =
            Eigen::Vector3d(latticeCoordinate(options, 0, i), latticeCoordinate(options, 1, j),
                            latticeCoordinate(options, 2, k));
        // The recorded true position is the nominal node; the sensor really hung at
        // nominal + placement error.
        node.actual = node.nominal + options.placementSd * normal3(placementRng);
        node.trueQuat = mount;
        const Eigen::Matrix3d clean =
            sensorMeasurement(distortedCoilFields(site.room, node.actual / kCmPerM), mountRotation);
        std::vector<Eigen::Vector3d> positions;
        std::vector<Eigen::Quaterniond> quats;
        for (int s = 0; s < options.samples; ++s) {
          const Reading r = readOnce(model, clean, noiseSd, noiseRng);
          positions.push_back(r.positionCm);
          quats.push_back(r.quat);
        }
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d& p : positions) mean += p;
        mean /= static_cast<double>(positions.size());
        Eigen::Vector3d var = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d& p : positions) var += (p - mean).cwiseAbs2();
        if (positions.size() > 1) var /= static_cast<double>(positions.size() - 1);
        node.measured = mean;
        node.sd = var.cwiseSqrt();
        node.measQuat = meanQuaternion(quats);
        node.samples = options.samples;
        site.nodes.push_back(node);
      }
    }
  }

  // Straight lines: for axis a, the other two coordinates are fixed on an anti-diagonal
  // pattern through the volume (off the lattice planes); the sensor runs along a rail
  // whose line is known exactly, one reading per point.
  const double lo = options.latticeMin + 5.0;
  const double hi = options.latticeMax - 5.0;
  int trackIndex = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const int b = (axis + 1) % 3;
    const int c = (axis + 2) % 3;
    for (int t = 0; t < options.tracksPerAxis; ++t) {
      SiteTrack track;
      track.name = std::string(axisName(axis)) + std::to_string(t + 1);
      track.axis = axis;
      const double tt = static_cast<double>(options.tracksPerAxis);
      const double fb = (static_cast<double>(t) + 0.5) / tt;
      const double fc = (tt - static_cast<double>(t) - 0.5) / tt;
      const Eigen::Quaterniond q = trackMount(trackIndex++);
      const Eigen::Matrix3d rot = q.toRotationMatrix();
      for (int n = 0; n < options.trackPoints; ++n) {
        Eigen::Vector3d p;
        p[axis] =
            lerp(lo, hi, static_cast<double>(n) / static_cast<double>(options.trackPoints - 1));
        p[b] = lerp(lo, hi, fb);
        p[c] = lerp(lo, hi, 0.15 + 0.7 * fc);
        p = roundCm(p);  // the rail's positions as recorded
        const Eigen::Matrix3d clean =
            sensorMeasurement(distortedCoilFields(site.room, p / kCmPerM), rot);
        const Reading r = readOnce(model, clean, noiseSd, trackRng);
        track.samples.push_back(SiteTrackSample{p, r.positionCm, q, r.quat});
      }
      site.tracks.push_back(std::move(track));
    }
  }
  return site;
}

Snapshot toSnapshot(const Site& site) {
  Snapshot snap;
  snap.unit = Unit::Centimetre;
  snap.transmitter = roundCm(site.room.transmitter.position * kCmPerM);
  const SiteOptions& o = site.options;
  snap.metadata = {
      {"generator", "fieldcal-cli simulate (physically modelled site, docs/SIMULATOR.md)"},
      {"room", site.room.name + (o.metal ? "" : " (no metal)")},
      {"profile", profileName(o.profile)},
      {"seed", std::to_string(o.seed)},
      {"samples_per_node", std::to_string(o.samples)},
      {"placement_sd_cm", formatDouble(o.placementSd)},
      {"true_position", "nominal lattice node (the sensor was at nominal + placement error)"},
  };
  if (o.arrangement > 0) snap.metadata.push_back({"room_arrangement", std::to_string(o.arrangement)});
  for (const SiteNode& n : site.nodes) {
    SnapshotNode s;
    s.ijk = n.ijk;
    s.truePos = n.nominal;
    s.measPos = roundCm(n.measured);
    s.trueQuat = roundQuat(n.trueQuat);
    s.measQuat = roundQuat(n.measQuat);
    s.sd = roundCm(n.sd);
    s.samples = n.samples;
    snap.nodes.push_back(s);
  }
  return snap;
}

TrackSet toTrackSet(const Site& site) {
  TrackSet set;
  set.unit = Unit::Centimetre;
  for (const SiteTrack& t : site.tracks) {
    Track track;
    track.name = t.name;
    track.axis = t.axis;
    for (const SiteTrackSample& s : t.samples) {
      TrackSample ts;
      ts.meas = roundCm(s.measured);
      ts.truth = roundCm(s.truth);
      ts.measQuat = roundQuat(s.measQuat);
      ts.trueQuat = roundQuat(s.trueQuat);
      track.samples.push_back(ts);
    }
    set.tracks.push_back(std::move(track));
  }
  return set;
}

ErrorStats latticeErrorStatsNear(const Site& site, const Eigen::Vector3d& centreCm, double radiusCm,
                                 bool inside) {
  std::vector<double> errors;
  for (const SiteNode& n : site.nodes) {
    const bool near = (n.nominal - centreCm).norm() <= radiusCm;
    if (near == inside) errors.push_back((n.measured - n.nominal).norm());
  }
  ErrorStats st;
  st.count = errors.size();
  if (errors.empty()) return st;
  std::sort(errors.begin(), errors.end());
  st.max = errors.back();
  double sum = 0.0;
  for (double e : errors) sum += e;
  st.mean = sum / static_cast<double>(errors.size());
  const std::size_t m = errors.size() / 2;
  st.median = errors.size() % 2 == 1 ? errors[m] : 0.5 * (errors[m - 1] + errors[m]);
  return st;
}

ErrorStats latticeErrorStats(const Site& site) {
  return latticeErrorStatsNear(site, Eigen::Vector3d::Zero(), 1e300, true);
}

Eigen::Vector3d projectorPositionCm(const Room& room) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  for (const InducedDipole& d : room.dipoles) {
    if (d.object != "projector") continue;
    sum += d.position;
    ++count;
  }
  // An empty room has no projector: report the spot behind the back wall where it would be.
  if (count == 0) return Eigen::Vector3d(122.5, 130.0, -135.0);
  return sum * (kCmPerM / count);
}

std::string siteReadme(const Site& site, const std::string& command) {
  const SiteOptions& o = site.options;
  const Transmitter& tx = site.room.transmitter;
  std::ostringstream out;
  out << "# Simulated tracking site: " << site.room.name << ", profile " << profileName(o.profile)
      << "\n\n";
  out << "Generated by the fieldcal site simulator (docs/SIMULATOR.md) with\n\n    " << command
      << "\n\n";
  out << "Files: `snapshot.csv` (lattice snapshot) and `tracks.csv` (straight-line tracks), "
         "lengths in cm, "
         "in tracker coordinates = room coordinates (x right, y up, z towards the front; back wall "
         "z = 0; "
         "cave 0..240 cm on every axis).\n\n";
  out << "## Transmitter\n\n";
  out << "- "
      << (o.profile == Profile::Ac ? "AC (Polhemus-like) long-range transmitter"
                                   : "DC pulsed (Ascension-like) extended-range transmitter")
      << " at (" << fmt(tx.position.x() * kCmPerM) << ", " << fmt(tx.position.y() * kCmPerM) << ", "
      << fmt(tx.position.z() * kCmPerM) << ") cm\n";
  const Eigen::AngleAxisd aa(tx.orientation);
  out << "- mounted rotated by " << fmt(aa.angle() * 180.0 / 3.14159265358979323846)
      << " deg about (" << fmt(aa.axis().x()) << ", " << fmt(aa.axis().y()) << ", "
      << fmt(aa.axis().z())
      << "); the tracker's alignment makes its reported frame the room frame\n";
  const TrackerModel model = makeTrackerModel(site.room);
  out << "- hemisphere setting: towards (" << fmt(model.hemisphere.x()) << ", "
      << fmt(model.hemisphere.y()) << ", " << fmt(model.hemisphere.z()) << ")\n\n";
  out << "## Metal in the room\n\n";
  if (site.room.objects.empty()) out << "None (empty room).\n";
  for (const RoomObject& obj : site.room.objects) {
    int count = 0;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const InducedDipole& d : site.room.dipoles) {
      if (d.object != obj.name) continue;
      ++count;
      centre += d.position;
    }
    if (count > 0) centre *= kCmPerM / count;
    out << "- **" << obj.name << "** (" << count << " induced dipole" << (count == 1 ? "" : "s")
        << ", centred at (" << fmt(centre.x()) << ", " << fmt(centre.y()) << ", " << fmt(centre.z())
        << ") cm): " << obj.description << "\n";
  }
  out << "\nEach object is a set of induced point dipoles m = alpha B0 / mu0 driven by the "
         "transmitter's "
         "field (first-order Born approximation, no object-object coupling). "
      << (o.profile == Profile::Ac
              ? "AC profile: ferromagnetic (alpha > 0) plus eddy-current (alpha < 0) terms."
              : "DC profile: ferromagnetic terms only (eddy currents have decayed).")
      << "\n\n";
  out << "## Measurement\n\n";
  out << "- lattice " << o.lattice[0] << "x" << o.lattice[1] << "x" << o.lattice[2] << " over "
      << formatDouble(o.latticeMin) << ".." << formatDouble(o.latticeMax) << " cm on each axis, "
      << o.samples << " readings averaged per node\n";
  out << "- placement: the recorded true position is the nominal node; the sensor actually hung at "
         "nominal + "
         "N(0, "
      << formatDouble(o.placementSd) << " cm) per axis\n";
  out << "- sensor noise: Gaussian on each of the 9 coil couplings, sd " << formatDouble(o.noise)
      << " of a coil's equatorial field at 1 m\n";
  out << "- tracks: " << o.tracksPerAxis << " straight lines along each of x, y, z, "
      << o.trackPoints
      << " single readings each, sensor in a fixed orientation per line; the line is known "
         "exactly\n";
  out << "- seed " << o.seed << "\n\n";
  const ErrorStats all = latticeErrorStats(site);
  out << "## Distortion over the lattice (|measured - true|)\n\n";
  out << "- all " << all.count << " nodes: max " << fmt(all.max) << " cm, mean " << fmt(all.mean)
      << " cm, median " << fmt(all.median) << " cm\n";
  if (o.metal) {
    const ErrorStats nearP =
        latticeErrorStatsNear(site, projectorPositionCm(site.room), kNearProjectorCm, true);
    const ErrorStats farP =
        latticeErrorStatsNear(site, projectorPositionCm(site.room), kNearProjectorCm, false);
    out << "- within " << formatDouble(kNearProjectorCm) << " cm of the projector (" << nearP.count
        << " nodes): max " << fmt(nearP.max) << " cm, mean " << fmt(nearP.mean) << " cm\n";
    out << "- elsewhere (" << farP.count << " nodes): max " << fmt(farP.max) << " cm, mean "
        << fmt(farP.mean) << " cm\n";
  }
  return out.str();
}

}  // namespace fieldcal::sim
