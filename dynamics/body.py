"""One link of an arm model: a rigid body and the paper's pseudo-inertia J.

A body is its mass (kg), centre of mass (m, in the link frame) and inertia
tensor about the centre of mass (kg·m², link axes). The paper's 4x4
pseudo-inertia J = ∫ r rᵀ dm (r = (x, y, z, 1) in the link frame) is what the
recurrences use; :meth:`Body.from_pseudo_inertia` inverts it (payload updates).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dynamics import ranges
from dynamics.errors import InvalidModel
from dynamics.joint import finite


@dataclass(frozen=True, eq=False)
class Body:
    """Rigid link: mass (kg), centre of mass ``com`` (m, link frame) and
    inertia tensor ``inertia`` about the centre of mass (kg·m², link axes)."""

    mass: float
    com: np.ndarray
    inertia: np.ndarray
    name: str = ""
    #: Also require the triangle inequality on the principal moments (a mass
    #: distribution exists). Some published tables break it (the Puma 560's
    #: massless link 1 carries only a rotor inertia; the Stanford arm's link 5
    #: has moments 0.003, 0.0004, 0): the built-in models pass ``strict=False``.
    strict: bool = True

    def __post_init__(self) -> None:
        where = f"links/{self.name}"
        mass = float(finite(self.mass, where, "mass"))
        com = finite(self.com, where, "com").reshape(3)
        inertia = finite(self.inertia, where, "inertia")
        if inertia.shape == (3,):
            inertia = np.diag(inertia)
        inertia = inertia.reshape(3, 3)
        if mass < 0:
            raise InvalidModel(f"{where}: mass must be >= 0, got {mass}",
                               pointer=f"{where}/mass", field="mass", value=mass)
        for fld, value, largest, unit in (("mass", mass, ranges.MASS, "kg"),
                                          ("com", com, ranges.LENGTH, "m"),
                                          ("inertia", inertia, ranges.INERTIA, "kg·m²")):
            ranges.within(value, largest, f"{where}/{fld}", f"{where}: {fld}", unit)
        if not np.allclose(inertia, inertia.T, atol=1e-12):
            raise InvalidModel(f"{where}: inertia must be symmetric",
                               pointer=f"{where}/inertia", field="inertia", value=inertia.tolist())
        eig = np.linalg.eigvalsh(inertia)
        tol = 1e-12 * max(1.0, float(np.max(np.abs(eig))))
        ordered = np.sort(eig)
        triangle_broken = ordered[0] + ordered[1] < ordered[2] - tol
        if eig[0] < -tol or (self.strict and triangle_broken):
            raise InvalidModel(f"{where}: inertia is not physically valid (principal moments "
                               f"{eig.tolist()} must be >= 0 and satisfy the triangle "
                               "inequality)", pointer=f"{where}/inertia", field="inertia",
                               value=inertia.tolist())
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "com", com)
        object.__setattr__(self, "inertia", inertia)

    def inertia_about_origin(self) -> np.ndarray:
        """Inertia tensor about the link frame origin (3x3, parallel axes)."""
        c = self.com
        return self.inertia + self.mass * (float(c @ c) * np.eye(3) - np.outer(c, c))

    def pseudo_inertia(self) -> np.ndarray:
        """The paper's 4x4 J = ∫ r rᵀ dm with r = (x, y, z, 1) in link frame."""
        i_o = self.inertia_about_origin()
        sigma = 0.5 * np.trace(i_o) * np.eye(3) - i_o
        j = np.zeros((4, 4))
        j[:3, :3] = sigma
        j[:3, 3] = j[3, :3] = self.mass * self.com
        j[3, 3] = self.mass
        return j

    @staticmethod
    def from_pseudo_inertia(j: np.ndarray, name: str = "", strict: bool = True) -> Body:
        """Inverse of ``pseudo_inertia`` (raises InvalidModel if not physical)."""
        j = np.asarray(j, dtype=float)
        mass = float(j[3, 3])
        com = j[:3, 3] / mass if mass > 0 else np.zeros(3)
        sigma = j[:3, :3]
        i_o = np.trace(sigma) * np.eye(3) - sigma
        inertia = i_o - mass * (float(com @ com) * np.eye(3) - np.outer(com, com))
        return Body(mass, com, inertia, name, strict)

    def combined(self, other: Body) -> Body:
        """The rigid union of two bodies given in the same frame."""
        return Body.from_pseudo_inertia(self.pseudo_inertia() + other.pseudo_inertia(),
                                        self.name, self.strict and other.strict)
