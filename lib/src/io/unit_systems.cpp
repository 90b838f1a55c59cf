// Consistent unit systems of FE models (unit_systems.hpp).

#include "io/unit_systems.hpp"

#include <cmath>

namespace flextrack::detail {

const std::vector<UnitSystem>& unitSystems() {
  // 1 lbf = 4.4482216152605 N (exact by definition of the pound and g_n); 1 in = 0.0254 m;
  // the mass unit of in-lbf-s is 1 lbf s^2 / in = 4.4482216152605 / 0.0254 kg.
  static const std::vector<UnitSystem> systems = {
      {"SI", 1, 1, 1, "N, Pa"},
      {"mm-t-s", 1e-3, 1e3, 1, "N, MPa"},
      {"mm-kg-ms", 1e-3, 1, 1e-3, "kN, GPa"},
      {"m-t-s", 1, 1e3, 1, "kN, kPa"},
      {"in-lbf-s", 0.0254, 4.4482216152605 / 0.0254, 1, "lbf, psi"},
  };
  return systems;
}

UnitSystem readUnitSystem(const JsonValue& v) {
  std::vector<std::string> names;
  for (const UnitSystem& u : unitSystems()) names.push_back(u.name);
  const std::string name = v.choice(names);
  for (const UnitSystem& u : unitSystems())
    if (u.name == name) return u;
  return unitSystems().front();  // not reached: choice() throws on any other name
}

void toSi(FeModel& m, const UnitSystem& u) {
  if (u.length == 1 && u.mass == 1 && u.time == 1) return;
  m.nodes *= u.length;
  std::vector<int> rot(m.numDofs(), 0);  // r_i: 1 for a rotation
  for (int n = 0; n < m.numNodes(); ++n)
    for (int c = 3; c < 6; ++c)
      if (m.dof(n, c) >= 0) rot[m.dof(n, c)] = 1;
  auto scale = [&](Eigen::SparseMatrix<double>& A, double f) {
    for (int col = 0; col < A.outerSize(); ++col)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, col); it; ++it)
        it.valueRef() *= f * std::pow(u.length, rot[it.row()] + rot[it.col()]);
  };
  scale(m.K, u.mass / (u.time * u.time));
  scale(m.M, u.mass);
  if (m.D) scale(*m.D, u.mass / u.time);
  for (int i = 0; i < m.rigid_load.rows(); ++i) m.rigid_load.row(i) *= u.mass * std::pow(u.length, rot[i]);
}

}  // namespace flextrack::detail
