"""The null-basis storage (docs/design.md section 2): e0 and einf are stored blades.

Truths: the definitions (5)-(8) written in kingdon's orthonormal G(4,1) (e4 = e+,
e5 = e-), independent of cgakin's kernels; the conversion to and from e+, e-
coordinates; old pickles of the orthonormal storage; and the precision the storage
exists for: an entity 3e6 from the origin keeps its centre to relative rounding.
"""
from __future__ import annotations

import pickle

import numpy as np
import pytest

import cgakin as cg
from cgakin import Multivector


def _ortho(**blades):
    """A 32-array over the orthonormal blades (bits e1, e2, e3, e+, e-)."""
    bit = {"1": 1, "2": 2, "3": 4, "p": 8, "m": 16}
    a = np.zeros(32)
    for name, v in blades.items():
        a[sum(bit[c] for c in name[1:]) if name != "one" else 0] += v
    return a


def test_stored_blades_are_the_null_vectors_and_their_wedges(kalg):
    e1, e2, e3, ep, em = (kalg.blades[k] for k in ("e1", "e2", "e3", "e4", "e5"))
    k_e0, k_einf = 0.5 * (em - ep), em + ep  # eq (5), (6)
    named = {8: k_e0, 16: k_einf, 24: k_e0 ^ k_einf, 17: e1 ^ k_einf, 10: e2 ^ k_e0,
             31: e1 ^ e2 ^ e3 ^ k_e0 ^ k_einf, 7: e1 ^ e2 ^ e3}
    from _oracle import from_kingdon
    for k, x in named.items():
        expect = np.zeros(32)
        expect[k] = 1.0
        np.testing.assert_allclose(from_kingdon(x), expect, atol=1e-15)
    # E = einf ^ e0 = e+ e- (eq 8), I = e1 e2 e3 e+ e-
    np.testing.assert_allclose(cg.E.to_orthonormal(), _ortho(epm=1.0), atol=0)
    np.testing.assert_allclose(cg.I.to_orthonormal(), _ortho(e123pm=1.0), atol=0)
    np.testing.assert_allclose(cg.e0.to_orthonormal(), _ortho(ep=-0.5, em=0.5), atol=0)
    np.testing.assert_allclose(cg.einf.to_orthonormal(), _ortho(ep=1.0, em=1.0), atol=0)
    np.testing.assert_allclose(cg.ep.to_orthonormal(), _ortho(ep=1.0), atol=0)
    np.testing.assert_allclose(cg.em.to_orthonormal(), _ortho(em=1.0), atol=0)
    assert (cg.ep * cg.ep).isclose(Multivector(1.0)) and (cg.em * cg.em).isclose(Multivector(-1.0))
    assert (cg.e0 | cg.einf).scalar() == -1.0 and (cg.e0 * cg.e0) == Multivector() == (cg.einf * cg.einf)


def test_orthonormal_round_trip(rng):
    for _ in range(100):
        a = rng.standard_normal(32)
        X = Multivector.from_orthonormal(a)
        np.testing.assert_allclose(X.to_orthonormal(), a, rtol=0, atol=1e-15)
        np.testing.assert_allclose(Multivector.from_orthonormal(X.to_orthonormal()).to_array(), X.to_array(),
                                   rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match=r"\(32,\)"):
        Multivector.from_orthonormal(np.zeros(31))
    with pytest.raises(ValueError, match="not finite"):
        Multivector.from_orthonormal(np.full(32, np.nan))


def test_blade_names(rng):
    assert [cg.blade_name(k) for k in (8, 16, 17, 24, 31)] == ["eo", "ei", "e1i", "eoi", "e123oi"]
    assert cg.blade_index("e0") == 8 and cg.blade_index("einf") == 16
    for k in range(32):
        assert cg.blade_index(cg.blade_name(k)) == k
    with pytest.raises(ValueError, match="e\\+ / e- blades are not stored"):
        Multivector({"e1p": 1.0})


def test_pickle_of_the_orthonormal_storage_still_loads(rng):
    for _ in range(20):
        X = Multivector(rng.standard_normal(32))
        # a pickle written before the null basis: state (orthonormal coefficients,)
        old = Multivector.__new__(Multivector)
        old.__setstate__((X.to_orthonormal(),))
        np.testing.assert_allclose(old.to_array(), X.to_array(), rtol=0, atol=1e-15)
        assert pickle.loads(pickle.dumps(X)) == X


@pytest.mark.parametrize("d", [1.0, 3e6, 3e9])
def test_far_entities_keep_their_centre(d):
    """The reason for the storage: e+/e- kept a sphere's centre at 3e6 to ~1e-3 only."""
    c = np.array([d, -0.7 * d, 0.4 * d])
    s = cg.sphere(c, 0.25 * d)
    dec = cg.decompose(s, "ipns")
    assert dec.kind == "sphere"
    np.testing.assert_allclose(dec.center, c, rtol=1e-15)
    assert abs(dec.radius - 0.25 * d) <= 1e-14 * d
    np.testing.assert_allclose(cg.down(cg.up(c)), c, rtol=1e-15)
