#include "series/moving_mass.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

namespace flextrack::validation::series {

namespace {

void require(bool ok, const std::string& what, double got) {
  if (!ok) throw std::invalid_argument(what + ", got " + std::to_string(got));
}

/// Modal basis seen by the integrator: shapes, modal mass mu_b, frequencies, damping.
class Basis {
 public:
  virtual ~Basis() = default;
  virtual int size() const = 0;
  virtual double length() const = 0;
  virtual double modalMass() const = 0;  // mu_b = rho int phi_j^2 dx
  virtual double omega(int j) const = 0;
  virtual double zeta() const = 0;
  virtual bool freeFree() const = 0;
  virtual double referenceOmega() const = 0;
  /// phi, phi', phi'' at x (clamped to [0, L] against rounding of v t + d).
  virtual void eval(double x, Eigen::Ref<Eigen::VectorXd> phi, Eigen::Ref<Eigen::VectorXd> dphi,
                    Eigen::Ref<Eigen::VectorXd> ddphi) const = 0;
};

class SineBasis final : public Basis {
 public:
  SineBasis(const PinnedBeam& beam, int n) : beam_(beam), n_(n) {}
  int size() const override { return n_; }
  double length() const override { return beam_.length; }
  double modalMass() const override { return 0.5 * beam_.rho * beam_.length; }
  double omega(int j) const override { return beam_.omega(j + 1); }
  double zeta() const override { return beam_.zeta; }
  bool freeFree() const override { return false; }
  double referenceOmega() const override { return beam_.omega(1); }
  void eval(double x, Eigen::Ref<Eigen::VectorXd> phi, Eigen::Ref<Eigen::VectorXd> dphi,
            Eigen::Ref<Eigen::VectorXd> ddphi) const override {
    const double L = beam_.length;
    x = std::clamp(x, 0.0, L);
    // phi_n = sin(n theta), theta = pi x / L. The trigonometric calls dominate the cost at large N,
    // so sin(n theta), cos(n theta) come from the rotation recurrence
    //   c_{n+1} = c_n c_1 - s_n s_1,  s_{n+1} = s_n c_1 + c_n s_1,
    // whose rounding grows like n eps (<= 1e-13 for n <= 400), resynchronised with direct calls
    // every 32 terms so that it stays at ~32 eps for any N.
    const double theta = std::numbers::pi * x / L;
    const double c1 = std::cos(theta), s1 = std::sin(theta);
    double s = 0.0, c = 1.0;
    for (int j = 0; j < n_; ++j) {
      const int n = j + 1;
      if (j % 32 == 0) {
        s = std::sin(n * theta);
        c = std::cos(n * theta);
      } else {
        const double s_next = s * c1 + c * s1;
        c = c * c1 - s * s1;
        s = s_next;
      }
      const double k = n * std::numbers::pi / L;
      phi[j] = s;
      dphi[j] = k * c;
      ddphi[j] = -k * k * s;
    }
  }

 private:
  PinnedBeam beam_;
  int n_;
};

class FreeFreeBasis final : public Basis {
 public:
  FreeFreeBasis(const FreeBeam& beam, int n_flexible) : modes_(beam, n_flexible) {}
  int size() const override { return modes_.size(); }
  double length() const override { return modes_.beam().length; }
  double modalMass() const override { return modes_.beam().rho * modes_.beam().length; }
  double omega(int j) const override { return modes_.omega(j); }
  double zeta() const override { return modes_.beam().zeta; }
  bool freeFree() const override { return true; }
  double referenceOmega() const override { return modes_.omega(2); }
  void eval(double x, Eigen::Ref<Eigen::VectorXd> phi, Eigen::Ref<Eigen::VectorXd> dphi,
            Eigen::Ref<Eigen::VectorXd> ddphi) const override {
    modes_.evaluate(std::clamp(x, 0.0, length()), phi, dphi, ddphi);
  }

 private:
  FreeFreeModes modes_;
};

// r(x), r'(x), r''(x) of the rail profile (sum of harmonics).
struct ProfileAt {
  double r = 0.0, r_x = 0.0, r_xx = 0.0;
};
ProfileAt profileAt(const std::vector<ProfileHarmonic>& h, double x) {
  ProfileAt p;
  for (const ProfileHarmonic& c : h) {
    const double k = 2.0 * std::numbers::pi / c.wavelength, a = k * x + c.phase;
    p.r += c.amplitude * std::sin(a);
    p.r_x += c.amplitude * k * std::cos(a);
    p.r_xx -= c.amplitude * k * k * std::sin(a);
  }
  return p;
}

void validateWheels(const std::vector<Wheel>& wheels) {
  for (std::size_t k = 0; k < wheels.size(); ++k) {
    const std::string w = "wheels[" + std::to_string(k) + "].";
    require(std::isfinite(wheels[k].mass) && wheels[k].mass >= 0, w + "mass: expected a finite value >= 0", wheels[k].mass);
    require(std::isfinite(wheels[k].load), w + "load: expected a finite value", wheels[k].load);
    require(std::isfinite(wheels[k].offset), w + "offset: expected a finite value", wheels[k].offset);
  }
}

/// The time-varying modal system of the file comment, its integration and its output.
class Engine {
 public:
  Engine(const Basis& basis, const std::vector<Wheel>& wheels, const MovingMassOptions& opt)
      : b_(basis), wheels_(wheels), opt_(opt), n_(basis.size()), mu_(basis.modalMass()),
        omega_(n_), phi_(n_), dphi_(n_), ddphi_(n_), rhs_(n_),
        V_(n_, static_cast<Eigen::Index>(wheels.size())),
        S_(static_cast<Eigen::Index>(wheels.size()), static_cast<Eigen::Index>(wheels.size())),
        small_llt_(static_cast<Eigen::Index>(wheels.size())), u_(static_cast<Eigen::Index>(wheels.size())),
        q_(n_), qd_(n_), qdd_(n_), active_(wheels.size(), 0) {
    for (int j = 0; j < n_; ++j) omega_[j] = b_.omega(j);
  }

  double position(std::size_t k, double t) const { return opt_.speed * t + wheels_[k].offset; }
  bool onBeam(std::size_t k, double t) const {
    const double x = position(k, t);
    return x >= 0.0 && x <= b_.length();
  }
  void setActiveAt(double t) {
    for (std::size_t k = 0; k < wheels_.size(); ++k) active_[k] = onBeam(k, t) ? 1 : 0;
  }

  /// q'' from M q'' = F - C q' - K q with the current active set; no allocation.
  /// M = mu_b I + V V^T with V = [sqrt(m_k) phi_k] (N x n_w, zero columns for wheels off the beam),
  /// solved by the Sherman-Morrison-Woodbury identity
  ///   M^{-1} r = (r - V (mu_b I + V^T V)^{-1} V^T r) / mu_b,
  /// an n_w x n_w SPD solve: O(N n_w^2) per call instead of O(N^3).
  void acceleration(double t, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                    Eigen::Ref<Eigen::VectorXd> qdd) {
    const double v = opt_.speed;
    const double zeta = b_.zeta();
    // Beam part: -mu_b (2 zeta omega_j q_j' + omega_j^2 q_j).
    rhs_ = -mu_ * (2.0 * zeta * omega_.array() * qd.array() + omega_.array().square() * q.array()).matrix();
    bool any = false;
    V_.setZero();
    for (std::size_t k = 0; k < wheels_.size(); ++k) {
      if (!active_[k]) continue;
      any = true;
      const Wheel& w = wheels_[k];
      b_.eval(position(k, t), phi_, dphi_, ddphi_);
      // F - (C - C_beam) q' - (K - K_beam) q = -phi_k [W_k + m_k (2 v phi'_k.q' + v^2 phi''_k.q
      // + v^2 r''(x_k))], the last term the rail profile's (file comment).
      const double r_xx = opt_.profile.empty() ? 0.0 : profileAt(opt_.profile, position(k, t)).r_xx;
      rhs_ -= (w.load + w.mass * (2.0 * v * dphi_.dot(qd) + v * v * ddphi_.dot(q) + v * v * r_xx)) * phi_;
      V_.col(static_cast<Eigen::Index>(k)) = std::sqrt(w.mass) * phi_;
    }
    if (!any) {
      qdd = rhs_ / mu_;
      return;
    }
    S_.setIdentity();
    S_ *= mu_;
    S_.noalias() += V_.transpose() * V_;
    small_llt_.compute(S_);
    u_.noalias() = V_.transpose() * rhs_;
    u_ = small_llt_.solve(u_);
    qdd = rhs_;
    qdd.noalias() -= V_ * u_;
    qdd /= mu_;
  }

  void matrices(double t, ModalMatrices& out) {
    setActiveAt(t);
    const double v = opt_.speed;
    out.M = mu_ * Eigen::MatrixXd::Identity(n_, n_);
    out.C = (2.0 * mu_ * b_.zeta() * omega_).asDiagonal();
    out.K = (mu_ * omega_.array().square()).matrix().asDiagonal();
    out.F = Eigen::VectorXd::Zero(n_);
    for (std::size_t k = 0; k < wheels_.size(); ++k) {
      if (!active_[k]) continue;
      const Wheel& w = wheels_[k];
      b_.eval(position(k, t), phi_, dphi_, ddphi_);
      out.M.noalias() += w.mass * phi_ * phi_.transpose();
      out.C.noalias() += 2.0 * v * w.mass * phi_ * dphi_.transpose();
      out.K.noalias() += v * v * w.mass * phi_ * ddphi_.transpose();
      out.F -= w.load * phi_;
      if (!opt_.profile.empty()) out.F -= w.mass * v * v * profileAt(opt_.profile, position(k, t)).r_xx * phi_;
    }
  }

  MovingMassResult run(const Eigen::Ref<const Eigen::VectorXd>& times, const Eigen::Ref<const Eigen::VectorXd>& x_out);

 private:
  /// Free flight of free-free wheels after exit: height, rate and time of the exit (t < 0: on
  /// the beam so far).
  struct Exits {
    std::vector<double> z, zd, t;
  };

  static int gslRhs(double s, const double y[], double f[], void* params);
  void checkRunInputs(const Eigen::Ref<const Eigen::VectorXd>& times, const Eigen::Ref<const Eigen::VectorXd>& x_out) const;
  void setScales(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  std::vector<double> switchTimes() const;
  MovingMassResult emptyResult(const Eigen::Ref<const Eigen::VectorXd>& times, Eigen::Index nx) const;
  Eigen::MatrixXd outputShapes(const Eigen::Ref<const Eigen::VectorXd>& x_out);
  void recordExits(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Exits& exits);
  void recordSample(Eigen::Index idx, double T, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                    const Eigen::MatrixXd& shapes, const Exits& exits, MovingMassResult& r);
  void recordWheel(Eigen::Index idx, std::size_t k, double T, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                   const Exits& exits, MovingMassResult& r, double& momentum);

  const Basis& b_;
  const std::vector<Wheel>& wheels_;
  const MovingMassOptions& opt_;
  int n_;
  double mu_;
  Eigen::VectorXd omega_, phi_, dphi_, ddphi_, rhs_;
  Eigen::MatrixXd V_, S_;
  Eigen::LLT<Eigen::MatrixXd> small_llt_;
  Eigen::VectorXd u_;
  Eigen::VectorXd q_, qd_, qdd_;
  std::vector<char> active_;
  double q_ref_ = 1.0, w_ref_ = 1.0;
};

// Scaled state y = [q / q_ref; q' / (q_ref w_ref)], scaled time s = w_ref t, so that y and dy/ds are
// O(1) and one eps_abs = eps_rel serves both halves of the state:
//   dy_q/ds = y_v,   dy_v/ds = q'' / (q_ref w_ref^2).
int Engine::gslRhs(double s, const double y[], double f[], void* params) {
  Engine& e = *static_cast<Engine*>(params);
  const int n = e.n_;
  const double t = s / e.w_ref_;
  Eigen::Map<const Eigen::VectorXd> yq(y, n), yv(y + n, n);
  e.q_ = e.q_ref_ * yq;
  e.qd_ = (e.q_ref_ * e.w_ref_) * yv;
  e.acceleration(t, e.q_, e.qd_, e.qdd_);
  Eigen::Map<Eigen::VectorXd> fq(f, n), fv(f + n, n);
  fq = yv;
  fv = e.qdd_ / (e.q_ref_ * e.w_ref_ * e.w_ref_);
  return e.qdd_.allFinite() ? GSL_SUCCESS : GSL_EBADFUNC;
}

void Engine::checkRunInputs(const Eigen::Ref<const Eigen::VectorXd>& times,
                            const Eigen::Ref<const Eigen::VectorXd>& x_out) const {
  const double L = b_.length();
  const double v = opt_.speed;
  for (Eigen::Index i = 0; i < times.size(); ++i)
    require(std::isfinite(times[i]) && times[i] >= 0, "times[" + std::to_string(i) + "]: expected a finite time >= 0", times[i]);
  for (Eigen::Index j = 0; j < x_out.size(); ++j)
    require(x_out[j] >= 0 && x_out[j] <= L, "x_out[" + std::to_string(j) + "]: expected a position in [0, L]", x_out[j]);
  require(opt_.q0.size() == 0 || opt_.q0.size() == n_,
          "options.q0: expected size 0 or the number of modes " + std::to_string(n_), double(opt_.q0.size()));
  require(opt_.q_dot0.size() == 0 || opt_.q_dot0.size() == n_,
          "options.q_dot0: expected size 0 or the number of modes " + std::to_string(n_), double(opt_.q_dot0.size()));
  if (b_.freeFree())
    for (std::size_t k = 0; k < wheels_.size(); ++k)
      require(wheels_[k].offset >= 0 && (wheels_[k].offset < L || v == 0.0),
              "wheels[" + std::to_string(k) + "].offset: a free-free beam needs every wheel on the beam at t = 0 "
              "(offset in [0, L), or [0, L] when parked)",
              wheels_[k].offset);
}

// Scales: w_ref the first flexible frequency; q_ref the largest of the initial state and the
// first-mode static response to the total load.
void Engine::setScales(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  w_ref_ = b_.referenceOmega();
  double load = 0.0;
  for (const Wheel& w : wheels_) load += std::abs(w.load);
  q_ref_ = std::max({q.lpNorm<Eigen::Infinity>(), qd.lpNorm<Eigen::Infinity>() / w_ref_, load / (mu_ * w_ref_ * w_ref_)});
  if (!(q_ref_ > 0.0)) q_ref_ = 1.0;  // zero state and no load: the solution is identically zero
}

// Entry and exit times (t > 0), the boundaries of the segments with a fixed active set, from
// t = 0 and closed by +infinity.
std::vector<double> Engine::switchTimes() const {
  const double L = b_.length();
  const double v = opt_.speed;
  std::vector<double> bounds{0.0};
  if (v > 0.0)
    for (const Wheel& w : wheels_)
      for (double te : {-w.offset / v, (L - w.offset) / v})
        if (te > 0.0) bounds.push_back(te);
  std::sort(bounds.begin(), bounds.end());
  bounds.erase(std::unique(bounds.begin(), bounds.end()), bounds.end());
  bounds.push_back(std::numeric_limits<double>::infinity());
  return bounds;
}

MovingMassResult Engine::emptyResult(const Eigen::Ref<const Eigen::VectorXd>& times, Eigen::Index nx) const {
  const Eigen::Index nt = times.size();
  const auto nw = static_cast<Eigen::Index>(wheels_.size());
  MovingMassResult r;
  r.time = times;
  r.deflection = Eigen::MatrixXd::Zero(nt, nx);
  r.elastic_deflection = Eigen::MatrixXd::Zero(nt, nx);
  r.wheel_position = Eigen::MatrixXd::Zero(nt, nw);
  r.wheel_height = Eigen::MatrixXd::Zero(nt, nw);
  r.wheel_profile = Eigen::MatrixXd::Zero(nt, nw);
  r.wheel_velocity = Eigen::MatrixXd::Zero(nt, nw);
  r.contact_force = Eigen::MatrixXd::Zero(nt, nw);
  r.force_reliable = Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(nt, nw, true);
  r.q = Eigen::MatrixXd::Zero(nt, n_);
  r.q_dot = Eigen::MatrixXd::Zero(nt, n_);
  r.momentum = Eigen::VectorXd::Zero(nt);
  return r;
}

// Shapes at the output points (one row per point).
Eigen::MatrixXd Engine::outputShapes(const Eigen::Ref<const Eigen::VectorXd>& x_out) {
  Eigen::MatrixXd shapes(x_out.size(), n_);
  for (Eigen::Index j = 0; j < x_out.size(); ++j) {
    b_.eval(x_out[j], phi_, dphi_, ddphi_);
    shapes.row(j) = phi_.transpose();
  }
  return shapes;
}

// Wheels leaving a free-free beam at t: freeze their free-flight state (left limit).
void Engine::recordExits(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Exits& exits) {
  const double L = b_.length();
  for (std::size_t k = 0; k < wheels_.size(); ++k) {
    if (b_.freeFree() && active_[k] && exits.t[k] < 0 && position(k, t) >= L * (1.0 - 1e-14)) {
      b_.eval(L, phi_, dphi_, ddphi_);
      exits.z[k] = phi_.dot(q);
      exits.zd[k] = phi_.dot(qd) + opt_.speed * dphi_.dot(q);
      exits.t[k] = t;
    }
  }
}

// Output sample idx at time T with the closed rule 0 <= x_k <= L (left limit at an exit, right
// limit at an entry).
void Engine::recordSample(Eigen::Index idx, double T, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                          const Eigen::MatrixXd& shapes, const Exits& exits, MovingMassResult& r) {
  const int first_elastic = b_.freeFree() ? 2 : 0;
  setActiveAt(T);
  acceleration(T, q, qd, qdd_);
  r.q.row(idx) = q.transpose();
  r.q_dot.row(idx) = qd.transpose();
  r.deflection.row(idx) = (shapes * q).transpose();
  r.elastic_deflection.row(idx) =
      (shapes.rightCols(n_ - first_elastic) * q.tail(n_ - first_elastic)).transpose();
  double momentum = mu_ * (b_.freeFree() ? qd[0] : 0.0);  // rho int w_t dx = rho L q_0' (free-free)
  for (std::size_t k = 0; k < wheels_.size(); ++k) recordWheel(idx, k, T, q, qd, exits, r, momentum);
  if (b_.freeFree()) r.momentum[idx] = momentum;
}

// Wheel k at output sample idx: on the beam, in free flight after leaving a free-free beam, or
// on the rigid ground off a pinned beam. Adds the wheel's momentum to `momentum`.
void Engine::recordWheel(Eigen::Index idx, std::size_t k, double T, const Eigen::VectorXd& q,
                         const Eigen::VectorXd& qd, const Exits& exits, MovingMassResult& r, double& momentum) {
  const double L = b_.length();
  const double v = opt_.speed;
  const double x = position(k, T);
  r.wheel_position(idx, k) = x;
  const ProfileAt pr = profileAt(opt_.profile, x);
  r.wheel_profile(idx, k) = pr.r;
  if (active_[k]) {
    b_.eval(x, phi_, dphi_, ddphi_);
    const double z = phi_.dot(q) + pr.r;
    const double zd = phi_.dot(qd) + v * dphi_.dot(q) + v * pr.r_x;
    const double zdd = phi_.dot(qdd_) + 2.0 * v * dphi_.dot(qd) + v * v * ddphi_.dot(q) + v * v * pr.r_xx;
    r.wheel_height(idx, k) = z;
    r.wheel_velocity(idx, k) = zd;
    r.contact_force(idx, k) = wheels_[k].load + wheels_[k].mass * zdd;
    if (!b_.freeFree())
      r.force_reliable(idx, k) = x >= opt_.support_margin * L && x <= (1.0 - opt_.support_margin) * L;
    momentum += wheels_[k].mass * zd;
  } else if (b_.freeFree()) {
    // Left the beam: free flight (no force in free space other than the load W_k).
    const double dt = T - exits.t[k];
    const double acc = -wheels_[k].load / std::max(wheels_[k].mass, std::numeric_limits<double>::min());
    const double a = wheels_[k].mass > 0 ? acc : 0.0;
    r.wheel_height(idx, k) = exits.z[k] + exits.zd[k] * dt + 0.5 * a * dt * dt;
    r.wheel_velocity(idx, k) = exits.zd[k] + a * dt;
    r.contact_force(idx, k) = 0.0;
    momentum += wheels_[k].mass * r.wheel_velocity(idx, k);
  } else {
    // Rigid ground off a pinned beam: z = r, the ground carries the load and the profile's inertia.
    r.wheel_height(idx, k) = pr.r;
    r.wheel_velocity(idx, k) = v * pr.r_x;
    r.contact_force(idx, k) = wheels_[k].load + wheels_[k].mass * v * v * pr.r_xx;
  }
}

// Integrates segment by segment (the active set is fixed between entry and exit times, and the
// integrator restarts at each) and records the samples in time order.
MovingMassResult Engine::run(const Eigen::Ref<const Eigen::VectorXd>& times, const Eigen::Ref<const Eigen::VectorXd>& x_out) {
  checkRunInputs(times, x_out);
  const double L = b_.length();
  const double v = opt_.speed;
  const std::size_t nw = wheels_.size();
  const Eigen::Index nt = times.size();
  Eigen::VectorXd q = opt_.q0.size() ? Eigen::VectorXd(opt_.q0) : Eigen::VectorXd::Zero(n_);
  Eigen::VectorXd qd = opt_.q_dot0.size() ? Eigen::VectorXd(opt_.q_dot0) : Eigen::VectorXd::Zero(n_);
  setScales(q, qd);
  const std::vector<double> bounds = switchTimes();
  const double t_span = v > 0.0 ? L / v : 1.0;
  auto segmentMid = [&](std::size_t seg) {
    return std::isinf(bounds[seg + 1]) ? bounds[seg] + t_span : 0.5 * (bounds[seg] + bounds[seg + 1]);
  };
  Exits exits{std::vector<double>(nw, 0.0), std::vector<double>(nw, 0.0), std::vector<double>(nw, -1.0)};
  MovingMassResult r = emptyResult(times, x_out.size());
  const Eigen::MatrixXd shapes = outputShapes(x_out);

  std::vector<double> y(2 * n_);
  Eigen::Map<Eigen::VectorXd> yq(y.data(), n_), yv(y.data() + n_, n_);
  yq = q / q_ref_;
  yv = qd / (q_ref_ * w_ref_);
  gsl_odeiv2_system sys{&Engine::gslRhs, nullptr, static_cast<std::size_t>(2 * n_), this};
  const double tol = opt_.tolerance;
  std::unique_ptr<gsl_odeiv2_driver, decltype(&gsl_odeiv2_driver_free)> driver(
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3, tol, tol), &gsl_odeiv2_driver_free);
  if (!driver) throw std::runtime_error("simulate: gsl_odeiv2_driver_alloc_y_new failed");
  gsl_error_handler_t* old_handler = gsl_set_error_handler_off();
  struct Restore {
    gsl_error_handler_t* h;
    ~Restore() { gsl_set_error_handler(h); }
  } restore{old_handler};

  double t = 0.0;
  std::size_t seg = 0;
  setActiveAt(segmentMid(seg));
  auto advance = [&](double t1) {
    if (!(t1 > t)) return;
    double s = t * w_ref_;
    const int status = gsl_odeiv2_driver_apply(driver.get(), &s, t1 * w_ref_, y.data());
    if (status != GSL_SUCCESS)
      throw std::runtime_error("simulate: gsl_odeiv2_driver_apply failed (status " + std::to_string(status) +
                               ") integrating from t = " + std::to_string(t) + " s to " + std::to_string(t1) + " s");
    t = t1;
  };

  std::vector<Eigen::Index> order(nt);
  std::iota(order.begin(), order.end(), Eigen::Index(0));
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index c) { return times[a] < times[c]; });
  for (Eigen::Index idx : order) {
    const double T = times[idx];
    while (bounds[seg + 1] <= T) {
      advance(bounds[seg + 1]);
      q = q_ref_ * yq;
      qd = (q_ref_ * w_ref_) * yv;
      recordExits(t, q, qd, exits);
      ++seg;
      setActiveAt(segmentMid(seg));
      gsl_odeiv2_driver_reset(driver.get());  // restart: the equations change discontinuously here
    }
    advance(T);
    q = q_ref_ * yq;
    qd = (q_ref_ * w_ref_) * yv;
    recordSample(idx, T, q, qd, shapes, exits, r);
    setActiveAt(segmentMid(seg));
  }
  return r;
}

void validateOptions(const MovingMassOptions& o) {
  for (std::size_t i = 0; i < o.profile.size(); ++i) {
    require(std::isfinite(o.profile[i].wavelength) && o.profile[i].wavelength > 0,
            "options.profile[" + std::to_string(i) + "].wavelength: expected a wavelength > 0", o.profile[i].wavelength);
    require(std::isfinite(o.profile[i].amplitude) && std::isfinite(o.profile[i].phase),
            "options.profile[" + std::to_string(i) + "]: expected a finite amplitude and phase", o.profile[i].amplitude);
  }
  require(o.n_modes >= 1, "options.n_modes: expected >= 1", o.n_modes);
  require(std::isfinite(o.speed) && o.speed >= 0, "options.speed: expected a finite speed >= 0", o.speed);
  require(o.tolerance > 0 && o.tolerance <= 1e-3, "options.tolerance: expected a value in (0, 1e-3]", o.tolerance);
  require(o.support_margin >= 0 && o.support_margin < 0.5, "options.support_margin: expected a fraction in [0, 0.5)",
          o.support_margin);
}

}  // namespace

MovingMassResult simulatePinnedMovingMasses(const PinnedBeam& beam, const std::vector<Wheel>& wheels,
                                            const MovingMassOptions& options,
                                            const Eigen::Ref<const Eigen::VectorXd>& times,
                                            const Eigen::Ref<const Eigen::VectorXd>& x_out) {
  beam.validate();
  validateOptions(options);
  validateWheels(wheels);
  SineBasis basis(beam, options.n_modes);
  Engine engine(basis, wheels, options);
  return engine.run(times, x_out);
}

MovingMassResult simulateFreeFreeMovingMasses(const FreeBeam& beam, const std::vector<Wheel>& wheels,
                                              const MovingMassOptions& options,
                                              const Eigen::Ref<const Eigen::VectorXd>& times,
                                              const Eigen::Ref<const Eigen::VectorXd>& x_out) {
  beam.validate();
  validateOptions(options);
  validateWheels(wheels);
  FreeFreeBasis basis(beam, options.n_modes);
  Engine engine(basis, wheels, options);
  return engine.run(times, x_out);
}

Eigen::VectorXd freeFreeFirstModeState(double tip_amplitude, int n_flexible) {
  require(std::isfinite(tip_amplitude), "freeFreeFirstModeState: expected a finite tip amplitude", tip_amplitude);
  require(n_flexible >= 1, "freeFreeFirstModeState: expected n_flexible >= 1", n_flexible);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n_flexible + 2);
  q[2] = 0.5 * tip_amplitude;  // phi_1(0) = 2
  return q;
}

namespace {

// M, C, K, F of the Galerkin system at t for either basis (the two public wrappers below).
template <class Basis, class Beam>
ModalMatrices modalMatrices(const Beam& beam, const std::vector<Wheel>& wheels, double speed, double t, int n) {
  beam.validate();
  validateWheels(wheels);
  MovingMassOptions o;
  o.n_modes = n;
  o.speed = speed;
  validateOptions(o);
  Basis basis(beam, n);
  Engine engine(basis, wheels, o);
  ModalMatrices m;
  engine.matrices(t, m);
  return m;
}

}  // namespace

ModalMatrices pinnedModalMatrices(const PinnedBeam& beam, const std::vector<Wheel>& wheels, double speed,
                                  double t, int n_modes) {
  return modalMatrices<SineBasis>(beam, wheels, speed, t, n_modes);
}

ModalMatrices freeFreeModalMatrices(const FreeBeam& beam, const std::vector<Wheel>& wheels, double speed,
                                    double t, int n_flexible) {
  return modalMatrices<FreeFreeBasis>(beam, wheels, speed, t, n_flexible);
}

}  // namespace flextrack::validation::series
