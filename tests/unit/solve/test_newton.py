"""The static solver (``solve/newton.py``): its LU factors against LAPACK, and Newton's method with
kept Jacobians against an independent root finder on the same residual."""
import numpy as np
import pytest
from scipy.optimize import root

from lumbar_fmu.model.occupant import Occupant
from lumbar_fmu.model.study_parameters import model_parameters
from lumbar_fmu.parameters.study_variables import study_variables
from lumbar_fmu.solve.equilibrium import static_equilibrium
from lumbar_fmu.solve.newton import lu_apply, lu_factor
from lumbar_fmu.solve.tangent import generalized_forces


@pytest.mark.parametrize("n", [1, 2, 5, 24])
def test_lu_factors_solve_like_lapack(n):
    rng = np.random.default_rng(n)
    for _ in range(20):
        a = rng.normal(size=(n, n))
        if n > 1:
            a[0, 0] = 0.0  # pivoting needed
        b = rng.normal(size=n)
        x = np.linalg.solve(a, b)
        f, piv = a.copy(), np.zeros(n)
        assert lu_factor(f, piv)
        for rhs, ref in ((b, x), (2.0 * b, 2.0 * x)):  # the factors serve again
            y = rhs.copy()
            lu_apply(f, piv, y)
            np.testing.assert_allclose(y, ref, rtol=1e-9, atol=1e-9 * np.max(np.abs(ref)))
    assert not lu_factor(np.ones((3, 3)), np.zeros(3))  # singular
    assert not lu_factor(np.full((2, 2), np.nan), np.zeros(2))


def _corner(**pick):
    values = {v.name: (v.high if pick.get(v.name) == "high" else v.low if pick.get(v.name) == "low" else v.nominal)
              for v in study_variables()}
    return model_parameters(values)


@pytest.mark.parametrize("pick", [{}, {"ComSF": "high", "BendSF": "high", "PCSASF": "high", "VmassSF": "low",
                                       "InertSF": "low", "DMPtSF": "high"}])
def test_the_standing_equilibrium_is_the_root_an_independent_solver_finds(pick):
    # the standing full model: every body but the sacrum free, muscles and IAP; a corner of the
    # study's ranges is the case whose early steps are cut short by the step limit
    joints, muscles, body = _corner(**pick)
    model = Occupant("M50", "relaxed").model("standing", joints=joints, muscle_params=muscles, body=body)
    q, solved = static_equilibrium(model)
    free = np.flatnonzero(solved.free > 0)
    assert np.max(np.abs(generalized_forces(solved, q)[free])) < 1e-8

    def residual(x):
        qq = q.copy()
        qq[free] = x
        return generalized_forces(solved, qq)[free]

    # MINPACK's hybrid method, started 1 mm and 0.01 rad away, on the solved model (its IAP volume)
    start = q[free] + np.where(free % 3 == 2, 0.01, 1e-3)
    sol = root(residual, start, method="hybr", tol=1e-12)
    assert np.max(np.abs(residual(sol.x))) < 1e-6, sol.message
    np.testing.assert_allclose(sol.x, q[free], rtol=0, atol=1e-9)
