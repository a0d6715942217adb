"""The result types of the closed-form IK (cgakin.ik): one answer with every
branch, and the batch form in fixed slots.  Re-exported by :mod:`cgakin.ik`."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from ._core import reach_reasons, reach_verdicts

__all__ = ["IkBranches", "IkBatch", "REACH_VERDICTS"]

#: Verdict names in the order of the integer codes (``IkBatch.reach_code``).
REACH_VERDICTS = tuple(reach_verdicts())
_VERDICTS = np.array(REACH_VERDICTS, dtype=object)
_REASONS = np.array(reach_reasons(), dtype=object)

@dataclass
class IkBranches:
    """One IK answer: the verdict and every branch.

    Attributes: ``reach`` (verdict), ``reason`` (why), ``solutions`` (k, dof) joint
    vectors in radians, ``labels`` (k branch names), ``within_limits`` (k,) bools,
    ``entities`` (dict of Multivectors of the first branch, if requested).
    """

    reach: str
    reason: str
    solutions: np.ndarray
    labels: list
    within_limits: np.ndarray
    entities: Optional[dict] = field(default=None, repr=False)

    def __len__(self) -> int:
        return len(self.labels)


@dataclass
class IkBatch:
    """The IK answers of N targets in fixed branch slots (the batch form of :class:`IkBranches`).

    Slot k holds the branch ``labels[k]`` for every target.  Attributes:
    ``solutions`` (N, K, dof) joint vectors, NaN where ``valid`` is False; ``valid``
    (N, K); ``within_limits`` (N, K) (False where not valid); ``reach_code`` (N,)
    indices into :data:`REACH_VERDICTS` and ``reason_code`` (N,); ``reach`` and
    ``reason`` (N,) the verdict and reason strings of the single call (object arrays,
    made on first use); ``labels`` (K,); ``extra`` (N,) the number of further branches
    that had no slot of their own (only where several arm planes solve one pose: the
    wrist point on the base axis with a gripper plane; :meth:`Arm5.ik` returns them all).
    """

    solutions: np.ndarray
    valid: np.ndarray
    within_limits: np.ndarray
    reach_code: np.ndarray
    reason_code: np.ndarray
    labels: list
    extra: np.ndarray

    @property
    def reach(self) -> np.ndarray:
        """(N,) object array: the verdict name of each target (:data:`REACH_VERDICTS` of ``reach_code``)."""
        return _VERDICTS[self.reach_code]

    @property
    def reason(self) -> np.ndarray:
        """(N,) object array: the reason text of each target's verdict (from ``reason_code``)."""
        return _REASONS[self.reason_code]

    def __len__(self) -> int:
        return len(self.reach_code)


def _batch(d) -> IkBatch:
    return IkBatch(d["solutions"], d["valid"], d["within_limits"], d["reach_code"], d["reason_code"],
                   list(d["labels"]), d["extra"])


def _branches(answer, entities=None) -> IkBranches:
    reach, reason, q, labels, ok = answer
    return IkBranches(reach, reason, q, list(labels), ok, entities)


IkBranches.__module__ = IkBatch.__module__ = "cgakin.ik"
