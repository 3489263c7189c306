"""Reorientation by a control torque: planned in the orbit plane, optionally flown on the spatial model.

- :mod:`~cubesat_res.analysis.reorient.problem`: the planar problem from a scenario and the results;
- :mod:`~cubesat_res.analysis.reorient.plan`: the table of methods, :func:`~cubesat_res.analysis.reorient.plan.analyse`
  and the verdict; one module a method family (``plan_inverse``, ``plan_time_optimal``, ``plan_min_energy``)
  and the open-loop check of a program on the plant they share (``program_check``);
- :mod:`~cubesat_res.analysis.reorient.flight`: the programs flown on the spatial model (``reorient --fly spatial``),
  and :mod:`~cubesat_res.analysis.reorient.spin_scan` the largest spin at which they still arrive.
"""
