#include "flextrack/simulation/deck_envelope.hpp"

#include "flextrack/algorithm/section_forces.hpp"

#include <stdexcept>

namespace flextrack {

namespace {

/// The displacement (order 0) or acceleration (order 2) of a rail point along one component:
/// r . eta_1 or r . eta_1'' with r = sum_c N(component, c) phi_1(dof_c, :), the row a
/// rail-point probe of that quantity has (run_setup.cpp, probeRows), masked by the cutoff.
class RailPointModal final : public DeckQuantity {
 public:
  RailPointModal(const ReducedModel& model, int component, const std::vector<DeckPoint>& points, int order,
                 const Eigen::VectorXd& mask)
      : name_(order == 0 ? "displacement [m]" : "acceleration [m/s^2]"), m1_(model.m1()), order_(order) {
    const ContactKinematics& ck = model.contact();
    rows_.reserve(points.size());
    for (const DeckPoint& p : points) {
      // The element ahead of the node, as a probe's stencil takes it, except at the rail's
      // last node, where only the element behind lies on the structure.
      const Side side = p.node + 1 < static_cast<int>(ck.stations(p.rail).size()) ? Side::kAhead : Side::kBehind;
      WheelStencil st;
      ck.railPointStencil(p.rail, p.s, side, st);
      Eigen::VectorXd r = Eigen::VectorXd::Zero(m1_);
      for (int c = 0; c < 12; ++c)
        if (st.dof[c] >= 0) r += st.N(component, c) * model.phi1Row(st.dof[c]).transpose();
      if (order == 2) r = r.cwiseProduct(mask);
      rows_.push_back(std::move(r));
    }
  }
  const std::string& column() const override { return name_; }
  double value(std::size_t point, const RunState& x) const override {
    return rows_[point].dot(order_ == 0 ? x.eta.head(m1_) : x.eta_ddot.head(m1_));
  }

 private:
  std::string name_;
  int m1_, order_;
  std::vector<Eigen::VectorXd> rows_;  // one aligned vector per point (the probe's r1)
};

/// The bending moment or shear force of the sections through the points, all evaluated at
/// once per row (SectionForces::evaluate).
class RailSectionForce final : public DeckQuantity {
 public:
  RailSectionForce(const ReducedModel& model, Section::Kind kind, int component, const std::vector<DeckPoint>& points,
                   std::shared_ptr<const StaticStiffness> stiffness)
      : name_(kind == Section::Kind::BendingMoment ? "bending_moment [N m]" : "shear_force [N]"),
        forces_(model, sections(model, kind, component, points), {}, std::move(stiffness)),
        values_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(points.size()))) {}
  const std::string& column() const override { return name_; }
  void update(const RunState& x) override { forces_.evaluate(x.ws, x.rec, x.eta_dot, x.eta_ddot, x.t, values_); }
  double value(std::size_t point, const RunState&) const override { return values_[static_cast<Eigen::Index>(point)]; }

 private:
  static std::vector<Section> sections(const ReducedModel& model, Section::Kind kind, int component,
                                       const std::vector<DeckPoint>& points) {
    std::vector<Section> out;
    for (const DeckPoint& p : points) out.push_back(railSection(model, kind, p.rail, p.s, component));
    return out;
  }
  std::string name_;
  SectionForces forces_;
  Eigen::VectorXd values_;
};

}  // namespace

double deckAccelerationLimit(DeckEnvelopeSpec::Deck deck) {
  switch (deck) {
    case DeckEnvelopeSpec::Deck::Ballasted: return 3.5;        // EN 1990 A2.4.4.2.1(4)P, gamma_bt
    case DeckEnvelopeSpec::Deck::DirectFastening: return 5.0;  // gamma_df
    case DeckEnvelopeSpec::Deck::None: return 0;
  }
  return 0;
}

std::string deckName(DeckEnvelopeSpec::Deck deck) {
  switch (deck) {
    case DeckEnvelopeSpec::Deck::Ballasted: return "ballasted";
    case DeckEnvelopeSpec::Deck::DirectFastening: return "direct_fastening";
    case DeckEnvelopeSpec::Deck::None: return "none";
  }
  return "none";
}

std::vector<std::unique_ptr<DeckQuantity>> makeDeckQuantities(const ReducedModel& model, const DeckEnvelopeSpec& spec,
                                                              const std::vector<DeckPoint>& points,
                                                              const ResolvedCutoff& cutoff,
                                                              std::shared_ptr<const StaticStiffness> stiffness,
                                                              std::string& why) {
  std::vector<std::unique_ptr<DeckQuantity>> q;
  q.push_back(std::make_unique<RailPointModal>(model, spec.component, points, 0, cutoff.mask));  // kDeckDisplacement
  q.push_back(std::make_unique<RailPointModal>(model, spec.component, points, 2, cutoff.mask));  // kDeckAcceleration
  why.clear();
  try {  // kDeckBendingMoment, kDeckShearForce: where the structure has a static solution and supports
    auto m = std::make_unique<RailSectionForce>(model, Section::Kind::BendingMoment, spec.component, points, stiffness);
    auto v = std::make_unique<RailSectionForce>(model, Section::Kind::ShearForce, spec.component, points, stiffness);
    q.push_back(std::move(m));
    q.push_back(std::move(v));
  } catch (const std::invalid_argument& e) {
    why = e.what();
  }
  return q;
}

std::vector<DeckPoint> deckPoints(const ContactKinematics& ck, int every) {
  if (every < 1)
    throw std::invalid_argument("output.envelope.every: found " + std::to_string(every) +
                                ", expected an integer >= 1 (every k-th rail node)");
  std::vector<DeckPoint> out;
  for (int r = 0; r < static_cast<int>(ck.rails().size()); ++r) {
    const std::vector<double>& st = ck.stations(r);
    const int last = static_cast<int>(st.size()) - 1;
    for (int i = 0; i <= last; i += every) out.push_back({r, i, st[i]});
    if (last % every != 0) out.push_back({r, last, st[last]});
  }
  return out;
}

DeckEnvelope::DeckEnvelope(const ReducedModel& model, const DeckEnvelopeSpec& spec,
                           std::shared_ptr<const StaticStiffness> stiffness)
    : spec_(spec), points_(deckPoints(model.contact(), spec.every)) {
  if (spec.component < 0 || spec.component > 2)
    throw std::invalid_argument("output.envelope.component: found " + std::to_string(spec.component) +
                                ", expected a translation (Ux, Uy, Uz)");
  cutoff_ = resolveCutoff(spec.acceleration_cutoff, model.structureModes(), "output.envelope");
  quantities_ = makeDeckQuantities(model, spec, points_, cutoff_, std::move(stiffness), sections_left_out_);
  extremes_.assign(quantities_.size() * points_.size(), DeckExtremes{});
  several_rails_ = model.contact().rails().size() > 1;
}

bool DeckEnvelope::record(const RunState& x, const Eigen::VectorXd&) {
  const bool first = rows_ == 0;
  const std::size_t np = points_.size();
  for (std::size_t q = 0; q < quantities_.size(); ++q) {
    DeckQuantity& quantity = *quantities_[q];
    quantity.update(x);
    for (std::size_t p = 0; p < np; ++p) {
      const double v = quantity.value(p, x);
      DeckExtremes& e = extremes_[q * np + p];
      if (first || v > e.max) e.max = v, e.t_max = x.t;  // the first occurrence on ties, as ColumnEnvelope
      if (first || v < e.min) e.min = v, e.t_min = x.t;
    }
  }
  ++rows_;
  return true;
}

}  // namespace flextrack
