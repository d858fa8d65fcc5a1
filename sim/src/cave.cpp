#include "fieldcal/sim/cave.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>

#include "fieldcal/sim/random.h"

namespace fieldcal::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Polarisability of a highly permeable sphere of radius a: 4 pi a^3. Objects are sized
// by such an "equivalent radius" (m) and then shaped by axialPolarisability.
// kFerroScale and kEddyScale tune the room's overall strength to the paper's cave
// (docs/SIMULATOR.md reports the resulting error statistics).
constexpr double kFerroScale = 3.6;
constexpr double kEddyScale = 4.2;
double ferroSphere(double radius) { return kFerroScale * 4.0 * kPi * radius * radius * radius; }
// A perfectly conducting sphere in an AC field: -2 pi a^3 (eddy currents oppose the field).
double eddySphere(double radius) { return kEddyScale * -2.0 * kPi * radius * radius * radius; }

void addDipole(Room& room, const std::string& object, const Eigen::Vector3d& position,
               const Eigen::Matrix3d& alpha) {
  room.dipoles.push_back(InducedDipole{object, position, alpha});
}

// An elongated object from `a` to `b` as `count` dipoles along it; `along` and `across`
// are the whole object's polarisabilities, shared equally by its dipoles.
void addRod(Room& room, const std::string& object, const Eigen::Vector3d& a,
            const Eigen::Vector3d& b, int count, double along, double across) {
  const Eigen::Vector3d axis = (b - a).normalized();
  const Eigen::Matrix3d alpha =
      axialPolarisability(axis, along, across) / static_cast<double>(count);
  for (int n = 0; n < count; ++n) {
    const double t = (static_cast<double>(n) + 0.5) / static_cast<double>(count);
    addDipole(room, object, a + t * (b - a), alpha);
  }
}

}  // namespace

const char* profileName(Profile profile) { return profile == Profile::Ac ? "ac" : "dc"; }

bool parseProfile(const std::string& text, Profile& profile) {
  if (text == "ac") {
    profile = Profile::Ac;
    return true;
  }
  if (text == "dc") {
    profile = Profile::Dc;
    return true;
  }
  return false;
}

Room makeCaveRoom(Profile profile, bool metal) {
  const bool ac = profile == Profile::Ac;
  Room room;
  room.name = "cave-2.4m";
  if (ac) {
    // Long-range transmitter on a bracket just outside the upper right front corner,
    // tilted on its mount (the tracker's alignment makes the reported frame the room's).
    room.transmitter.position = Eigen::Vector3d(2.45, 2.50, 2.45);
    room.transmitter.orientation = (Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(-0.20, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  } else {
    // Extended-range transmitter at the middle of the front right edge.
    room.transmitter.position = Eigen::Vector3d(2.50, 1.20, 2.50);
    room.transmitter.orientation =
        Eigen::AngleAxisd(-0.15, Eigen::Vector3d::UnitY()).toRotationMatrix();
  }
  room.transmitter.moment = 1.0;
  if (!metal) return room;

  // Eddy-current strength relative to the ferromagnetic response: AC only.
  const double eddy = ac ? 1.0 : 0.0;
  // The scatterers sit at least ~0.8 m from the lattice and extended ones are finely
  // subdivided, so the distortion varies smoothly on the scale of the node spacing (as
  // in the paper's cave, whose 144-node snapshot corrected to a few cm).

  room.objects.push_back(
      {"projector",
       "CRT projector behind the back wall (steel chassis and transformer: "
       "ferromagnetic; aluminium housing and deflection yoke: eddy currents in AC)"});
  addDipole(room, "projector", Eigen::Vector3d(1.10, 1.25, -1.30),
            axialPolarisability(Eigen::Vector3d::UnitZ(), ferroSphere(0.44), ferroSphere(0.37)));
  addDipole(
      room, "projector", Eigen::Vector3d(1.35, 1.35, -1.40),
      eddy * axialPolarisability(Eigen::Vector3d::UnitX(), eddySphere(0.83), eddySphere(0.70)));

  room.objects.push_back(
      {"floor rebar",
       "steel reinforcement mesh in the concrete slab 35 cm below the floor "
       "(horizontal response; in AC the mesh loops carry eddy currents against vertical fields)"});
  {
    constexpr int kMesh = 7;
    constexpr double kCells = kMesh * kMesh;
    Eigen::Matrix3d alpha = Eigen::Matrix3d::Zero();
    alpha(0, 0) = 16.0 * ferroSphere(0.19) / kCells;
    alpha(2, 2) = alpha(0, 0);
    alpha(1, 1) = 16.0 * (ferroSphere(0.05) + eddy * eddySphere(0.16)) / kCells;
    for (int ix = 0; ix < kMesh; ++ix)
      for (int iz = 0; iz < kMesh; ++iz)
        addDipole(room, "floor rebar", Eigen::Vector3d(-0.3 + 0.5 * ix, -0.35, -0.3 + 0.5 * iz),
                  alpha);
  }

  room.objects.push_back(
      {"ceiling girder",
       "steel I-beam along x, 80 cm above the ceiling over the back of the cave"});
  addRod(room, "ceiling girder", Eigen::Vector3d(-1.0, 3.2, 0.4), Eigen::Vector3d(3.4, 3.2, 0.4), 9,
         5.0 * (ferroSphere(0.24) + eddy * eddySphere(0.10)), 5.0 * ferroSphere(0.10));

  room.objects.push_back(
      {"building columns", "two steel columns of the building behind the cave, floor to ceiling"});
  for (double x : {-0.6, 3.0}) {
    addRod(room, "building columns", Eigen::Vector3d(x, -0.3, -0.8), Eigen::Vector3d(x, 3.3, -0.8),
           8, 4.0 * ferroSphere(0.36), 4.0 * (ferroSphere(0.14) + eddy * eddySphere(0.12)));
  }

  room.objects.push_back(
      {"steel desk", "operator's desk with a steel frame, in front of the cave on the left"});
  addDipole(room, "steel desk", Eigen::Vector3d(0.3, 0.7, 3.2),
            axialPolarisability(Eigen::Vector3d::UnitX(), ferroSphere(0.30), ferroSphere(0.20)));

  if (ac) {
    room.objects.push_back(
        {"lighting truss",
         "aluminium lighting truss along x above the front of the cave: eddy currents only (AC)"});
    addRod(room, "lighting truss", Eigen::Vector3d(-0.5, 3.2, 2.0), Eigen::Vector3d(2.9, 3.2, 2.0),
           9, 7.0 * eddySphere(0.21), 7.0 * eddySphere(0.15));
  }
  return room;
}

void rearrangeRoom(Room& room, std::uint64_t arrangement) {
  if (arrangement == 0) return;
  NormalRng rng(deriveSeed(arrangement, 11));
  const Eigen::Vector3d centre(kCaveSize / 2, kCaveSize / 2, kCaveSize / 2);
  for (const RoomObject& object : room.objects) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    int count = 0;
    for (const InducedDipole& d : room.dipoles)
      if (d.object == object.name) centroid += d.position, ++count;
    if (count == 0) continue;
    centroid /= double(count);
    const Eigen::Vector3d away = (centroid - centre).normalized();
    Eigen::Vector3d along(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5);
    along = 0.5 * (along - along.dot(away) * away);  // up to 25 cm per axis, along the wall
    const Eigen::Vector3d shift = along + 0.2 * rng.uniform() * away;
    const double strength = std::clamp(std::exp(0.35 * rng.normal()), 0.5, 2.0);
    for (InducedDipole& d : room.dipoles) {
      if (d.object != object.name) continue;
      d.position += shift;
      d.polarisability *= strength;
    }
  }
  room.name += " (arrangement " + std::to_string(arrangement) + ")";
}

TrackerModel makeTrackerModel(const Room& room) {
  TrackerModel model;
  model.transmitter = room.transmitter;
  const Eigen::Vector3d centre(kCaveSize / 2, kCaveSize / 2, kCaveSize / 2);
  model.hemisphere = (centre - room.transmitter.position).normalized();
  return model;
}

}  // namespace fieldcal::sim
