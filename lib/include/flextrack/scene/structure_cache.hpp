#pragma once
/// @file
/// StructureCache: structures already read and checked, shared by the scenes of a study
/// (parseScene in scene.hpp takes one).

#include <memory>

namespace flextrack {

namespace detail {
struct StructureCacheAccess;
}

/// Structures already read and checked, for scenes that share one (the cases of a study): the
/// FE model after its supports with its rigid-body and mechanism checks, and the first flexible
/// frequency of a nondimensional scene. An entry is found by the scene path and the structure's
/// JSON ("modes" and "damping" left out: every scene reads those itself) and, for the
/// frequency, the rails' JSON (rails may add beam elements). Files are read when a structure is
/// first met: keep a cache for one study's run, not across edits of its files. A structure
/// that fails to read is not kept, so every scene that names it reports the error. Thread safe.
class StructureCache {
 public:
  StructureCache();
  ~StructureCache();
  StructureCache(const StructureCache&) = delete;
  StructureCache& operator=(const StructureCache&) = delete;
  int structuresRead() const;  ///< structures read from their JSON and files (cache misses)
  int frequenciesComputed() const;  ///< first-frequency eigen-solves (cache misses)

 private:
  friend struct detail::StructureCacheAccess;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flextrack
