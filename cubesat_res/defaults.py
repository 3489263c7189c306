"""Numerical defaults, in one place: every layer (config, analysis, numerics) reads them from here.

Each value carries its unit and the reason it was chosen. Changing one changes results: the shipped
scenarios' outputs are regression-checked byte for byte.
"""

#: Relative tolerance of the adaptive spatial integrator [-] (scenario ``simulation.rtol``): the paper's
#: figures (α, φ over weeks) agree with a 1e-12 reference to < 1e-4 rad at this value (tests/numerics).
RTOL = 1e-9
#: Absolute tolerance of the spatial integrator [units of each state: -, rad/s] (``simulation.atol``): the
#: quaternion and rates (|ω| ≈ 1e-3 rad/s) are then controlled relatively by ``RTOL`` down to 1e-12.
#: The altitude and the argument of latitude get floors of their own (``numerics.integrate``).
ATOL = 1e-12
#: Output (log) step of ``simulate`` [s] (``simulation.output_step_s``): ≥ 20 samples per period of the
#: fastest motion of a 200–500 km CubeSat (the spin about the axis, periods of minutes).
OUTPUT_STEP_S = 5.0
#: Simulated time between the integrator's returns to Python [s]: progress, Ctrl-C latency and the
#: streaming block size; it does not change the steps taken.
CHUNK_S = 1000.0

#: Tolerances of the planar, switched-control and spatial reorientation flights [-] and their absolute
#: counterpart [rad, rad/s]: tighter than ``RTOL`` because their verdicts compare end states with
#: boxes of 1e-3 rad and switch times located on the dense output.
CONTROL_RTOL = 1e-10
CONTROL_ATOL = 1e-12
#: Tolerances of the spatial B-dot run [-, rad/s]: ``detumble`` settles |ω| to ≈ 1e-4 rad/s targets, so a
#: looser absolute tolerance than ``ATOL`` suffices and keeps a day-long detumbling run fast.
BDOT_RTOL = 1e-9
BDOT_ATOL = 1e-10

#: Initial capacity of the recorded step times (``record_steps``) [steps]; the log grows as needed.
STEP_LOG_START = 4096
