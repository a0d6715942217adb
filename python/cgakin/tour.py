"""A short tour of cgakin's algebra that prints real results: ``python -m cgakin.tour``.

Every line printed is computed, and each is checked against the Euclidean
answer it should equal (the tour exits non-zero if one is wrong).
"""
from __future__ import annotations

import sys

import numpy as np

import cgakin
from cgakin import Multivector, e1, e2, e3, einf, up, down


def _check(ok: bool, what: str) -> None:
    print(f"   [{'ok' if ok else 'WRONG'}] {what}")
    if not ok:
        raise SystemExit(f"tour: {what} failed")


def main() -> int:
    np.set_printoptions(precision=6, suppress=True)
    print("cgakin", cgakin.__version__, "- conformal geometric algebra G(4,1)\n")

    print("1. Conformal points X = x + 1/2 x^2 einf + e0 (eq 9)")
    x, y = np.array([1.0, 2.0, 3.0]), np.array([-1.0, 0.5, 2.0])
    X, Y = up(x), up(y)
    print("   up([1, 2, 3]) =", X)
    print("   X . Y =", (X | Y).scalar(), " -1/2 |x - y|^2 =", -0.5 * np.sum((x - y) ** 2))
    _check(abs((X | Y).scalar() + 0.5 * np.sum((x - y) ** 2)) < 1e-12, "X . Y = -1/2 |x - y|^2")

    print("\n2. A sphere through four points (eq 21) and its centre and radius (eq 15-16)")
    c, r = np.array([0.5, -1.0, 2.0]), 1.5
    dirs = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [-0.6, 0, -0.8]], float)
    P = [up(c + r * d) for d in dirs]
    s = (P[0] ^ P[1] ^ P[2] ^ P[3]).undual()  # s* = a^b^c^d, s = s* I
    s = s * (-1.0 / (einf | s).scalar())  # normalize: einf . s = -1 (eq 17)
    centre, radius = down(s), np.sqrt((s * s).scalar())
    print("   centre =", centre, " radius =", radius)
    _check(np.allclose(centre, c) and abs(radius - r) < 1e-12, "centre and radius recovered")

    print("\n3. Motors: M = exp(-theta/2 L) about a line (eq 57), X' = M X ~M (eq 56)")
    theta = np.pi / 2
    # the line through (1, 0, 0) along e3: rotor about e3 moved by a translator
    T = cgakin.exp(-0.5 * (e1 ^ einf))
    R = cgakin.exp(-0.5 * theta * Multivector.blade("e12"))
    M = T * R * ~T
    print("   M =", M)
    moved = down(M >> up([2.0, 0.0, 0.0]))
    print("   the point (2, 0, 0) turned by 90 deg about that line ->", moved)
    _check(np.allclose(moved, [1.0, 1.0, 0.0]), "rotation about an offset axis")
    B = cgakin.log_motor(M)
    print("   log(M) =", B)
    _check(cgakin.exp(B).isclose(M), "exp(log(M)) == M")

    print("\n4. Inverse, dual, and a dilation exp(a E)")
    V = e1 * (e2 + 0.5 * e3) * (einf + e1)
    print("   V V^-1 =", V * V.inv())
    D = cgakin.exp(0.25 * cgakin.E)
    scaled = down(D >> up([1.0, 1.0, 1.0]))
    print("   exp(E/4) scales (1, 1, 1) to", scaled, "(factor e^(-1/2))")
    _check(np.allclose(scaled, np.exp(-0.5) * np.ones(3)), "dilation by e^(-2a)")
    print("\nAll results checked.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
