// StructureCache (flextrack/scene/structure_cache.hpp): the structures a study's cases share,
// read and checked once.
//
// Why: every case of a study is read by parseScene, twice (planSweep's key, then the run), and
// reading a structure is the costly part of reading a scene: its files, and the dense or
// shift-invert eigen-solves of checkRigidBodyModes and firstFlexibleOmega. On the 1000-case
// alpha x mu grid of example 1 (tools/bench/bench_sweep.sh) those solves were over half of
// the sweep's instructions (callgrind: parseScene 46 %, simulate 50 % of runCase).

#include <map>
#include <mutex>

#include "flextrack/scene/structure_cache.hpp"
#include "scene/structure_cache_access.hpp"

namespace flextrack {

// A named namespace (not an anonymous one): StructureCache::Impl, declared in the header, has
// members of these types (GCC's -Wsubobject-linkage in a unity build).
namespace structure_cache_detail {

/// One cached value, computed under its own lock: a second thread that needs the same
/// structure waits for the first read instead of repeating it.
template <class T>
struct Entry {
  std::mutex mutex;
  bool done = false;
  T value;
};

template <class T>
class Table {
 public:
  /// The value for `key`, computed by `make` when no earlier call stored it. An exception of
  /// `make` propagates and leaves nothing stored.
  template <class Make>
  const T& get(const std::string& key, Make&& make) {
    Entry<T>* e;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      std::unique_ptr<Entry<T>>& slot = entries_[key];
      if (!slot) slot = std::make_unique<Entry<T>>();
      e = slot.get();
    }
    std::lock_guard<std::mutex> lock(e->mutex);
    if (!e->done) {
      e->value = make();
      e->done = true;
      std::lock_guard<std::mutex> count(mutex_);
      ++misses_;
    }
    return e->value;  // never written again once done
  }
  /// How many values `make` computed.
  int misses() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return misses_;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Entry<T>>> entries_;
  int misses_ = 0;
};

struct ReadStructure {
  FeModel model;
  detail::StructureInfo info;
};

}  // namespace structure_cache_detail

using structure_cache_detail::ReadStructure;
using structure_cache_detail::Table;

struct StructureCache::Impl {
  Table<ReadStructure> structures;
  Table<double> omegas;
};

StructureCache::StructureCache() : impl_(std::make_unique<Impl>()) {}
StructureCache::~StructureCache() = default;

int StructureCache::structuresRead() const { return impl_->structures.misses(); }
int StructureCache::frequenciesComputed() const { return impl_->omegas.misses(); }

namespace detail {

namespace {

/// The structure object without the keys every scene reads itself.
std::string structureKey(const std::string& scene_path, const JsonValue& st) {
  nlohmann::json j = st.json();
  if (j.is_object()) {
    j.erase("modes");
    j.erase("damping");
  }
  return scene_path + '\n' + j.dump();
}

}  // namespace

FeModel StructureCacheAccess::readStructure(StructureCache* cache, const std::string& scene_path,
                                            const JsonValue& st, StructureInfo& info) {
  if (!cache) return detail::readStructure(scene_path, st, info);
  StructureCache::Impl& c = *cache->impl_;
  const ReadStructure& r = c.structures.get(
      structureKey(scene_path, st),
      [&] {
        ReadStructure fresh;
        fresh.model = detail::readStructure(scene_path, st, fresh.info);
        return fresh;
      });
  info = r.info;
  return r.model;
}

double StructureCacheAccess::firstFlexibleOmega(StructureCache* cache, const std::string& scene_path,
                                                const JsonValue& st, const std::optional<JsonValue>& rails,
                                                const FeModel& m, const JsonValue& where) {
  if (!cache) return detail::firstFlexibleOmega(m, where);
  StructureCache::Impl& c = *cache->impl_;
  const std::string key = structureKey(scene_path, st) + "\nrails " + (rails ? rails->json().dump() : "-");
  return c.omegas.get(key, [&] { return detail::firstFlexibleOmega(m, where); });
}

}  // namespace detail

}  // namespace flextrack
