"""Mass and geometric properties of a box-shaped CubeSat, SI units, body axes.

Body frame ``Oxyz``: origin at the centre of mass, axes parallel to the box edges, ``x`` the
long axis (Barinova et al. 2021, Fig. 1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SatelliteParams:
    """Physical parameters of the satellite, as the models use them.

    Attributes
    ----------
    name : str
        Display name.
    mass_kg : float
        Mass m [kg].
    length_m : float
        Length l of the long (x) edge [m].
    reference_area_m2 : float
        Area S of the front (+x) face [m^2] (Barinova et al. 2021, eq. (2)).
    side_area_ratio : float
        k_s = side-face area / S [-] (Barinova et al. 2021, eq. (2)).
    drag_coefficient : float
        c0 [-], 2…3, design value 2.2 (Barinova et al. 2021, eq. (2)).
    inertia_kg_m2 : numpy.ndarray, shape (3, 3)
        Inertia tensor about the centre of mass in body axes [kg m^2], with the sign
        convention of Barinova et al. 2021, eq. (1): off-diagonal entries are −I_xy, −I_xz, −I_yz.
    com_offset_m : numpy.ndarray, shape (3,)
        Δ = (Δx, Δy, Δz): centre of mass relative to the geometric centre, body axes [m].
        Δx > 0 (towards the front face) is statically stable.
    """

    name: str
    mass_kg: float
    length_m: float
    reference_area_m2: float
    side_area_ratio: float
    drag_coefficient: float
    inertia_kg_m2: np.ndarray
    com_offset_m: np.ndarray

    @property
    def transverse_inertia_kg_m2(self) -> float:
        """I_n = (I_y + I_z) / 2 [kg m^2] (Barinova et al. 2021, after eq. (5))."""
        return 0.5 * (float(self.inertia_kg_m2[1, 1]) + float(self.inertia_kg_m2[2, 2]))

    @property
    def products_of_inertia_kg_m2(self) -> tuple[float, float, float]:
        """(I_xy, I_xz, I_yz) [kg m^2] as named in eq. (1) (the tensor holds their negatives)."""
        i = self.inertia_kg_m2
        return (-float(i[0, 1]), -float(i[0, 2]), -float(i[1, 2]))
