#pragma once
/// @file
/// Which one-sided limit to take at a rail station: an element boundary, an end of the
/// structure, a kink of a piecewise-linear profile table. The contact matrices B(s), B_s, B_ss
/// and the profile's slope jump there, and the paper (end of Sec. IV) evaluates them on the
/// element being entered; docs/theory.md, "Switch points: the velocity jump". Away from a station both sides give
/// the same values.

namespace flextrack {

/// The element (or table interval) ahead of a station, at larger rail coordinate, or behind it.
enum class Side : signed char { kBehind = -1, kAhead = +1 };

/// The other side of a station: after a switch point the one entered, if before it the one left.
constexpr Side opposite(Side side) { return side == Side::kAhead ? Side::kBehind : Side::kAhead; }

/// +1 ahead, -1 behind: the sign of a one-sided difference quotient taken on that side.
constexpr int sign(Side side) { return static_cast<int>(side); }

/// The side a travel at speed s_dot enters: ahead when it moves forward (s_dot >= 0, a vehicle
/// at rest counts as forward), behind when it moves back.
constexpr Side sideEntered(double s_dot) { return s_dot < 0 ? Side::kBehind : Side::kAhead; }

}  // namespace flextrack
