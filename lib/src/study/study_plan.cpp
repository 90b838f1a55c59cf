// Validating a study and grouping its cases by reduced model (study_sweep.hpp).

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <exception>
#include <map>
#include <optional>
#include <thread>
#include <type_traits>
#include <utility>

#include "flextrack/study/study_sweep.hpp"
#include "scene/scene_readers.hpp"

namespace flextrack {

namespace {

/// Two independent 64-bit FNV-1a digests (different offset bases) of the model-defining
/// content of a ModelSpec: 128 bits, so two different models share a digest with probability
/// about n^2 / 2^129 for n cases (1e-26 for a million cases).
class Digest {
 public:
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      a_ = (a_ ^ c[i]) * kPrime;
      b_ = (b_ ^ c[i]) * kPrime;
    }
  }
  template <class T>
  void pod(const T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&x, sizeof x);
  }
  void text(const std::string& s) {
    pod(s.size());
    bytes(s.data(), s.size());
  }
  template <class Derived>
  void dense(const Eigen::DenseBase<Derived>& m) {
    pod(static_cast<long>(m.rows()));
    pod(static_cast<long>(m.cols()));
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) pod(m(i, j));
  }
  void sparse(const Eigen::SparseMatrix<double>& m) {
    pod(static_cast<long>(m.rows()));
    pod(static_cast<long>(m.cols()));
    for (int k = 0; k < m.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(m, k); it; ++it) {
        pod(static_cast<long>(it.row()));
        pod(static_cast<long>(it.col()));
        pod(it.value());
      }
    pod(-1L);
  }
  std::pair<std::uint64_t, std::uint64_t> value() const { return {a_, b_}; }

 private:
  static constexpr std::uint64_t kPrime = 1099511628211ull;
  std::uint64_t a_ = 14695981039346656037ull;
  std::uint64_t b_ = 0x84222325cbf29ce4ull ^ 0x9e3779b97f4a7c15ull;
};

void addFeModel(Digest& d, const FeModel& m) {
  d.pod(m.dim);
  d.dense(m.nodes);
  d.dense(m.dof);
  d.sparse(m.M);
  d.sparse(m.K);
  d.pod(m.D.has_value());
  if (m.D) d.sparse(*m.D);
  d.pod(m.elements.size());
  for (const Element& e : m.elements) {
    d.pod(e.a);
    d.pod(e.b);
    d.pod(e.kind);
  }
  d.text(m.name);
  d.dense(m.rigid_load);
}

void addDamping(Digest& d, const DampingSpec& s) {
  d.pod(s.kind);
  d.pod(s.ratio);
  d.dense(s.ratios);
  d.pod(s.alpha);
  d.pod(s.beta);
  d.pod(s.rigid_body_modes);
}

/// Digest of everything a ReducedModel is built from, but the rails' rigid approach and exit
/// lengths (ModelGroup). The nodal loads' time functions are std::function objects that cannot
/// be compared: the scene's "loads" section (their JSON) stands for them.
std::pair<std::uint64_t, std::uint64_t> modelDigest(const ModelSpec& s, const std::string& loads_json,
                                                    const std::string& track_json, double s_lo, double s_hi) {
  Digest d;
  addFeModel(d, s.structure);
  d.pod(s.structure_modes);
  d.pod(s.structure_mode_kinds.size());
  for (ModeKind k : s.structure_mode_kinds) d.pod(k);
  addDamping(d, s.structure_damping);
  addFeModel(d, s.vehicle);
  d.pod(s.vehicle_modes);
  addDamping(d, s.vehicle_damping);
  d.pod(s.rails.size());
  for (const Rail& r : s.rails) {
    d.pod(r.elements.size());
    for (int e : r.elements) d.pod(e);
    // The contact offset (only when there is one: the digests of scenes without stay as they were).
    if (!r.offset.isZero(0.0)) {
      d.dense(r.offset);
      d.pod(r.offset_slope);
      d.pod(r.offset_curvature);
    }
  }
  d.pod(s.wheels.size());
  for (const Wheel& w : s.wheels) {
    d.pod(w.node);
    d.pod(w.rail);
    // Only a non-default constraint set enters (the digests of existing scenes stay as they were).
    if (!w.allConstrained(3))
      for (bool c : w.constrained) d.pod(c);
  }
  d.dense(s.gravity);
  d.dense(s.track_up);
  d.pod(s.structure_gravity);
  d.pod(s.loads.size());
  for (const NodalLoad& l : s.loads) {
    d.pod(l.body);
    d.pod(l.node);
    d.pod(l.component);
    d.pod(l.value);
    d.pod(static_cast<bool>(l.shape));
  }
  d.text(loads_json);
  // The track irregularity: its JSON (track_json) and, for the profiles the reader generates
  // over the run's rail coordinates (a random profile without `length`), the motion's range
  // (0, 0 for the others: profileSpansTheRun):
  // with the vehicle (hashed above) they determine every profile, so that cases on different
  // tracks never share a model.
  d.pod(static_cast<bool>(s.irregularity));
  d.text(track_json);
  d.pod(s_lo);
  d.pod(s_hi);
  return d.value();
}

/// Digest of what the structure's modes are computed from: the structure FE model, the modes
/// kept and their kinds, the rails (their direction sets the frame of the kinds), gravity and
/// the track's up.
std::pair<std::uint64_t, std::uint64_t> structureDigest(const ModelSpec& s) {
  Digest d;
  addFeModel(d, s.structure);
  d.pod(s.structure_modes);
  d.pod(s.structure_mode_kinds.size());
  for (ModeKind k : s.structure_mode_kinds) d.pod(k);
  d.pod(s.rails.size());
  for (const Rail& r : s.rails) {
    d.pod(r.elements.size());
    for (int e : r.elements) d.pod(e);
  }
  d.dense(s.gravity);
  d.dense(s.track_up);
  return d.value();
}

struct CaseKey {
  std::pair<std::uint64_t, std::uint64_t> digest, structure;
  std::vector<double> approach, exit;
};

/// A random profile without "length" is generated over the run's range (scene_irregularity.cpp:
/// its period is the range + 2 m), so its model depends on the motion; tables, harmonics and
/// random profiles of a given length do not.
bool profileSpansTheRun(const nlohmann::json& j) {
  if (j.is_object()) {
    auto type = j.find("type");
    if (type != j.end() && *type == "psd" && !j.contains("length")) return true;
    for (const auto& [key, value] : j.items())
      if (profileSpansTheRun(value)) return true;
  } else if (j.is_array()) {
    for (const auto& value : j)
      if (profileSpansTheRun(value)) return true;
  }
  return false;
}

CaseKey caseKey(const Study& st, std::size_t i) {
  const Scene scene = caseScene(st, i);
  const nlohmann::json doc = nlohmann::json::parse(caseSceneText(st, i));
  const std::string loads = doc.contains("loads") ? doc["loads"].dump() : std::string();
  const std::string track = doc.contains("track") ? doc["track"].dump() : std::string();
  double s_lo = 0, s_hi = 0;
  if (scene.model.irregularity && doc.contains("track") && profileSpansTheRun(doc["track"]))
    detail::motionRange(*scene.run.motion, scene.run.t_start, scene.run.t_end, s_lo, s_hi);
  CaseKey k;
  k.digest = modelDigest(scene.model, loads, track, s_lo, s_hi);
  k.structure = structureDigest(scene.model);
  for (const Rail& r : scene.model.rails) {
    k.approach.push_back(r.approach_length);
    k.exit.push_back(r.exit_length);
  }
  return k;
}

}  // namespace

SweepPlan planSweep(const Study& study, int jobs) {
  SweepPlan plan;
  plan.study = study;
  const std::size_t n = caseCount(study);
  std::size_t digits = 1;
  for (std::size_t m = n > 0 ? n - 1 : 0; m >= 10; m /= 10) ++digits;
  plan.width = std::max<std::size_t>(4, digits);

  // Read every case on the pool; the first error by case index is the one reported, so the
  // message does not depend on the number of threads.
  std::vector<std::optional<CaseKey>> keys(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0}, first_error{n};
  auto work = [&] {
    for (std::size_t i; (i = next++) < n;) {
      if (i > first_error.load()) continue;  // a smaller case already failed
      try {
        keys[i] = caseKey(study, i);
      } catch (...) {
        errors[i] = std::current_exception();
        for (std::size_t f = first_error.load(); i < f && !first_error.compare_exchange_weak(f, i);) {
        }
      }
    }
  };
  const int nt = std::max(1, std::min<int>(jobs > 0 ? jobs : 1, static_cast<int>(n)));
  std::vector<std::thread> pool;
  for (int t = 1; t < nt; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (std::size_t i = 0; i < n; ++i)
    if (errors[i]) std::rethrow_exception(errors[i]);

  std::map<std::pair<std::uint64_t, std::uint64_t>, std::size_t> index, structures;
  plan.group.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const CaseKey& k = *keys[i];
    auto [it, fresh] = index.emplace(k.digest, plan.groups.size());
    if (fresh) {
      const auto [s, new_structure] = structures.emplace(k.structure, plan.structures);
      if (new_structure) ++plan.structures;
      plan.groups.push_back({i, k.approach, k.exit, 0, s->second});
    }
    ModelGroup& g = plan.groups[it->second];
    for (std::size_t r = 0; r < g.approach.size() && r < k.approach.size(); ++r) {
      g.approach[r] = std::max(g.approach[r], k.approach[r]);
      g.exit[r] = std::max(g.exit[r], k.exit[r]);
    }
    ++g.cases;
    plan.group[i] = it->second;
  }
  return plan;
}

ModelCache::ModelCache(const SweepPlan& plan, std::vector<std::size_t> cases_to_run) : plan_(plan) {
  donors_.resize(plan.structures);
  for (std::size_t k = 0; k < plan.structures; ++k) structure_mutex_.push_back(std::make_unique<std::mutex>());
  for (std::size_t g = 0; g < plan.groups.size(); ++g) {
    entries_.push_back(std::make_unique<Entry>());
    entries_.back()->remaining = g < cases_to_run.size() ? cases_to_run[g] : 0;
  }
}

std::shared_ptr<const ReducedModel> ModelCache::acquire(std::size_t group, std::string& error) {
  Entry& e = *entries_.at(group);
  std::lock_guard<std::mutex> lock(e.mutex);  // the other cases of this group wait for the build
  if (!e.tried) {
    e.tried = true;
    const ModelGroup& g = plan_.groups[group];
    try {
      Scene scene = caseScene(plan_.study, g.first_case);
      for (std::size_t r = 0; r < scene.model.rails.size() && r < g.approach.size(); ++r) {
        scene.model.rails[r].approach_length = g.approach[r];
        scene.model.rails[r].exit_length = g.exit[r];
      }
      // The structure's modes of an earlier model of the same structure (another vehicle).
      // The first model of a structure is built under its lock, so that a second group of it
      // waits for those modes rather than solving the same eigenproblem on another thread.
      std::unique_lock<std::mutex> structure_lock(*structure_mutex_[g.structure]);
      std::shared_ptr<const ReducedModel> donor = donors_[g.structure];
      if (donor) structure_lock.unlock();
      e.model = std::make_shared<const ReducedModel>(std::move(scene.model), donor.get());
      e.statics = std::make_shared<const StaticStiffness>(*e.model);  // factorised on first use
      if (!donor) donors_[g.structure] = e.model;
      std::lock_guard<std::mutex> count(count_mutex_);
      ++built_;
      if (!donor) ++structure_solves_;
    } catch (const std::exception& ex) {
      e.error = std::string("the reduced model could not be built: ") + ex.what();
    }
  }
  error = e.error;
  return e.model;
}

std::shared_ptr<const StaticStiffness> ModelCache::statics(std::size_t group) {
  Entry& e = *entries_.at(group);
  std::lock_guard<std::mutex> lock(e.mutex);
  return e.statics;
}

void ModelCache::release(std::size_t group) {
  Entry& e = *entries_.at(group);
  std::lock_guard<std::mutex> lock(e.mutex);
  if (e.remaining > 0 && --e.remaining == 0) {
    e.statics.reset();  // it refers to the model
    e.model.reset();
  }
}

std::size_t ModelCache::built() const {
  std::lock_guard<std::mutex> lock(count_mutex_);
  return built_;
}

std::size_t ModelCache::structureSolves() const {
  std::lock_guard<std::mutex> lock(count_mutex_);
  return structure_solves_;
}

std::string caseDirName(const SweepPlan& plan, std::size_t index) {
  std::string s = std::to_string(index);
  if (s.size() < plan.width) s.insert(0, plan.width - s.size(), '0');
  return s;
}

}  // namespace flextrack
