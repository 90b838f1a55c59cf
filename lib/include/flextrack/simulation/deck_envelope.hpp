#pragma once
/// @file
/// The envelope along the deck (scene key output.envelope, docs/scene-format.md): at every
/// k-th node of each rail (and its two end nodes) the largest and smallest value over the
/// run's output rows of each quantity, with the time of each. A quantity is one function of
/// the state at one rail point (DeckQuantity); the envelope holds the displacement and the
/// acceleration of the rail point along one component and, where the structure has them, the
/// bending moment and shear force of the section through it (makeDeckQuantities).
///
/// Cost: O(points x m1) per output row for the displacement and acceleration (each point's
/// quantity is a row of m1 numbers built from the rail rows of phi_1, as a rail-point probe's)
/// and O(points x (wheels + m1)) for the section forces; no allocation, nothing in proportion
/// to the FE model's size (the section forces' solves with the full stiffness are made once).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "flextrack/algorithm/static_response.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/algorithm/acceleration_cutoff.hpp"
#include "flextrack/simulation/observers.hpp"

namespace flextrack {

/// What the deck envelope keeps (output.envelope).
struct DeckEnvelopeSpec {
  /// The limits of EN 1990 A2.4.4.2.1(4)P on the peak deck acceleration.
  enum class Deck {
    None,            ///< no limit checked
    Ballasted,       ///< 3.5 m/s^2
    DirectFastening  ///< 5.0 m/s^2
  };
  int every = 1;         ///< every k-th rail node (the end nodes always); >= 1
  int component = Uy;    ///< the translation sampled (Ux, Uy, Uz): a rail-point probe's default
  AccelerationCutoff acceleration_cutoff;  ///< the modes the acceleration sums
  Deck deck = Deck::None;
};

/// The limit of `deck` [m/s^2] (0 for Deck::None).
double deckAccelerationLimit(DeckEnvelopeSpec::Deck deck);
/// "ballasted", "direct_fastening", "none": the scene's names.
std::string deckName(DeckEnvelopeSpec::Deck deck);

/// A rail node of the envelope.
struct DeckPoint {
  int rail = 0;   ///< rail index
  int node = 0;   ///< index of the node along the rail (0 .. elements)
  double s = 0;   ///< its rail coordinate sigma [m]
};

/// One quantity of the envelope: a function of the state at each rail point.
class DeckQuantity {
 public:
  virtual ~DeckQuantity() = default;
  /// The column stem with its unit, as cases.csv names it: "displacement [m]".
  virtual const std::string& column() const = 0;
  /// Called once per output row, before value() at its points: a quantity that computes all
  /// its points at once (the section forces) does it here. No allocation.
  virtual void update(const RunState& x) { (void)x; }
  /// The value at point `point` (of the points the quantity was made for) in the state `x`.
  /// No allocation.
  virtual double value(std::size_t point, const RunState& x) const = 0;
};

/// Index of the quantities makeDeckQuantities makes, in column order (the section forces,
/// when the structure has them, follow as kDeckBendingMoment and kDeckShearForce).
enum DeckQuantityIndex { kDeckDisplacement = 0, kDeckAcceleration = 1, kDeckBendingMoment = 2, kDeckShearForce = 3 };

/// The quantities of the envelope at `points`: displacement [m] and acceleration [m/s^2] of
/// the rail point along spec.component (the acceleration summed over the modes of `cutoff`),
/// then the bending moment [N m] and shear force [N] of the section through the rail point
/// normal to the rail, bending and shear along spec.component, by the mode-acceleration method
/// (section_forces.hpp: docs/theory.md, "Section forces: the mode-acceleration method"), when
/// the structure can give them (a stiffness to solve with and support rows); else `why` says
/// why they are left out.
/// @param stiffness the model's factorised stiffness when one is shared (a sweep), else nullptr.
std::vector<std::unique_ptr<DeckQuantity>> makeDeckQuantities(const ReducedModel& model, const DeckEnvelopeSpec& spec,
                                                              const std::vector<DeckPoint>& points,
                                                              const ResolvedCutoff& cutoff,
                                                              std::shared_ptr<const StaticStiffness> stiffness,
                                                              std::string& why);

/// The largest and smallest value of a quantity at a point and their first times.
struct DeckExtremes {
  double max = 0, t_max = 0;  ///< [unit], [s]
  double min = 0, t_min = 0;
};

/// The rail nodes of the envelope: nodes 0, k, 2k, ... of each rail and its last node.
/// @throws std::invalid_argument naming output.envelope.every if it is below 1.
std::vector<DeckPoint> deckPoints(const ContactKinematics& contact, int every);

/// Keeps the envelope along the deck at the output rows (RunObserver::record).
class DeckEnvelope final : public RunObserver {
 public:
  /// @param stiffness the model's factorised stiffness for the section forces when one is
  ///   shared (the cases of a sweep), else nullptr (the envelope factorises its own).
  /// @throws std::invalid_argument naming output.envelope.every or .component on bad input.
  DeckEnvelope(const ReducedModel& model, const DeckEnvelopeSpec& spec,
               std::shared_ptr<const StaticStiffness> stiffness = nullptr);
  bool record(const RunState& x, const Eigen::VectorXd& row) override;

  const DeckEnvelopeSpec& spec() const { return spec_; }
  const std::vector<DeckPoint>& points() const { return points_; }
  std::size_t numQuantities() const { return quantities_.size(); }
  const std::string& column(std::size_t q) const { return quantities_[q]->column(); }
  /// Extremes of quantity q at point p (valid when rows() > 0).
  const DeckExtremes& at(std::size_t q, std::size_t p) const { return extremes_[q * points_.size() + p]; }
  long rows() const { return rows_; }
  /// The acceleration's cutoff on the model (its warning, rule and mask).
  const ResolvedCutoff& cutoff() const { return cutoff_; }
  /// More than one rail: envelope.csv has a rail column.
  bool severalRails() const { return several_rails_; }
  /// Why the envelope holds no section forces (empty when it holds them).
  const std::string& sectionForcesLeftOut() const { return sections_left_out_; }

 private:
  DeckEnvelopeSpec spec_;
  std::vector<DeckPoint> points_;
  ResolvedCutoff cutoff_;
  std::vector<std::unique_ptr<DeckQuantity>> quantities_;
  std::vector<DeckExtremes> extremes_;  // quantity-major: q * points + p
  long rows_ = 0;
  bool several_rails_ = false;
  std::string sections_left_out_;
};

}  // namespace flextrack
