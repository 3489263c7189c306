"""The control-law registry of the spatial right-hand side: the table, the parameter blocks, the compiled dispatch."""

from __future__ import annotations

import ast
import inspect
import math
import textwrap
import typing

import numpy as np
import pytest

from cubesat_res.models import dynamics as dyn
from cubesat_res.models import dynamics_inputs as dyn_in
from cubesat_res.models.control_laws import bdot, layout, pitch, registry


def _dispatch_branches():
    """{id name compared with ``law``: name of the torque function that branch returns}, from the source."""
    fn = getattr(registry.control_torque_nb, "py_func", registry.control_torque_nb)
    tree = ast.parse(textwrap.dedent(inspect.getsource(fn)))
    out = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and isinstance(node.test, ast.Compare):
            cmp = node.test
            assert isinstance(cmp.left, ast.Name) and cmp.left.id == "law" and isinstance(cmp.ops[0], ast.Eq)
            ret = node.body[0]
            assert isinstance(ret, ast.Return) and isinstance(ret.value, ast.Call)
            out[cmp.comparators[0].id] = ret.value.func.id
    return out


def test_every_registered_law_is_dispatched_and_every_dispatch_is_registered():
    branches = _dispatch_branches()
    dispatched = {getattr(registry, name): fn for name, fn in branches.items()}
    registered = {law.law_id: law.torque_nb for law in registry.LAWS if law.torque_nb is not None}
    assert set(dispatched) == set(registered), "registry.LAWS and the branches of control_torque_nb differ"
    for law_id, fn_name in dispatched.items():
        torque = registered[law_id]
        assert getattr(torque, "__name__", None) == fn_name, f"law {law_id} dispatches to {fn_name}"


def test_table_ids_names_and_blocks():
    ids = [law.law_id for law in registry.LAWS]
    names = [law.name for law in registry.LAWS]
    assert len(set(ids)) == len(ids) and len(set(names)) == len(names)
    assert registry.LAWS_BY_NAME["none"].law_id == dyn.CONTROL_NONE == 0
    assert dyn.CONTROL_LAWS == {law.name: law.law_id for law in registry.LAWS}
    for law in registry.LAWS:
        assert layout.size(law.params) <= dyn.N_CONTROL, f"{law.name}: the block exceeds N_CONTROL slots"
        hints = typing.get_type_hints(law.params)
        assert all(hints[f] is float for f in law.params._fields), f"{law.name}: a block holds floats only"


def test_offsets_follow_the_declared_blocks():
    """The slot constants are the field positions (no offsets kept by hand), and packing keeps that order."""
    assert (bdot.BDOT_GAIN, bdot.BDOT_FIELD, bdot.BDOT_NMAX, bdot.N_BDOT_PARAMS) == (0, 10, 13, 14)
    assert (pitch.PB_EPS, pitch.PB_RATE_S, pitch.N_BANG_BANG_PARAMS) == (4, 12, 13)
    assert (pitch.PT_OFFSET, pitch.PT_DT, pitch.N_TABLE_PARAMS) == (0, 3, 4)
    cp = bdot.bdot_params(42400.0, 0.2, 1.0, raan_rad=0.5, field_model="igrf", earth_angle0_rad=0.25)
    rec = bdot.BdotParams(*cp)
    assert (rec.gain, rec.max_dipole, rec.raan, rec.field, rec.earth_angle0) == (
        42400.0,
        0.2,
        0.5,
        bdot.FIELD_IGRF,
        0.25,
    )


def test_build_params_takes_the_typed_block_and_checks_its_size():
    from cubesat_res.models.satellite import SatelliteParams

    sat = SatelliteParams("t", 1.8, 0.328, 0.01, 3.28, 2.2, np.diag([0.004, 0.014, 0.014]), np.array([0.05, 0.0, 0.0]))
    rec = pitch.BangBangParams(*np.arange(1.0, 14.0))
    p = dyn_in.build_params(
        sat,
        lambda h: np.full(np.shape(h), 1e-11),
        (3e5, 3e5),
        orbital_decay=False,
        control_law="pitch-bang-bang",
        control_params=rec,
    )
    assert p[dyn.P_CONTROL_LAW] == registry.CONTROL_PITCH_BANG_BANG
    np.testing.assert_array_equal(p[dyn.P_CONTROL : dyn.P_CONTROL + 13], np.arange(1.0, 14.0))
    with pytest.raises(ValueError, match="pitch-table.*4 parameters"):
        dyn_in.build_params(
            sat,
            lambda h: np.full(np.shape(h), 1e-11),
            (3e5, 3e5),
            orbital_decay=False,
            control_law="pitch-table",
            control_params=np.zeros(5),
        )


def test_dispatch_equals_the_law_itself():
    """Through the seam each law gives exactly its own torque; an unknown id gives none."""
    r = (math.cos(0.3), 0.0, math.sin(0.3), 0.0, 1.0, 0.0, -math.sin(0.3), 0.0, math.cos(0.3))
    y = np.array([1.0, 0.0, 0.0, 0.0, 0.01, 0.02, -0.01, 3.2e5, 0.4])
    cp = np.zeros(32)
    cp[:14] = bdot.bdot_params(42400.0, 0.2, 1.2)
    blocks = {
        registry.CONTROL_BDOT: bdot.bdot_params(42400.0, 0.2, 1.2),
        registry.CONTROL_PITCH_BANG_BANG: np.array(
            [0.5, 0.0, 1e-4, 0.01, 1e-5, 1e9, 1.0, 10.0, 20.0, 0.0, 0.0, 0.2, 0.01]
        ),
        registry.CONTROL_PITCH_TABLE: np.array([4.0, 3.0, 0.0, 10.0, 1e-4, 2e-4, 3e-4]),
    }
    for law in registry.LAWS:
        if law.torque_nb is None:
            continue
        c = np.zeros(32)
        c[: blocks[law.law_id].size] = blocks[law.law_id]
        via = registry.control_torque_nb(law.law_id, 5.0, y, c, r, 0.001, 0.002, 0.0005, 1.1e-3)
        assert via == law.torque_nb(5.0, y, c, r, 0.001, 0.002, 0.0005, 1.1e-3)
        assert any(v != 0.0 for v in via), law.name
    assert registry.control_torque_nb(99, 5.0, y, cp, r, 0.001, 0.002, 0.0005, 1.1e-3) == (0.0, 0.0, 0.0)
