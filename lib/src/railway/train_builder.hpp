#pragma once
// The assembly of a train of coaches from rigid bodies and springs, shared by the planar
// coach (coach.cpp) and the spatial one (coach_3d.cpp; flextrack/railway/coach.hpp,
// docs/theory.md, "Rail vehicles"). Internal to the library: not installed.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flextrack/railway/coach.hpp"
#include "flextrack/railway/suspension.hpp"

namespace flextrack::detail {

/// The layout under construction: bodies and springs, the rail frame, the part names.
/// Planar (half_gauge 0): car bodies and bogies bounce and pitch, one wheel per wheelset.
/// Spatial (half_gauge > 0): they roll too, every wheelset has a left and a right wheel at
/// -+ half_gauge along the lateral l = e x n, and each suspension element of the planar coach
/// is two springs, one per side, of half its stiffness and damping.
struct TrainBuilder {
  SuspensionLayout layout;
  RailVehicle out;
  Eigen::Vector3d origin, e, n, l;  ///< the centre line at rail coordinate 0; travel, vertical, lateral
  int vertical = 1, pitch = 5, roll = -1;  ///< Component indices (roll: spatial only)
  double half_gauge = 0;                   ///< [m]; 0: planar
  double contact_stiffness = 0;
  std::vector<double> wheel_contact_stiffness;  ///< per wheel, replaces contact_stiffness

  bool spatial() const { return half_gauge > 0; }
  Eigen::Vector3d at(double sigma) const { return origin + sigma * e; }
  /// The contact stiffness of the next wheel (0: rigid contact).
  double nextContactStiffness() const;
  /// A car body or bogie at rail coordinate sigma: bounce and pitch (and roll).
  int addRigid(double sigma, double mass, double pitch_inertia, double roll_inertia);
  /// A spring along n between lever arms x_a e + y_a l on a and x_b e + y_b l on b.
  void addSpring(int a, double xa, double ya, int b, double xb, double yb, double k, double c);
  /// A suspension element between the points x_a e of a and x_b e of b: one spring (planar),
  /// or two of k / 2, c / 2 at lateral -+ y on both bodies (spatial).
  void addSuspension(int a, double xa, int b, double xb, double y, double k, double c);
  /// A wheelset at sigma under `bogie` (lever arm x from its centre) with its wheels (planar:
  /// coach.cpp; spatial: coach_3d.cpp). Returns its named nodes.
  std::vector<std::pair<std::string, int>> addWheelset(double sigma, int bogie, double x, const CoachSpec& c,
                                                      const std::string& name);
  std::vector<std::pair<std::string, int>> addWheelset3d(double sigma, int bogie, double x, const CoachSpec& c,
                                                        const std::string& name);
  /// A bogie at sigma with its two wheelsets (names numbered on from the ones given so far).
  int addBogie(double sigma, const CoachSpec& c);
};

/// Check the train's inputs and the coaches', and build its bodies and springs into `t` (whose
/// frame and half gauge are set). @throws std::invalid_argument (coach.hpp).
void buildTrain(TrainBuilder& t, const TrainSpec& train);

/// The Component index of a unit vector along a coordinate axis, or -1.
int axisOf(const Eigen::Vector3d& v);

}  // namespace flextrack::detail
