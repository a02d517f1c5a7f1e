"""Table IV fuel model: hand-computed values, floors, conversions, the grade hook."""

from __future__ import annotations

import numpy as np
import pytest

from i24sim.tools.analysis import energy
from i24sim.tools.analysis.energy import AUTHORS, PAPER, FuelModel, fuel_rate, grams_to_gallons, mpg

BETA = 0.01311175  # Table IV


def test_coefficients_are_table_iv():
    assert (energy.C0, energy.C1, energy.C2, energy.C3) == (
        0.14631965,
        0.01217904,
        0.0,
        0.00002743,
    )
    assert (energy.P0, energy.P1, energy.P2) == (0.04553801, 0.04743683, 0.00180224)
    assert (energy.Q0, energy.Q1, energy.BETA) == (0.0, 0.02609037, BETA)


def test_idling_is_c0():
    # v = 0, a = 0: f = C0
    assert fuel_rate(0.0, 0.0) == pytest.approx(0.14631965, rel=1e-12)


def test_constant_speed_hand_value():
    # v = 20 m/s, a = 0: C0 + 20 C1 + 20^3 C3 = 0.14631965 + 0.2435808 + 0.21944
    assert fuel_rate(20.0, 0.0) == pytest.approx(0.60934045, rel=1e-12)


def test_acceleration_hand_value():
    # v = 10, a = 1: C0 + 10 C1 + 1000 C3 + (p0 + 10 p1 + 100 p2) + (q0 + 10 q1)
    # = 0.14631965 + 0.1217904 + 0.02743 + 0.04553801 + 0.4743683 + 0.180224 + 0.2609037
    assert fuel_rate(10.0, 1.0) == pytest.approx(1.25657406, rel=1e-12)


def test_negative_acceleration_has_no_quadratic_term():
    # v = 10, a = -0.1: the a+^2 terms vanish; p-terms are linear in a
    expected = 0.14631965 + 0.1217904 + 0.02743 - 0.1 * (0.04553801 + 0.4743683 + 0.180224)
    assert fuel_rate(10.0, -0.1) == pytest.approx(expected, rel=1e-12)


def test_hard_braking_at_speed_hits_the_floor():
    # v = 20, a = -4: f = 0.60934045 - 4 (p0 + 20 p1 + 400 p2) = -6.25134199 < beta
    assert PAPER.unfloored_rate(20.0, -4.0) == pytest.approx(-6.25134199, rel=1e-9)
    assert fuel_rate(20.0, -4.0) == BETA


def test_authors_variant_fuel_cut_above_5_98():
    # Above 5.98 m/s the authors' code lets the rate drop to 0; below it floors at beta.
    assert fuel_rate(20.0, -4.0, "authors") == 0.0
    assert fuel_rate(3.0, -3.0, "authors") == BETA
    assert fuel_rate(5.97, -3.0, "authors") == BETA
    assert fuel_rate(5.98, -3.0, "authors") == 0.0
    # where f > beta both variants agree
    assert fuel_rate(20.0, 0.0, "authors") == fuel_rate(20.0, 0.0, "paper")
    assert AUTHORS.fuel_cut_speed == 5.98 and PAPER.fuel_cut_speed is None


def test_vectorised_and_broadcast():
    v = np.array([[0.0, 10.0], [20.0, 20.0]])
    a = np.array([0.0, 1.0])
    out = fuel_rate(v, a)
    assert out.shape == (2, 2)
    assert out[0, 0] == pytest.approx(0.14631965)
    assert out[0, 1] == pytest.approx(1.25657406)
    assert np.ndim(fuel_rate(1.0, 0.0)) == 0


def test_conversions():
    # 1 g/s for one hour = 3600 g = 1.268 gal (authors' constant)
    assert grams_to_gallons(3600.0) == pytest.approx(1.268)
    assert energy.GRAMS_PER_GALLON == pytest.approx(2839.1167, rel=1e-6)
    assert mpg(1609.34, 1.0) == pytest.approx(1.0)
    assert np.isnan(mpg(100.0, 0.0))


def test_grade_hook():
    assert fuel_rate(20.0, 0.0, grade=0.0) == pytest.approx(0.60934045)
    with pytest.raises(ValueError, match="no grade term"):
        fuel_rate(20.0, 0.0, grade=0.02)
    graded = FuelModel(name="graded", grade_term=lambda v, a, g: 10.0 * g * v)
    # 0.60934045 + 10 * 0.02 * 20
    assert graded.rate(20.0, 0.0, grade=0.02) == pytest.approx(4.60934045)
    assert graded.rate(20.0, 0.0) == pytest.approx(0.60934045)


def test_unknown_model_name():
    with pytest.raises(ValueError, match="must be one of: paper, authors"):
        fuel_rate(1.0, 0.0, "nope")


def test_the_clear_rav4_fit_by_name_hand_values():
    # clear-reasoning/CLEAR RAV4_2019_COEFFS, written out again: v = 20 m/s, a = 0.5 m/s^2
    c0, c1, c3 = 0.2451048741649357, 0.0038917402957447927, 3.300502213720286e-05
    p0, p1 = 0.014702037699569862, 0.05120281741913924
    p2, q1 = 0.0018737840688257043, 0.018538661491841867
    v, a = 20.0, 0.5
    f = c0 + c1 * v + c3 * v**3 + p0 * a + p1 * a * v + p2 * a * v * v + q1 * a * a * v
    assert fuel_rate(v, a, "clear_rav4") == pytest.approx(f, rel=1e-12)
    # braking hard: the floor beta0 = 0.194 g/s, 15 times Table IV's
    assert fuel_rate(20.0, -3.0, "clear_rav4") == pytest.approx(0.19446296304000468)
    assert "clear_rav4" in energy.FUEL_MODELS
