// makeSpaceFrameDeck (fe_model.hpp): a long multi-cell space-frame deck of 3D beams, the large
// structure of the benchmarks (tools/bench/bench_large.cpp).

#include <stdexcept>
#include <string>

#include "fe/fe_elements.hpp"
#include "flextrack/fe/fe_model.hpp"

namespace flextrack {

FeModel makeSpaceFrameDeck(int bays, double bay_length, int ny, double cell, int nz, double depth,
                           const BeamSection& member, MassKind mass) {
  if (bays < 1 || ny < 2 || nz < 1)
    throw std::invalid_argument("makeSpaceFrameDeck: bays = " + std::to_string(bays) + ", ny = " + std::to_string(ny) +
                                ", nz = " + std::to_string(nz) + ", expected bays >= 1, ny >= 2, nz >= 1");
  if (!(bay_length > 0) || !(cell > 0) || (nz > 1 && !(depth > 0)))
    throw std::invalid_argument("makeSpaceFrameDeck: bay_length, cell (and depth with nz > 1) must be > 0");
  detail::checkSection(member, 3, false, "makeSpaceFrameDeck member");
  const int per = ny * nz, nb = bays + 1;
  auto node = [&](int i, int j, int k) { return i * per + k * ny + j; };
  Eigen::MatrixX3d nodes(nb * per, 3);
  for (int i = 0; i < nb; ++i)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) nodes.row(node(i, j, k)) << bay_length * i, cell * j, nz > 1 ? depth * k : 0.0;
  detail::Assembler as(3, nodes);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < bays; ++i) as.addBeam(node(i, j, k), node(i + 1, j, k), member, mass);
  for (int i = 0; i < nb; ++i)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        if (j + 1 < ny) as.addBeam(node(i, j, k), node(i, j + 1, k), member, mass);
        if (k + 1 < nz) as.addBeam(node(i, j, k), node(i, j, k + 1), member, mass);
      }
  for (int i = 0; i < bays; ++i) {
    const bool even = i % 2 == 0;
    for (int k : {0, nz - 1}) {
      for (int j = 0; j + 1 < ny; ++j)
        even ? as.addBeam(node(i, j, k), node(i + 1, j + 1, k), member, mass)
             : as.addBeam(node(i, j + 1, k), node(i + 1, j, k), member, mass);
      if (nz == 1) break;
    }
    for (int j : {0, ny - 1})
      for (int k = 0; k + 1 < nz; ++k)
        even ? as.addBeam(node(i, j, k), node(i + 1, j, k + 1), member, mass)
             : as.addBeam(node(i, j, k + 1), node(i + 1, j, k), member, mass);
  }
  return as.finish("space-frame deck");
}

}  // namespace flextrack
