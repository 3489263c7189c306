"""Array types of the model signatures: float arrays out, anything array-like (floats, lists, arrays) in."""

from __future__ import annotations

from typing import TypeAlias

import numpy as np
import numpy.typing as npt

#: A float64 array, the result of a vectorised model function.
FloatArray: TypeAlias = npt.NDArray[np.float64]
#: What the vectorised model functions accept: a float, a sequence or an array (``np.asarray`` applies).
ArrayLike: TypeAlias = npt.ArrayLike
#: A float or a float array, for inputs used in arithmetic directly (without ``np.asarray``).
Floats: TypeAlias = FloatArray | float
#: The rotation matrix R (body -> trajectory frame), its 9 entries row-major, as the compiled right-hand side passes
#: it to a control law (the tuple of :func:`cubesat_res.models.frames.body_to_traj_nb`) or as a float array.
Rotation9: TypeAlias = FloatArray | tuple[float, ...]
#: A state of the spatial right-hand side (:mod:`cubesat_res.models.dynamics`): a float array, or the tuple of its
#: N_STATE entries that the compiled integrator passes (:func:`cubesat_res.models.dynamics.state_tuple`).
State: TypeAlias = FloatArray | tuple[float, ...]
