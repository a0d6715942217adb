"""cgakin: robot kinematics, stereo vision and visual control in conformal
geometric algebra G(4,1), after Bayro-Corrochano & Zamora-Esquivel (2007).

Conventions (binding everywhere):

* orthonormal basis e1, e2, e3, e+ (``ep``), e- (``em``); e+^2 = 1, e-^2 = -1;
* null vectors e0 = (e- - e+)/2 (origin), einf = e- + e+ (infinity);
  E = einf ^ e0 = e+ e-; I = e1 e2 e3 e+ e-, I^2 = -1;
* 32 coefficients in bitmask order over the null basis (bit 0 = e1, bit 1 = e2,
  bit 2 = e3, bit 3 = e0, bit 4 = einf; blade names 'e12', 'e1i', 'eoi');
  ``to_orthonormal()`` / ``from_orthonormal()`` convert to e+, e- coordinates;
* conformal point X = x + 1/2 x^2 einf + e0 (eq 9);
* ``|`` is the left contraction (the paper's inner product).
"""
from ._core import (  # noqa: F401
    E,
    I,
    Multivector,
    allclose,
    apply,
    blade_index,
    blade_name,
    down,
    e0,
    e1,
    e2,
    e3,
    einf,
    em,
    ep,
    exp,
    log_motor,
    scalar,
    up,
)

__version__ = "0.1.0"

# Each layer's Python-level API lives in its own module and is re-exported here.
from . import control, geometry, ik, kinematics, vision  # noqa: E402,F401
from .geometry import *  # noqa: E402,F401,F403
from .kinematics import *  # noqa: E402,F401,F403
from .vision import *  # noqa: E402,F401,F403
from .ik import *  # noqa: E402,F401,F403
from . import manipulation  # noqa: E402,F401
