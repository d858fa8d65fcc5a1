// The bundled tracking site: a (2.4 m)^3 cave with the metal a real lab has around it
// (a projector behind the back wall, floor rebar, ceiling girders, building columns, a
// steel desk, the cave's own frame). See docs/SIMULATOR.md for the numbers.
#pragma once

#include <cstdint>
#include <string>

#include "fieldcal/sim/room.h"
#include "fieldcal/sim/tracker.h"

namespace fieldcal::sim {

// ac: Polhemus-like (AC field: ferromagnetism plus eddy currents in conductors);
// dc: Ascension-like (pulsed DC, measured after the eddy currents decay: ferromagnetism only).
enum class Profile { Ac, Dc };

const char* profileName(Profile profile);
bool parseProfile(const std::string& text, Profile& profile);

// Cave extent in room coordinates (metres): [0, 2.4]^3, x to the right, y up, z towards
// the front (the viewer); the back wall is z = 0.
constexpr double kCaveSize = 2.4;

// The room as the given profile's tracker sees it: the transmitter of that profile
// (AC: long-range transmitter near the upper right front corner; DC: extended-range
// transmitter at the middle of the front right edge) and the objects' polarisabilities
// for that profile (eddy-current terms only for AC). `metal = false` gives the same
// transmitter in an empty room.
Room makeCaveRoom(Profile profile, bool metal = true);

// Another room of the same kind: every object of `room` moved and resized at random, the
// same way for every profile (seed `arrangement` > 0; 0 leaves the room as it is). Each
// object keeps its shape and moves as a whole, by up to 25 cm along the wall it stands
// by and 0-20 cm further away from the cave (never closer), and its strength is scaled by
// a log-normal factor (sd 0.35, clamped to 0.5-2). Gives rooms whose distortion differs
// in pattern, not only in noise, for judging the automatic model choice.
void rearrangeRoom(Room& room, std::uint64_t arrangement);

// The tracker set up for that room: the transmitter's true pose (the site's alignment
// procedure made the reported frame the room frame) and the hemisphere towards the cave.
TrackerModel makeTrackerModel(const Room& room);

}  // namespace fieldcal::sim
