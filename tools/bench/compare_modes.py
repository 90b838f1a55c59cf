#!/usr/bin/python3
"""Compare two `bench_large measure --modes-out` files (two eigensolvers on one deck): the
largest relative difference of the eigenvalues (after Rayleigh-Ritz, and the Lanczos Ritz
values), and the principal angles between the two
mode-shape subspaces at the rail DOFs (all modes, then each cluster of modes whose eigenvalues
lie within 1e-6 relative of each other, so that near-degenerate pairs are compared as a whole).
Usage: compare_modes.py A.txt B.txt"""
import sys
import numpy as np


def read(path):
    with open(path) as f:
        m, rows = map(int, f.readline().split())
        lam = np.array(f.readline().split(), dtype=float)
        ritz = np.array(f.readline().split(), dtype=float)
        phi = np.loadtxt(f).reshape(rows, m)
    return lam, ritz, phi


def sines(a, b):
    """Sines of the principal angles between the column spaces of a and b."""
    qa, _ = np.linalg.qr(a)
    qb, _ = np.linalg.qr(b)
    c = np.clip(np.linalg.svd(qa.T @ qb, compute_uv=False), 0.0, 1.0)
    return np.sqrt(1.0 - c * c)


la, ra, pa = read(sys.argv[1])
lb, rb, pb = read(sys.argv[2])
assert la.shape == lb.shape and pa.shape == pb.shape, "different sizes"
rel = np.abs(la - lb) / np.abs(la)
print(f"{la.size} modes, {pa.shape[0]} rail rows; max relative difference of lambda = phi^T K phi {rel.max():.3e} (mode {rel.argmax()})")
n = min(ra.size, rb.size)
rr = np.abs(ra[:n] - rb[:n]) / np.abs(ra[:n])
print(f"max relative difference of the Lanczos Ritz values {rr.max():.3e} (mode {rr.argmax()})")
for name, l, r in (("A", la, ra), ("B", lb, rb)):
    d = np.abs(l[:r.size] - r) / np.abs(r)
    print(f"{name}: phi^T K phi against its own Ritz values: max relative {d.max():.3e} (mode {d.argmax()})")
print(f"largest sine of the principal angles, all {la.size} modes: {sines(pa, pb).max():.3e}")
j, worst, where = 0, 0.0, None
while j < la.size:
    k = j + 1
    while k < la.size and abs(la[k] - la[j]) <= 1e-6 * abs(la[j]):
        k += 1
    s = sines(pa[:, j:k], pb[:, j:k]).max()
    if s > worst:
        worst, where = s, (j, k)
    j = k
print(f"largest sine per mode (or cluster): {worst:.3e} (modes {where[0]}..{where[1] - 1})")
