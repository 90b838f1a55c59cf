#pragma once
// NASTRAN coordinate systems and grid points (CORD1R/C/S, CORD2R/C/S, GRID) as read by the DMIG
// punch reader (read_dmig.cpp). Internal to the library.
//
// Card layouts (MSC Nastran Quick Reference Guide, Bulk Data; NX/Simcenter Nastran QRG the same):
//   CORD2R  CID RID A1 A2 A3 B1 B2 B3      (rectangular, form 2; CORD2C cylindrical, CORD2S
//           C1 C2 C3                        spherical, the same fields)
//     A, B, C: three points in system RID (blank or 0: the basic system; RID must be
//     "defined independently from this coordinate system"). A is the origin, B lies on the
//     z axis, C in the x-z plane (the plane of the azimuthal origin). The continuation "must be
//     present"; the points "must be unique and non-colinear".
//   CORD1R  CIDA G1A G2A G3A CIDB G1B G2B G3B   (form 1, CORD1C, CORD1S: one or two systems
//     per card) by three grid points: G1 the origin, G2 on the z axis, G3 in the x-z plane;
//     the grids "must be defined in a coordinate system whose definition does not involve the
//     coordinate system being defined", and a CORD1 system "cannot be used as the reference
//     coordinate system" of a CORD2 (QRG CORD1R remark 4).
//   GRID    ID CP X1 X2 X3 CD PS SEID
//     X1..X3 the position in system CP: rectangular (X, Y, Z), cylindrical (R, theta, Z),
//     spherical (R, theta, phi), the angles in degrees. CD: the system of the grid's
//     displacement DOFs (components 1-3 translations, 4-6 rotations along its axes); in a
//     cylindrical or spherical CD the axes are the unit vectors (u_r, u_theta, u_z) or
//     (u_r, u_theta, u_phi) at the grid's position. CD -1 (a fluid grid) is not read.
// Coordinates in a cylindrical system: x = R cos(theta), y = R sin(theta), z = Z; spherical:
// x = R sin(theta) cos(phi), y = R sin(theta) sin(phi), z = R cos(theta) (theta from the
// z axis, phi about it from the x-z plane), x, y, z along the system's rectangular axes
// (e_x = e_y x e_z, e_y = e_z x (C - A) / |.|, e_z = (B - A) / |B - A|) from A.
// The QRG: "points on the z-axis may not have their displacement directions defined in this
// coordinate system since an ambiguity will result" (NX then uses the basic system, OptiStruct
// the system's rectangular axes): here a grid on the polar axis of its CD is an error.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "io/nastran_cards.hpp"

namespace flextrack::detail {

/// One grid point resolved to the basic system.
struct NastranGrid {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();  // basic coordinates
  long long cd = 0;                              // displacement system id (0: basic)
  /// Columns: the directions of components 1-3 (and 4-6) in basic coordinates (identity when
  /// cd is 0).
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  std::string file;
  int line = 0;
};

/// The GRID cards of `files` with positions and displacement axes in the basic system, after
/// the CORD1R/C/S and CORD2R/C/S cards of the same files (the systems may refer to each other
/// in any order and across files). A grid given twice must be the same card (CP, X, CD); a
/// system id defined twice, a reference to an undefined system or grid, a cycle of
/// definitions, coincident or colinear points A, B, C, and a grid on the polar axis of its
/// cylindrical or spherical CD are InputErrors naming the file, the line and the card.
std::map<long long, NastranGrid> readNastranGrids(const std::vector<std::string>& files);

/// The card names readNastranGrids reads (GRID, CORD1R/C/S, CORD2R/C/S).
const std::vector<std::string>& nastranGridCardNames();

/// readNastranGrids on cards already read (per file, as readNastranCards gives them, with
/// nastranGridCardNames()): `files` names them in messages.
std::map<long long, NastranGrid> resolveNastranGrids(std::vector<std::vector<NastranCard>> cards,
                                                     const std::string& files);

}  // namespace flextrack::detail
