"""One way for each engine job (issue 17 item 4): the dense and sparse assembly are
views of one set of triplets, one isolator's element map is its row of the batched
maps, and the forces on the foundation take one path whichever analysis asks."""

from __future__ import annotations

import numpy as np
import pytest

import vibiso
from vibiso.analysis.response import load_vector
from vibiso.engine import elements
from vibiso.engine.assembly import assemble
from vibiso.engine.plan import Plan


@pytest.mark.parametrize("name", ["single_stage", "two_stage", "rafted"])
def test_the_sparse_assembly_holds_the_dense_numbers(name, request):
    system = request.getfixturevalue(name)
    dense, sparse = assemble(system), assemble(system, sparse=True)
    for matrix in ("mass", "stiffness", "structural", "damping"):
        desired = getattr(dense, matrix)  # the same triplets, summed in another order
        np.testing.assert_allclose(getattr(sparse, matrix).toarray(), desired, rtol=1e-13,
                                   atol=1e-14 * np.abs(desired).max(), err_msg=matrix)


def test_one_isolators_map_is_its_row_of_the_batched_maps(two_stage):
    columns, local = elements.element_maps(two_stage)
    for n, iso in enumerate(two_stage.isolators):
        by_object, by_index = elements.element_map(two_stage, iso), elements.element_map(
            two_stage, n)
        on = columns[n] >= 0
        np.testing.assert_array_equal(by_object.dofs, columns[n][on])
        np.testing.assert_array_equal(by_index.local, local[n][:, on])
        np.testing.assert_array_equal(by_object.local, by_index.local)


def test_the_load_response_and_the_transmitted_forces_agree_on_the_foundation(two_stage):
    freq = np.array([3.0, 17.0, 60.0])
    load = load_vector(two_stage, "machine.Fz")
    response = vibiso.load_response(two_stage, freq, load, method="direct")
    direct = vibiso.transmitted_forces(two_stage, freq, "machine.Fz", method="direct")
    np.testing.assert_allclose(response.transmitted_forces().values, direct.values,
                               rtol=1e-10, atol=1e-12 * np.abs(direct.values).max())


def test_the_static_solve_balances_the_load(two_stage):
    rhs = np.random.default_rng(0).standard_normal((two_stage.ndof, 2))
    u, method = Plan(two_stage).solve_static(rhs)
    assert method == "dense symmetric"
    np.testing.assert_allclose(assemble(two_stage).stiffness @ u, rhs, atol=1e-9)
