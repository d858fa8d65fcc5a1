#include "fieldcal/sim/cave.h"

#include <Eigen/Geometry>

#include <cmath>

namespace fieldcal::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Polarisability of a highly permeable sphere of radius a: 4 pi a^3. Objects are sized
// by such an "equivalent radius" (m) and then shaped by axialPolarisability.
// kFerroScale and kEddyScale tune the room's overall strength to the paper's cave
// (docs/SIMULATOR.md reports the resulting error statistics).
constexpr double kFerroScale = 2.6;
constexpr double kEddyScale = 3.0;
double ferroSphere(double radius) { return kFerroScale * 4.0 * kPi * radius * radius * radius; }
// A perfectly conducting sphere in an AC field: -2 pi a^3 (eddy currents oppose the field).
double eddySphere(double radius) { return kEddyScale * -2.0 * kPi * radius * radius * radius; }

void addDipole(Room& room, const std::string& object, const Eigen::Vector3d& position,
               const Eigen::Matrix3d& alpha) {
  room.dipoles.push_back(InducedDipole{object, position, alpha});
}

// An elongated object from `a` to `b` as `count` dipoles along it, each with the given
// polarisability along and across the axis.
void addRod(Room& room, const std::string& object, const Eigen::Vector3d& a, const Eigen::Vector3d& b, int count,
            double along, double across) {
  const Eigen::Vector3d axis = (b - a).normalized();
  const Eigen::Matrix3d alpha = axialPolarisability(axis, along, across);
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
    room.transmitter.orientation =
        (Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(-0.20, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
  } else {
    // Extended-range transmitter at the middle of the front right edge.
    room.transmitter.position = Eigen::Vector3d(2.50, 1.20, 2.50);
    room.transmitter.orientation = Eigen::AngleAxisd(-0.15, Eigen::Vector3d::UnitY()).toRotationMatrix();
  }
  room.transmitter.moment = 1.0;
  if (!metal) return room;

  // Eddy-current strength relative to the ferromagnetic response: AC only.
  const double eddy = ac ? 1.0 : 0.0;

  room.objects.push_back({"projector",
                          "CRT projector right behind the back wall (steel chassis and transformer: "
                          "ferromagnetic; aluminium housing and deflection yoke: eddy currents in AC)"});
  addDipole(room, "projector", Eigen::Vector3d(1.05, 1.25, -0.45),
            axialPolarisability(Eigen::Vector3d::UnitZ(), ferroSphere(0.24), ferroSphere(0.20)));
  addDipole(room, "projector", Eigen::Vector3d(1.40, 1.40, -0.55),
            eddy * axialPolarisability(Eigen::Vector3d::UnitX(), eddySphere(0.52), eddySphere(0.42)));

  room.objects.push_back({"floor rebar",
                          "steel reinforcement mesh in the concrete slab 25 cm below the floor "
                          "(horizontal response; in AC the mesh loops carry eddy currents against vertical fields)"});
  for (int ix = 0; ix < 4; ++ix) {
    for (int iz = 0; iz < 4; ++iz) {
      const Eigen::Vector3d p(-0.3 + 1.0 * ix, -0.25, -0.3 + 1.0 * iz);
      const double h = ferroSphere(0.19);
      Eigen::Matrix3d alpha = Eigen::Matrix3d::Zero();
      alpha(0, 0) = h;
      alpha(2, 2) = h;
      alpha(1, 1) = ferroSphere(0.05) + eddy * eddySphere(0.16);
      addDipole(room, "floor rebar", p, alpha);
    }
  }

  room.objects.push_back({"ceiling girder",
                          "steel I-beam along x, 70 cm above the ceiling over the back of the cave"});
  addRod(room, "ceiling girder", Eigen::Vector3d(-1.0, 3.1, 0.4), Eigen::Vector3d(3.4, 3.1, 0.4), 5,
         ferroSphere(0.24) + eddy * eddySphere(0.10), ferroSphere(0.10));

  room.objects.push_back({"building columns",
                          "two steel columns of the building behind the cave, floor to ceiling"});
  for (double x : {-0.5, 2.9}) {
    addRod(room, "building columns", Eigen::Vector3d(x, -0.3, -0.7), Eigen::Vector3d(x, 3.3, -0.7), 4,
           ferroSphere(0.36), ferroSphere(0.14) + eddy * eddySphere(0.12));
  }

  room.objects.push_back({"steel desk", "operator's desk with a steel frame, in front of the cave on the left"});
  addDipole(room, "steel desk", Eigen::Vector3d(0.3, 0.7, 3.2),
            axialPolarisability(Eigen::Vector3d::UnitX(), ferroSphere(0.30), ferroSphere(0.20)));

  if (ac) {
    room.objects.push_back({"cave frame",
                            "aluminium frame of the screens (back vertical edges and top back edge): "
                            "non-magnetic, eddy currents only (AC)"});
    addRod(room, "cave frame", Eigen::Vector3d(-0.05, 0.0, -0.05), Eigen::Vector3d(-0.05, 2.4, -0.05), 3,
           eddySphere(0.18), eddySphere(0.10));
    addRod(room, "cave frame", Eigen::Vector3d(2.45, 0.0, -0.05), Eigen::Vector3d(2.45, 2.4, -0.05), 3,
           eddySphere(0.18), eddySphere(0.10));
    addRod(room, "cave frame", Eigen::Vector3d(0.0, 2.45, -0.05), Eigen::Vector3d(2.4, 2.45, -0.05), 3,
           eddySphere(0.18), eddySphere(0.10));
    room.objects.push_back({"lighting truss",
                            "aluminium lighting truss along x above the front of the cave: eddy currents only (AC)"});
    addRod(room, "lighting truss", Eigen::Vector3d(-0.5, 2.85, 2.0), Eigen::Vector3d(2.9, 2.85, 2.0), 5,
           eddySphere(0.21), eddySphere(0.15));
  }
  return room;
}

TrackerModel makeTrackerModel(const Room& room) {
  TrackerModel model;
  model.transmitter = room.transmitter;
  const Eigen::Vector3d centre(kCaveSize / 2, kCaveSize / 2, kCaveSize / 2);
  model.hemisphere = (centre - room.transmitter.position).normalized();
  return model;
}

}  // namespace fieldcal::sim
