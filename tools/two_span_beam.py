#!/usr/bin/env python3
"""Write a two-span continuous beam as flextrack reads an own FE model (docs/own-model.md).

The beam lies on the x axis from x = 0 to x = 2 L, with N Hermite (Euler-Bernoulli) elements per
span. Each node has the two bending DOFs Uy [m] and Rz [rad] and no axial DOF (Ux), as many
bending-only models do. The files hold the FULL (unconstrained) matrices: the supports (Uy fixed
at x = 0, L, 2 L) are given in the scene, so that gravity gets its consistent load from the full
M (docs/scene-format.md, type "matrix_market").

  M: consistent mass,  m h / 420 [[156, 22h, 54, -13h], [22h, 4h^2, 13h, -3h^2],
                                  [54, 13h, 156, -22h], [-13h, -3h^2, -22h, 4h^2]]
  K: bending,          EI / h^3  [[12, 6h, -12, 6h], [6h, 4h^2, -6h, 2h^2],
                                  [-12, -6h, 12, -6h], [6h, 2h^2, -6h, 4h^2]]
on each element's DOFs (Uy_a, Rz_a, Uy_b, Rz_b), h = L / N.

Files written to OUTDIR (default: reference_models/two_span/):
  two_span_M.mtx, two_span_K.mtx   Matrix Market "coordinate real symmetric" (lower triangle)
  two_span_mesh.json               nodes, the DOF map, the line elements (the rail)

python3 only (no numpy). Usage: two_span_beam.py [--span L] [--elements-per-span N]
  [--EI EI] [--mass-per-length m] [--outdir DIR]
"""

import argparse
import json
import os


def element_matrices(EI, m, h):
    k = EI / h ** 3
    K = [[12 * k, 6 * h * k, -12 * k, 6 * h * k],
         [6 * h * k, 4 * h * h * k, -6 * h * k, 2 * h * h * k],
         [-12 * k, -6 * h * k, 12 * k, -6 * h * k],
         [6 * h * k, 2 * h * h * k, -6 * h * k, 4 * h * h * k]]
    c = m * h / 420.0
    M = [[156 * c, 22 * h * c, 54 * c, -13 * h * c],
         [22 * h * c, 4 * h * h * c, 13 * h * c, -3 * h * h * c],
         [54 * c, 13 * h * c, 156 * c, -22 * h * c],
         [-13 * h * c, -3 * h * h * c, -22 * h * c, 4 * h * h * c]]
    return M, K


def assemble(n_elements, Ke_or_Me):
    """Global matrix as a dict {(i, j): value} over the lower triangle i >= j (0-based)."""
    A = {}
    for e in range(n_elements):
        dofs = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3]  # Uy_a, Rz_a, Uy_b, Rz_b
        for a in range(4):
            for b in range(4):
                i, j = dofs[a], dofs[b]
                if i >= j:
                    A[(i, j)] = A.get((i, j), 0.0) + Ke_or_Me[a][b]
    return A


def write_mtx(path, n, A, what):
    entries = sorted((j, i, v) for (i, j), v in A.items() if v != 0.0)  # column-major
    with open(path, "w") as f:
        f.write("%%MatrixMarket matrix coordinate real symmetric\n")
        f.write("% " + what + ", written by tools/two_span_beam.py\n")
        f.write("%d %d %d\n" % (n, n, len(entries)))
        for j, i, v in entries:
            f.write("%d %d %s\n" % (i + 1, j + 1, repr(float(v))))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--span", type=float, default=20.0, help="span length L [m] (default 20)")
    p.add_argument("--elements-per-span", type=int, default=10, help="N (default 10)")
    p.add_argument("--EI", type=float, default=2.1e9, help="bending stiffness [N m^2] (default 2.1e9)")
    p.add_argument("--mass-per-length", type=float, default=1000.0, help="m [kg/m] (default 1000)")
    here = os.path.dirname(os.path.abspath(__file__))
    p.add_argument("--outdir", default=os.path.join(here, "..", "reference_models", "two_span"))
    a = p.parse_args()
    if a.span <= 0 or a.elements_per_span < 1 or a.EI <= 0 or a.mass_per_length <= 0:
        p.error("span, EI, mass per length must be > 0 and elements per span >= 1")

    n_el = 2 * a.elements_per_span
    h = a.span / a.elements_per_span
    Me, Ke = element_matrices(a.EI, a.mass_per_length, h)
    n = 2 * (n_el + 1)
    os.makedirs(a.outdir, exist_ok=True)
    write_mtx(os.path.join(a.outdir, "two_span_M.mtx"), n, assemble(n_el, Me),
              "consistent mass [kg, kg m, kg m^2] of the full (unconstrained) two-span beam")
    write_mtx(os.path.join(a.outdir, "two_span_K.mtx"), n, assemble(n_el, Ke),
              "bending stiffness [N/m, N, N m/rad] of the full (unconstrained) two-span beam")
    mesh = {
        "name": "two-span continuous beam, L = %s m per span, %d elements per span" % (repr(a.span), a.elements_per_span),
        "dim": 2,
        "nodes": [[i * h, 0.0] for i in range(n_el + 1)],
        "dofs": [d for i in range(n_el + 1) for d in ([i, "Uy", 2 * i], [i, "Rz", 2 * i + 1])],
        "elements": [[e, e + 1, "beam"] for e in range(n_el)],
    }
    with open(os.path.join(a.outdir, "two_span_mesh.json"), "w") as f:
        json.dump(mesh, f, indent=None, separators=(", ", ": "))
        f.write("\n")


if __name__ == "__main__":
    main()
