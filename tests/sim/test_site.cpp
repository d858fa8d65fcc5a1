// The measurement campaign: determinism, placement error, file round trip, and the
// realism targets of the bundled cave (paper: ~20 cm mean Polhemus, ~8 cm Ascension).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "fieldcal/sim/site.h"
#include "fieldcal/io/snapshot.h"
#include "fieldcal/io/tracks.h"

using namespace fieldcal;
using namespace fieldcal::sim;

namespace {
SiteOptions smallOptions(Profile profile, std::uint64_t seed) {
  SiteOptions o;
  o.profile = profile;
  o.seed = seed;
  o.samples = 10;
  o.trackPoints = 10;
  return o;
}
}  // namespace

TEST(Site, DeterministicForASeed) {
  const SiteOptions o = smallOptions(Profile::Ac, 5);
  const std::string a = formatSnapshot(toSnapshot(simulateSite(o)));
  const std::string b = formatSnapshot(toSnapshot(simulateSite(o)));
  EXPECT_EQ(a, b);
  EXPECT_EQ(formatTracks(toTrackSet(simulateSite(o))), formatTracks(toTrackSet(simulateSite(o))));
  const std::string c = formatSnapshot(toSnapshot(simulateSite(smallOptions(Profile::Ac, 6))));
  EXPECT_NE(a, c);
}

TEST(Site, LatticeShapeAndContractFields) {
  SiteOptions o = smallOptions(Profile::Dc, 1);
  o.lattice = {{3, 4, 2}};
  const Site site = simulateSite(o);
  ASSERT_EQ(site.nodes.size(), 24u);
  const Snapshot snap = toSnapshot(site);
  EXPECT_TRUE(snap.hasLattice());
  EXPECT_TRUE(snap.hasOrientation());
  ASSERT_TRUE(snap.transmitter.has_value());
  EXPECT_NEAR((*snap.transmitter - Eigen::Vector3d(250, 120, 250)).norm(), 0.0, 1e-9);
  // Round trip through the CSV writer and reader.
  const Snapshot back = parseSnapshot(formatSnapshot(snap), "roundtrip");
  ASSERT_EQ(back.nodes.size(), snap.nodes.size());
  for (std::size_t n = 0; n < snap.nodes.size(); ++n) {
    EXPECT_EQ(back.nodes[n].measPos, snap.nodes[n].measPos);
    EXPECT_EQ(back.nodes[n].truePos, snap.nodes[n].truePos);
    EXPECT_EQ(back.nodes[n].samples, 10);
  }
  const TrackSet tracks = parseTracks(formatTracks(toTrackSet(site)), "roundtrip");
  ASSERT_EQ(tracks.tracks.size(), 9u);
  EXPECT_EQ(tracks.sampleCount(), 90u);
  for (const Track& t : tracks.tracks) {
    // The two fixed coordinates are constant along the line.
    const int b = (t.axis + 1) % 3;
    const int c = (t.axis + 2) % 3;
    for (const TrackSample& s : t.samples) {
      EXPECT_EQ(s.truth[b], t.samples.front().truth[b]);
      EXPECT_EQ(s.truth[c], t.samples.front().truth[c]);
      ASSERT_TRUE(s.trueQuat.has_value());
      EXPECT_NEAR(s.trueQuat->angularDistance(*t.samples.front().trueQuat), 0.0, 1e-9);
    }
    EXPECT_GT(Eigen::AngleAxisd(*t.samples.front().trueQuat).angle(),
              0.3);  // non-trivial orientation
  }
}

// Without metal and noise, the only difference between recorded and reported positions
// is the placement error: the recorded true position is the nominal node, the sensor
// was at nominal + N(0, sd^2) per axis. 432 values estimate the sd to ~3.4 %; 15 % allowed.
TEST(Site, PlacementErrorHasTheRequestedSpread) {
  SiteOptions o = smallOptions(Profile::Ac, 11);
  o.metal = false;
  o.noise = 0.0;
  o.samples = 1;
  o.placementSd = 0.5;
  const Site site = simulateSite(o);
  double ss = 0.0;
  std::size_t n = 0;
  for (const SiteNode& node : site.nodes) {
    const Eigen::Vector3d d = node.measured - node.nominal;
    EXPECT_LT((node.measured - node.actual).norm(), 1e-6);  // the tracker is exact here
    ss += d.squaredNorm();
    n += 3;
  }
  EXPECT_NEAR(std::sqrt(ss / static_cast<double>(n)), 0.5, 0.5 * 0.15);

  o.placementSd = 0.0;
  for (const SiteNode& node : simulateSite(o).nodes)
    EXPECT_LT((node.measured - node.nominal).norm(), 1e-6);
}

TEST(Site, NodeSpreadReflectsPerSampleNoise) {
  SiteOptions o = smallOptions(Profile::Ac, 2);
  o.metal = false;
  o.placementSd = 0.0;
  o.samples = 50;
  const Site site = simulateSite(o);
  for (const SiteNode& node : site.nodes) {
    EXPECT_GT(node.sd.minCoeff(), 0.0);
    // The mean of 50 readings sits within a few standard errors of the truth.
    const Eigen::Vector3d se = node.sd / std::sqrt(50.0);
    for (int k = 0; k < 3; ++k)
      EXPECT_LT(std::abs(node.measured[k] - node.nominal[k]), 6.0 * se[k] + 1e-6);
  }
}

// The bundled cave behaves like the paper's: AC errors up to 40-80 cm with a mean of
// 10-25 cm, growing away from the transmitter, stronger near the projector; DC clearly less.
TEST(Site, RealismTargetsOfTheCave) {
  SiteOptions o;
  o.samples = 5;
  o.tracksPerAxis = 0;
  const Site ac = simulateSite(o);
  o.profile = Profile::Dc;
  const Site dc = simulateSite(o);
  const ErrorStats a = latticeErrorStats(ac);
  const ErrorStats d = latticeErrorStats(dc);
  EXPECT_GE(a.max, 40.0);
  EXPECT_LE(a.max, 80.0);
  EXPECT_GE(a.mean, 10.0);
  EXPECT_LE(a.mean, 25.0);
  EXPECT_LT(d.mean, a.mean / 1.5);
  EXPECT_LT(d.max, a.max);
  EXPECT_GT(
      latticeErrorStatsNear(ac, projectorPositionCm(ac.room), kNearProjectorCm, true).mean,
      1.15 * latticeErrorStatsNear(ac, projectorPositionCm(ac.room), kNearProjectorCm, false).mean);
  // Growth with distance from the transmitter: the far half of the nodes is worse.
  for (const Site* site : {&ac, &dc}) {
    const Eigen::Vector3d tx = site->room.transmitter.position * 100.0;
    std::vector<std::pair<double, double>> byDistance;
    for (const SiteNode& n : site->nodes)
      byDistance.push_back({(n.nominal - tx).norm(), (n.measured - n.nominal).norm()});
    std::sort(byDistance.begin(), byDistance.end());
    double nearSum = 0.0, farSum = 0.0;
    const std::size_t half = byDistance.size() / 2;
    for (std::size_t k = 0; k < byDistance.size(); ++k)
      (k < half ? nearSum : farSum) += byDistance[k].second;
    EXPECT_GT(farSum, 2.0 * nearSum) << profileName(site->options.profile);
  }
}

TEST(Site, RejectsBadOptions) {
  SiteOptions o;
  o.lattice = {{0, 6, 4}};
  EXPECT_THROW(simulateSite(o), std::invalid_argument);
  o = SiteOptions();
  o.samples = 0;
  EXPECT_THROW(simulateSite(o), std::invalid_argument);
  o = SiteOptions();
  o.placementSd = -1.0;
  EXPECT_THROW(simulateSite(o), std::invalid_argument);
  o = SiteOptions();
  o.latticeMax = 300.0;
  EXPECT_THROW(simulateSite(o), std::invalid_argument);
}

TEST(Site, RoomArrangementMovesEachObjectAsAWholeNeverCloser) {
  const Room base = makeCaveRoom(Profile::Ac, true);
  Room moved = base;
  rearrangeRoom(moved, 5);
  ASSERT_EQ(moved.dipoles.size(), base.dipoles.size());
  const Eigen::Vector3d centre(kCaveSize / 2, kCaveSize / 2, kCaveSize / 2);
  for (const RoomObject& object : base.objects) {
    SCOPED_TRACE(object.name);
    Eigen::Vector3d shift = Eigen::Vector3d::Constant(std::nan(""));
    double scale = std::nan("");
    for (std::size_t i = 0; i < base.dipoles.size(); ++i) {
      if (base.dipoles[i].object != object.name) continue;
      const Eigen::Vector3d d = moved.dipoles[i].position - base.dipoles[i].position;
      if (std::isnan(shift.x())) shift = d;
      EXPECT_LT((d - shift).norm(), 1e-12);  // rigid: every dipole moves the same way
      const double norm = base.dipoles[i].polarisability.norm();
      if (norm == 0) continue;
      const double s = moved.dipoles[i].polarisability.norm() / norm;
      if (std::isnan(scale)) scale = s;
      EXPECT_NEAR(s, scale, 1e-12);
      EXPECT_GE(s, 0.5 - 1e-12);
      EXPECT_LE(s, 2.0 + 1e-12);
    }
    EXPECT_LE(shift.cwiseAbs().maxCoeff(), 0.25 * std::sqrt(3.0) + 0.2 + 1e-12);
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    int n = 0;
    for (const InducedDipole& d : base.dipoles)
      if (d.object == object.name) centroid += d.position, ++n;
    centroid /= double(n);
    EXPECT_GE(shift.dot((centroid - centre).normalized()), -1e-12) << "moved towards the cave";
  }
  EXPECT_NE(moved.name, base.name);
  // Arrangement 0 is the documented cave; a seed always gives the same room.
  Room same = base;
  rearrangeRoom(same, 0);
  EXPECT_EQ(same.dipoles[0].position, base.dipoles[0].position);
  Room again = base;
  rearrangeRoom(again, 5);
  for (std::size_t i = 0; i < moved.dipoles.size(); ++i)
    EXPECT_EQ(again.dipoles[i].position, moved.dipoles[i].position);
}
