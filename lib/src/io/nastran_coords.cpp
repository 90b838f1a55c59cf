// NASTRAN coordinate systems and grid points (nastran_coords.hpp).

#include "io/nastran_coords.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "flextrack/common/errors.hpp"
#include "common/text_detail.hpp"

namespace flextrack::detail {

// A named namespace (not an anonymous one): the library is a unity build, and the helpers of
// other readers (line(), component()) share the translation unit.
namespace nastran_coords {

enum class Kind { Rectangular, Cylindrical, Spherical };

struct System {
  long long id = 0;
  Kind kind = Kind::Rectangular;
  bool form1 = false;              // CORD1x (by grid points) or CORD2x (by points in RID)
  const NastranCard* card = nullptr;
  std::size_t field = 0;           // the CID field on the card (CORD1x: 0 or 4)
  long long rid = 0;               // CORD2x
  long long grid[3] = {0, 0, 0};   // CORD1x: G1, G2, G3
  Eigen::Vector3d point[3];        // CORD2x: A, B, C in system rid
  int state = 0;                   // 0 not resolved, 1 being resolved, 2 resolved
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();    // basic
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns e_x, e_y, e_z in basic
  std::string name() const {
    return std::string(form1 ? "CORD1" : "CORD2") + "RCS"[static_cast<int>(kind)] + " " + std::to_string(id);
  }
};

struct Grid {
  long long id = 0, cp = 0, cd = 0;
  Eigen::Vector3d x = Eigen::Vector3d::Zero();  // in system cp
  const NastranCard* card = nullptr;
  int state = 0;
  Eigen::Vector3d basic = Eigen::Vector3d::Zero();
};

std::string at(const NastranCard& c) { return c.file + " line " + std::to_string(c.line); }

std::string point(const Eigen::Vector3d& p) { return "(" + num(p(0), 8) + ", " + num(p(1), 8) + ", " + num(p(2), 8) + ")"; }

// Local rectangular coordinates of a point given in the system's own coordinates.
Eigen::Vector3d rectangular(Kind kind, const Eigen::Vector3d& x) {
  const double deg = 3.14159265358979323846 / 180;
  switch (kind) {
    case Kind::Rectangular:
      return x;
    case Kind::Cylindrical:  // (R, theta, Z)
      return {x(0) * std::cos(x(1) * deg), x(0) * std::sin(x(1) * deg), x(2)};
    case Kind::Spherical:  // (R, theta, phi)
      return {x(0) * std::sin(x(1) * deg) * std::cos(x(2) * deg), x(0) * std::sin(x(1) * deg) * std::sin(x(2) * deg),
              x(0) * std::cos(x(1) * deg)};
  }
  return x;
}

class Resolver {
 public:
  Resolver(std::vector<std::vector<NastranCard>> cards, std::string files);
  std::map<long long, NastranGrid> resolve();

 private:
  std::vector<std::vector<NastranCard>> cards_;  // per file (their addresses stay put)
  std::map<long long, System> systems_;
  std::map<long long, Grid> grids_;
  std::string files_;                  // "a.pch or b.bdf", for messages
  std::vector<std::string> chain_;     // the definitions being resolved, for a cycle's message

  void addSystem(System s);
  void addGrid(const NastranCard& c);
  const System& system(long long id, const NastranCard& from, std::size_t field, const std::string& what);
  Eigen::Vector3d gridPosition(long long id, const NastranCard& from, std::size_t field, const std::string& what);
  void resolveSystem(System& s);
  Eigen::Matrix3d displacementAxes(const System& s, const Grid& g) const;
  [[noreturn]] void cycle(const NastranCard& from, std::size_t field, const std::string& what) const;
};

Resolver::Resolver(std::vector<std::vector<NastranCard>> cards, std::string files)
    : cards_(std::move(cards)), files_(std::move(files)) {
  for (const auto& file_cards : cards_)
    for (const NastranCard& c : file_cards) {
      if (c.name == "GRID") {
        addGrid(c);
        continue;
      }
      const Kind kind = c.name[5] == 'R' ? Kind::Rectangular : c.name[5] == 'C' ? Kind::Cylindrical : Kind::Spherical;
      if (c.name[4] == '2') {
        System s;
        s.kind = kind;
        s.card = &c;
        s.id = c.integer(0, "CID (coordinate system id)");
        s.rid = c.integer(1, "RID (reference coordinate system)", true, 0);
        if (s.rid < 0) c.fail(1, "RID is " + std::to_string(s.rid) + "; expected 0 (basic, or blank) or a system id");
        // QRG: "Continuation entry must be present" (C1 C2 C3 are its fields 2-4).
        if (c.size() <= 8)
          c.fail(7, "CORD2" + std::string(1, c.name[5]) + " " + std::to_string(s.id) +
                        " has no continuation with C1 C2 C3 (the point in the x-z plane)");
        // The QRG marks A, B, C "Required"; a blank is read as 0. (as pyNastran does).
        const char* names[3] = {"A", "B", "C"};
        for (int p = 0; p < 3; ++p)
          for (int k = 0; k < 3; ++k)
            s.point[p](k) = c.real(static_cast<std::size_t>(2 + 3 * p + k), names[p] + std::to_string(k + 1), true, 0.0);
        addSystem(s);
      } else {
        // One or two systems per card: CIDA G1A G2A G3A CIDB G1B G2B G3B.
        for (std::size_t base : {std::size_t{0}, std::size_t{4}}) {
          if (base == 4 && c.at(4).empty() && c.at(5).empty() && c.at(6).empty() && c.at(7).empty()) continue;
          System s;
          s.kind = kind;
          s.form1 = true;
          s.card = &c;
          s.field = base;
          s.id = c.integer(base, "CID (coordinate system id)");
          for (int k = 0; k < 3; ++k) {
            s.grid[k] = c.integer(base + 1 + k, "G" + std::to_string(k + 1) + " (grid point)");
            if (s.grid[k] < 1)
              c.fail(base + 1 + k, "G" + std::to_string(k + 1) + " is " + std::to_string(s.grid[k]) +
                                       "; expected a grid id (> 0)");
          }
          if (s.grid[0] == s.grid[1] || s.grid[1] == s.grid[2] || s.grid[0] == s.grid[2])
            c.fail(base + 1, s.name() + ": grids G1, G2, G3 (" + std::to_string(s.grid[0]) + ", " +
                                 std::to_string(s.grid[1]) + ", " + std::to_string(s.grid[2]) +
                                 ") are not three different grids");
          addSystem(s);
        }
      }
    }
}

void Resolver::addSystem(System s) {
  if (s.id < 1) s.card->fail(s.field, "CID is " + std::to_string(s.id) + "; expected a coordinate system id (> 0)");
  const auto [it, fresh] = systems_.try_emplace(s.id, s);
  if (!fresh)
    s.card->fail(s.field, "coordinate system " + std::to_string(s.id) + " is defined again (first by " +
                              it->second.name() + " in " + at(*it->second.card) +
                              "); expected unique ids on all CORD1R/C/S and CORD2R/C/S cards");
}

void Resolver::addGrid(const NastranCard& c) {
  Grid g;
  g.card = &c;
  g.id = c.integer(0, "ID (grid number)");
  if (g.id < 1) c.fail(0, "ID (grid number) is " + std::to_string(g.id) + "; expected a positive integer");
  g.cp = c.integer(1, "CP (coordinate system of the position)", true, 0);
  if (g.cp < 0) c.fail(1, "CP is " + std::to_string(g.cp) + "; expected 0 (basic, or blank) or a system id");
  for (int k = 0; k < 3; ++k) g.x(k) = c.real(static_cast<std::size_t>(2 + k), std::string("X") + char('1' + k), true, 0.0);
  g.cd = c.integer(5, "CD (displacement coordinate system)", true, 0);
  if (g.cd < 0)
    c.fail(5, "GRID " + std::to_string(g.id) + " has CD = " + std::to_string(g.cd) +
                  " (a fluid grid point); expected 0 (basic, or blank) or a coordinate system id");
  const auto [it, fresh] = grids_.try_emplace(g.id, g);
  if (!fresh) {
    const Grid& f = it->second;
    if (f.cp != g.cp || f.cd != g.cd || f.x != g.x)
      c.fail(0, "GRID " + std::to_string(g.id) + " is defined again with other fields (first in " + at(*f.card) +
                    ")");
  }
}

void Resolver::cycle(const NastranCard& from, std::size_t field, const std::string& what) const {
  std::string chain;
  for (const std::string& s : chain_) chain += (chain.empty() ? "" : " -> ") + s;
  from.fail(field, what + " closes a cycle of definitions: " + chain +
                       "; a coordinate system must be defined independently of itself (QRG CORD2R, CORD1R)");
}

const System& Resolver::system(long long id, const NastranCard& from, std::size_t field, const std::string& what) {
  const auto it = systems_.find(id);
  if (it == systems_.end())
    from.fail(field, what + ": coordinate system " + std::to_string(id) +
                         " is not defined; no CORD1R/C/S or CORD2R/C/S card of " + files_ + " defines it");
  System& s = it->second;
  if (s.state == 1) cycle(from, field, what);
  if (s.state == 0) resolveSystem(s);
  return s;
}

Eigen::Vector3d Resolver::gridPosition(long long id, const NastranCard& from, std::size_t field,
                                       const std::string& what) {
  const auto it = grids_.find(id);
  if (it == grids_.end())
    from.fail(field, what + ": grid " + std::to_string(id) + " is not defined; no GRID card of " + files_ + " defines it");
  Grid& g = it->second;
  if (g.state == 1) cycle(from, field, what);
  if (g.state == 0) {
    g.state = 1;
    if (g.cp == 0) {
      g.basic = g.x;
    } else {
      chain_.push_back("GRID " + std::to_string(g.id) + " (" + at(*g.card) + ") CP " + std::to_string(g.cp));
      const System& s = system(g.cp, *g.card, 1, "GRID " + std::to_string(g.id) + " CP " + std::to_string(g.cp));
      g.basic = s.origin + s.axes * rectangular(s.kind, g.x);
      chain_.pop_back();
    }
    g.state = 2;
  }
  return g.basic;
}

void Resolver::resolveSystem(System& s) {
  s.state = 1;
  const NastranCard& c = *s.card;
  Eigen::Vector3d p[3];
  if (s.form1) {
    for (int k = 0; k < 3; ++k) {
      const std::string g = "G" + std::to_string(k + 1) + " " + std::to_string(s.grid[k]);
      chain_.push_back(s.name() + " (" + at(c) + ") " + g);
      p[k] = gridPosition(s.grid[k], c, s.field + 1 + k, s.name() + " " + g);
      chain_.pop_back();
    }
  } else if (s.rid == 0) {
    for (int k = 0; k < 3; ++k) p[k] = s.point[k];
  } else {
    const std::string rid = "RID " + std::to_string(s.rid);
    chain_.push_back(s.name() + " (" + at(c) + ") " + rid);
    const System& r = system(s.rid, c, 1, s.name() + " " + rid);
    chain_.pop_back();
    if (r.form1)
      c.fail(1, s.name() + ": RID " + std::to_string(s.rid) + " is " + r.name() +
                    ", defined by grid points; NASTRAN does not accept a CORD1 system as the reference of a CORD2 "
                    "(QRG CORD1R remark 4)");
    for (int k = 0; k < 3; ++k) p[k] = r.origin + r.axes * rectangular(r.kind, s.point[k]);
  }
  // e_z = (B - A)/|B - A|, e_y = e_z x (C - A)/|.|, e_x = e_y x e_z. Points that coincide or lie
  // on one line to 1e-10 (relative to the points' size; an angle of 1e-10 rad) leave an axis to
  // round-off: the QRG requires "unique and non-colinear" points.
  const std::string where = s.form1 ? "grids G1, G2, G3" : "points A, B, C";
  const double scale = std::max({p[0].norm(), p[1].norm(), p[2].norm()});
  const Eigen::Vector3d ab = p[1] - p[0], ac = p[2] - p[0];
  if (ab.norm() <= 1e-10 * scale || ac.norm() <= 1e-10 * scale || (p[2] - p[1]).norm() <= 1e-10 * scale)
    c.fail(s.field, s.name() + ": two of the " + where + " coincide (basic A = " + point(p[0]) + ", B = " +
                        point(p[1]) + ", C = " + point(p[2]) + "); expected three distinct points");
  const Eigen::Vector3d ez = ab.normalized();
  const Eigen::Vector3d y = ez.cross(ac);
  if (y.norm() <= 1e-10 * ac.norm())
    c.fail(s.field, s.name() + ": the " + where + " are colinear (" + (s.form1 ? "G3 on the line G1-G2" : "C on the line A-B") +
                        "); expected the third point off the z axis");
  const Eigen::Vector3d ey = y.normalized();
  s.axes.col(0) = ey.cross(ez);
  s.axes.col(1) = ey;
  s.axes.col(2) = ez;
  s.origin = p[0];
  s.state = 2;
}

// The unit vectors of the DOF directions of grid g in its CD system s, in basic coordinates.
Eigen::Matrix3d Resolver::displacementAxes(const System& s, const Grid& g) const {
  if (s.kind == Kind::Rectangular) return s.axes;
  const Eigen::Vector3d q = s.axes.transpose() * (g.basic - s.origin);
  const double rho = std::hypot(q(0), q(1));
  // On the polar axis to round-off of the subtraction above (1e-12 of the coordinates' size).
  if (rho <= 1e-12 * std::max(g.basic.norm(), s.origin.norm()))
    g.card->fail(5, "GRID " + std::to_string(g.id) + " lies on the z axis of its displacement system " + s.name() +
                        " (CD " + std::to_string(s.id) +
                        "), where the r and theta directions are undefined (QRG: \"an ambiguity will result\"); "
                        "give the grid a rectangular CD or move it off the axis");
  const double c = q(0) / rho, sn = q(1) / rho;
  Eigen::Matrix3d local;
  if (s.kind == Kind::Cylindrical) {
    local << c, -sn, 0,  // u_r, u_theta, u_z as columns
        sn, c, 0,        //
        0, 0, 1;
  } else {
    const double r = q.norm(), ct = q(2) / r, st = rho / r;
    local << st * c, ct * c, -sn,  // u_r, u_theta, u_phi as columns
        st * sn, ct * sn, c,       //
        ct, -st, 0;
  }
  return s.axes * local;
}

std::map<long long, NastranGrid> Resolver::resolve() {
  // Every system, used or not (NASTRAN rejects a bad one either way), then every grid.
  for (auto& [id, s] : systems_)
    if (s.state == 0) resolveSystem(s);
  std::map<long long, NastranGrid> out;
  for (auto& [id, g] : grids_) {
    NastranGrid r;
    r.x = gridPosition(id, *g.card, 0, "GRID");
    r.cd = g.cd;
    r.file = g.card->file;
    r.line = g.card->line;
    if (g.cd != 0) r.axes = displacementAxes(system(g.cd, *g.card, 5, "GRID " + std::to_string(id) + " CD " + std::to_string(g.cd)), g);
    out.emplace(id, r);
  }
  return out;
}

}  // namespace nastran_coords

const std::vector<std::string>& nastranGridCardNames() {
  static const std::vector<std::string> names{"GRID", "CORD1R", "CORD1C", "CORD1S", "CORD2R", "CORD2C", "CORD2S"};
  return names;
}

std::map<long long, NastranGrid> resolveNastranGrids(std::vector<std::vector<NastranCard>> cards,
                                                     const std::string& files) {
  return nastran_coords::Resolver(std::move(cards), files).resolve();
}

std::map<long long, NastranGrid> readNastranGrids(const std::vector<std::string>& files) {
  std::vector<std::vector<NastranCard>> cards;
  std::string names;
  for (const std::string& f : files) {
    names += (names.empty() ? "" : " or ") + f;
    cards.push_back(readNastranCards(f, nastranGridCardNames()));
  }
  return resolveNastranGrids(std::move(cards), names);
}

}  // namespace flextrack::detail
