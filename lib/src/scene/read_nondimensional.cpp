// The scene's "nondimensional" section (docs/scene-format.md): alpha, mu, gamma (Eqs. (81)-(83))
// and the weight ratio load_mu of a moving force.

#include "scene/scene_context.hpp"
#include "scene/scene_modal.hpp"
#include "scene/structure_cache_access.hpp"

namespace flextrack::detail {

void readNondimensional(SceneContext& cx) {
  NondimensionalInput& in = cx.nd;
  in.v = cx.root.find("nondimensional");
  if (!in.v) return;
  const JsonValue& nd = *in.v;
  nd.requireKeys({"alpha", "mu", "gamma", "load_mu"});
  if (nd.has("alpha")) in.alpha = nd.at("alpha").positive();
  if (nd.has("mu")) in.mu = nd.at("mu").nonNegative();
  if (nd.has("gamma")) in.gamma = nd.at("gamma").nonNegative();
  if (nd.has("load_mu")) {
    in.load_mu = nd.at("load_mu").positive();
    if (!in.mu || *in.mu != 0)
      nd.at("load_mu").failMessage("load_mu (the weight of a moving force) is only used with mu = 0");
  }
  if (in.mu && *in.mu == 0 && !in.load_mu)
    nd.at("load_mu", "the weight ratio m g / (rho l g) of the moving force: mu = 0 drops the "
                     "vehicle inertia but keeps its weight");
  SceneScales& sc = cx.scene.scales;
  sc.nondimensional = true;
  const ModelSpec& spec = cx.scene.model;
  if (in.alpha)
    sc.omega1 = spec.structure_given ? givenFirstOmega(*spec.structure_given, nd)
                                     : StructureCacheAccess::firstFlexibleOmega(cx.cache, cx.path, *cx.structure,
                                                                                cx.root.find("rails"), spec.structure, nd);
}

}  // namespace flextrack::detail
