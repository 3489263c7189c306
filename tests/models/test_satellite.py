"""Tests of models.satellite: composite-box mass properties (Belokonov & Kramlikh 2022, appendix A)."""

import numpy as np

from cubesat_res.models.satellite import box_face_areas_m2, composite_box_properties


def test_one_box_has_the_textbook_inertia_about_its_centre():
    m, size = 2.0, np.array([0.3, 0.1, 0.2])
    mass, com, tensor, centre, extent = composite_box_properties(
        np.array([m]), size[None, :], np.array([[0.1, 0.0, -0.2]])
    )
    a, b, c = size
    assert mass == m
    np.testing.assert_allclose(com, [0.1, 0.0, -0.2], rtol=0, atol=1e-15)
    np.testing.assert_allclose(tensor, m / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b]), rtol=1e-14)
    np.testing.assert_allclose(centre, com, atol=1e-15)
    np.testing.assert_allclose(extent, size, rtol=1e-15)
    np.testing.assert_allclose(
        box_face_areas_m2(extent), (b * c, a * max(b, c)), rtol=1e-14
    )  # extent = hi - lo: round-off


def test_two_boxes_parallel_axis_and_products_of_inertia():
    # two point-like boxes at (±d, ±d, 0): the xy product of inertia is Σ m x y = 2 m d², tensor entry −I_xy
    m, d, eps = 1.0, 0.1, 1e-9
    size = np.full((2, 3), eps)
    mass, com, tensor, _, _ = composite_box_properties(np.array([m, m]), size, np.array([[d, d, 0.0], [-d, -d, 0.0]]))
    assert mass == 2 * m
    np.testing.assert_allclose(com, 0.0, atol=1e-15)
    np.testing.assert_allclose(tensor[0, 1], -2 * m * d * d, rtol=1e-9)
    np.testing.assert_allclose(np.diag(tensor), [2 * m * d * d, 2 * m * d * d, 4 * m * d * d], rtol=1e-9)
