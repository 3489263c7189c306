"""Write cubesat_res/numerics/dop853_coefficients.py: the DOP853 tableau as exact float literals.

The numbers are those of the DOP853 code (Hairer, Nørsett & Wanner, Solving ODEs I, 2nd ed.,
§II.10), read from scipy's copy of them and printed with ``repr`` (shortest exact round trip).
Run once; tests/numerics/test_dop853_coefficients.py checks the result against scipy bit for bit.
"""

from pathlib import Path

import numpy as np
from scipy.integrate._ivp import dop853_coefficients as c

OUT = Path(__file__).resolve().parents[2] / "cubesat_res" / "analysis" / "dop853_coefficients.py"


def vec(v, indent="    "):
    return "[\n" + "".join(f"{indent}{float(x)!r},\n" for x in v) + "]"


def mat(m):
    rows = []
    for r in np.asarray(m):
        nz = np.flatnonzero(r)
        if nz.size == 0:
            rows.append("    [0.0] * %d,\n" % r.size)
        else:
            rows.append("    [" + ", ".join(repr(float(x)) for x in r) + "],\n")
    return "[\n" + "".join(rows) + "]"


text = f'''"""Dormand–Prince 8(5,3) coefficients of the DOP853 code (Hairer, Nørsett & Wanner, *Solving Ordinary
Differential Equations I*, 2nd ed., Springer 1993, §II.10, and the authors' Fortran code DOP853).

Stages, weights and error estimators of the order-8 method with 5th- and 3rd-order error estimates,
and the extra stages and coefficients of its 7th-order dense output. Generated as exact float
literals by ``tools/dop853/generate_dop853_coefficients.py``; equal bit for bit to the arrays of
``scipy.integrate._ivp.dop853_coefficients`` (tests/numerics/test_dop853_coefficients.py).
"""

import numpy as np

#: Stages of the method proper (the error estimate uses N_STAGES + 1 evaluations).
N_STAGES = {c.N_STAGES}
#: Stages including the three of the dense output.
N_STAGES_EXTENDED = {c.N_STAGES_EXTENDED}
#: Degree of the dense-output polynomial.
INTERPOLATOR_POWER = {c.INTERPOLATOR_POWER}

#: Nodes c_i, shape ({c.C.size},).
C = np.array({vec(c.C)})

#: Runge–Kutta matrix a_ij, shape {c.A.shape}.
A = np.array({mat(c.A)})

#: Weights b_i of the 8th-order solution, shape ({c.B.size},).
B = np.array({vec(c.B)})

#: 3rd-order error estimator, shape ({c.E3.size},).
E3 = np.array({vec(c.E3)})

#: 5th-order error estimator, shape ({c.E5.size},).
E5 = np.array({vec(c.E5)})

#: Dense-output coefficients d_ij, shape {c.D.shape}.
D = np.array({mat(c.D)})
'''
OUT.write_text(text, encoding="utf-8")
print("wrote", OUT)
