"""cgakin.kinematics: serial chains as joint axis lines (paper section 4.4-5).

``Chain`` is the immutable model of a serial robot: joint axis lines at the home
configuration (eq 57, 127), the home tip pose, limits and names.  Forward
kinematics is the product of joint motors (eq 58); the Jacobian comes from the
moved axis lines L'_j (eq 71) as x' . L'_j (eq 72-73).

Shapes (docs/design.md section 2): q (dof,) or (N,dof); poses (4,4) / (N,4,4);
Jacobians (6,dof) / (N,6,dof) with rows [linear; angular] in world axes at the
tip (Pinocchio's LOCAL_WORLD_ALIGNED).

>>> from cgakin.kinematics import Chain
>>> arm = Chain.from_dh([[0.7, 0, 0, 0], [0.4, 0, 0, 0]])
>>> arm.fk([0.0, 0.0])[:3, 3]
array([1.1, 0. , 0. ])
"""
from ._core import Chain, IkResult

__all__ = ["Chain", "IkResult"]
