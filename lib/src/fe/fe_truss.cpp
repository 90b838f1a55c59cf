// Planar and box truss generators (fe_model.hpp). Element matrices: fe_elements.cpp.

#include "flextrack/fe/fe_model.hpp"
#include "common/text_detail.hpp"

#include "fe/fe_elements.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace flextrack {

namespace {

using detail::num;

void checkGeometry(const char* where, int bays, double bay_length, const char* size_name,
                   double size) {
  if (bays < 1)
    throw std::invalid_argument(std::string(where) + ": bays must be >= 1, got " + std::to_string(bays));
  if (!(bay_length > 0) || !std::isfinite(bay_length))
    throw std::invalid_argument(std::string(where) + ": bay_length must be positive and finite, got " +
                                num(bay_length));
  if (!(size > 0) || !std::isfinite(size))
    throw std::invalid_argument(std::string(where) + ": " + size_name +
                                " must be positive and finite, got " + num(size));
}

}  // namespace

FeModel makePlanarTruss(int bays, double bay_length, double depth, const BeamSection& chord,
                        const BeamSection& web, MassKind mass, bool web_as_beams) {
  checkGeometry("makePlanarTruss", bays, bay_length, "depth", depth);
  detail::checkSection(chord, 2, false, "makePlanarTruss chord");
  detail::checkSection(web, 2, !web_as_beams, "makePlanarTruss web");
  const int nb = bays + 1;  // nodes per chord
  auto bottom = [](int i) { return i; };
  auto top = [nb](int i) { return nb + i; };
  Eigen::MatrixX3d nodes = Eigen::MatrixX3d::Zero(2 * nb, 3);
  for (int i = 0; i < nb; ++i) {
    nodes(bottom(i), 0) = nodes(top(i), 0) = bay_length * i;
    nodes(top(i), 1) = depth;
  }
  detail::Assembler as(2, nodes);
  auto addWeb = [&](int a, int b) {
    if (web_as_beams)
      as.addBeam(a, b, web, mass);
    else
      as.addBar(a, b, web, mass);
  };
  for (int i = 0; i < bays; ++i) as.addBeam(bottom(i), bottom(i + 1), chord, mass);
  for (int i = 0; i < bays; ++i) as.addBeam(top(i), top(i + 1), chord, mass);
  for (int i = 0; i < nb; ++i) addWeb(bottom(i), top(i));
  for (int i = 0; i < bays; ++i) {
    if (i % 2 == 0)
      addWeb(bottom(i), top(i + 1));
    else
      addWeb(top(i), bottom(i + 1));
  }
  return as.finish("planar truss");
}

FeModel makeBoxTruss(int bays, double bay_length, double width, const BeamSection& longeron,
                     const BeamSection& web, MassKind mass) {
  checkGeometry("makeBoxTruss", bays, bay_length, "width", width);
  detail::checkSection(longeron, 3, false, "makeBoxTruss longeron");
  detail::checkSection(web, 3, true, "makeBoxTruss web");
  const int nb = bays + 1;
  auto node = [nb](int j, int i) { return (j % 4) * nb + i; };
  const double yz[4][2] = {{0, 0}, {width, 0}, {width, width}, {0, width}};
  Eigen::MatrixX3d nodes(4 * nb, 3);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < nb; ++i) nodes.row(node(j, i)) << bay_length * i, yz[j][0], yz[j][1];
  detail::Assembler as(3, nodes);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < bays; ++i) as.addBeam(node(j, i), node(j, i + 1), longeron, mass);
  for (int i = 0; i < nb; ++i)
    for (int j = 0; j < 4; ++j) as.addBar(node(j, i), node(j + 1, i), web, mass);
  for (int i = 0; i < nb; ++i) as.addBar(node(0, i), node(2, i), web, mass);
  for (int i = 0; i < bays; ++i)
    for (int j = 0; j < 4; ++j) {
      if (i % 2 == 0)
        as.addBar(node(j, i), node(j + 1, i + 1), web, mass);
      else
        as.addBar(node(j + 1, i), node(j, i + 1), web, mass);
    }
  // Bars carry no rotation, so a longeron's rotation about its own axis (x) meets nothing but
  // its own torsion: each longeron could spin freely (four mechanisms) and its twist is
  // decoupled from every other DOF in K and M. Those DOFs are removed (fe_model.hpp).
  FeModel model = as.finish("box truss");
  std::vector<Support> no_twist;
  for (int k = 0; k < model.numNodes(); ++k) {
    Support s{k, {}};
    s.fixed[Rx] = true;
    no_twist.push_back(s);
  }
  applySupports(model, no_twist);
  return model;
}

}  // namespace flextrack
