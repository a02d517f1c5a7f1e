"""Fuel model of the seed paper: the fitted Toyota RAV4 polynomial (Table IV), vectorised.

The paper simplifies the physics-based energy model of Lee et al. (2021) to a polynomial in
speed ``v`` [m/s] and acceleration ``a`` [m/s^2] at road grade 0::

    f(v, a) = C0 + C1 v + C2 v^2 + C3 v^3 + p0 a + p1 a v + p2 a v^2 + q0 a+^2 + q1 a+^2 v
    g(v, a) = max(f(v, a), beta)            a+ = max(a, 0)

``g`` is the fuel rate [g/s]. Fuel mass converts to volume with the authors' constant
1 g/s = 1.268 gal/h (about 2,839 g per US gallon) and MPG = miles / gallons with
1 mile = 1609.34 m.

Two variants are provided:

* :data:`PAPER` (default) -- the formula as printed: floor ``beta`` at every speed.
* :data:`AUTHORS` -- the authors' code variant: the floor ``beta`` applies only below
  5.98 m/s; above it the engine cuts fuel and the floor is 0.

and, for comparisons with the CIRCLES consortium's simulators, :data:`CLEAR_RAV4`, their own
fit of a 2019 RAV4 in the same polynomial form (other coefficients; docs/platoon.md).

Road grade: the paper's fit has grade 0 and so does :data:`PAPER`. A :class:`FuelModel` may
carry a ``grade_term(v, a, grade) -> [g/s]`` callable, added to ``f`` before the floor; it is
the hook for a fit with a grade term (``grade`` is the road grade as rise over run).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "AUTHORS",
    "AUTHORS_FUEL_CUT_SPEED",
    "BETA",
    "C0",
    "C1",
    "C2",
    "C3",
    "CLEAR_RAV4",
    "FUEL_MODELS",
    "GAL_PER_HOUR_PER_GRAM_PER_SECOND",
    "GRAMS_PER_GALLON",
    "METERS_PER_MILE",
    "P0",
    "P1",
    "P2",
    "PAPER",
    "Q0",
    "Q1",
    "FuelModel",
    "fuel_model",
    "fuel_rate",
    "grams_to_gallons",
    "mpg",
]

C0 = 0.14631965  # [g/s] C_0, Table IV
"""Constant term of the fuel rate."""
C1 = 0.01217904  # [g/s per m/s] C_1, Table IV
"""Linear speed term."""
C2 = 0.0  # [g/s per (m/s)^2] C_2, Table IV
"""Quadratic speed term (0 in the fit)."""
C3 = 0.00002743  # [g/s per (m/s)^3] C_3, Table IV
"""Cubic speed term."""
P0 = 0.04553801  # [g/s per m/s^2] p_0, Table IV
"""Acceleration term."""
P1 = 0.04743683  # [g/s per (m/s^2 * m/s)] p_1, Table IV
"""Acceleration x speed term."""
P2 = 0.00180224  # [g/s per (m/s^2 * (m/s)^2)] p_2, Table IV
"""Acceleration x speed^2 term."""
Q0 = 0.0  # [g/s per (m/s^2)^2] q_0, Table IV
"""Positive-acceleration squared term (0 in the fit)."""
Q1 = 0.02609037  # [g/s per ((m/s^2)^2 * m/s)] q_1, Table IV
"""Positive-acceleration squared x speed term."""
BETA = 0.01311175  # [g/s] beta, minimum fuel rate, Table IV
"""Floor of the fuel rate (the paper's fuel-cut criterion)."""

AUTHORS_FUEL_CUT_SPEED = 5.98  # [m/s] authors' energy-model code: floor beta only below it
"""Speed above which the authors' code lets the fuel rate drop to 0 (fuel cut)."""

GAL_PER_HOUR_PER_GRAM_PER_SECOND = 1.268  # [gal/h per g/s] authors' energy-model constant
"""1 g/s of gasoline is 1.268 US gal/h."""
GRAMS_PER_GALLON = 3600.0 / GAL_PER_HOUR_PER_GRAM_PER_SECOND  # [g/gal] about 2,839
"""Mass of one US gallon of gasoline implied by the authors' constant."""
METERS_PER_MILE = 1609.34  # [m] statute mile, as used for MPG
"""Metres per mile."""

GradeTerm = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class FuelModel:
    """Polynomial fuel-rate model ``g(v, a) = max(f(v, a), floor)`` [g/s].

    Attributes:
        name: short name (``"paper"``, ``"authors"`` or your own).
        c0, c1, c2, c3: speed polynomial coefficients (Table IV) [g/s per (m/s)^k].
        p0, p1, p2: acceleration x speed^k coefficients (Table IV).
        q0, q1: positive-acceleration squared x speed^k coefficients (Table IV).
        beta: minimum fuel rate [g/s] (Table IV).
        fuel_cut_speed: if set [m/s], the floor ``beta`` applies only below this speed and
            the floor is 0 at or above it (the authors' code: 5.98 m/s). ``None``: floor
            ``beta`` everywhere (the paper's formula).
        grade_term: optional ``grade_term(v, a, grade) -> [g/s]`` added to ``f`` before the
            floor when a road grade is given; ``None`` means the model is for grade 0 only.
    """

    name: str = "paper"
    c0: float = C0
    c1: float = C1
    c2: float = C2
    c3: float = C3
    p0: float = P0
    p1: float = P1
    p2: float = P2
    q0: float = Q0
    q1: float = Q1
    beta: float = BETA
    fuel_cut_speed: float | None = None
    grade_term: GradeTerm | None = None

    def unfloored_rate(
        self, speed: ArrayLike, accel: ArrayLike, grade: ArrayLike | None = None
    ) -> np.ndarray:
        """Polynomial ``f(v, a)`` (plus the grade term) before the floor [g/s].

        Args:
            speed: speed v [m/s].
            accel: acceleration a [m/s^2].
            grade: road grade (rise over run) or ``None`` for grade 0.
        """
        v, a = np.broadcast_arrays(
            np.asarray(speed, dtype=np.float64), np.asarray(accel, dtype=np.float64)
        )
        shape = v.shape
        v = v.reshape(-1)
        a = a.reshape(-1)
        # C0 + v (C1 + v (C2 + v C3)), evaluated in place to keep temporaries few.
        f = v * self.c3
        f += self.c2
        f *= v
        f += self.c1
        f *= v
        f += self.c0
        # a (p0 + v (p1 + v p2))
        term = v * self.p2
        term += self.p1
        term *= v
        term += self.p0
        term *= a
        f += term
        # a+^2 (q0 + q1 v)
        a_pos = np.maximum(a, 0.0)
        a_pos *= a_pos
        np.multiply(v, self.q1, out=term)
        term += self.q0
        term *= a_pos
        f += term
        if grade is not None:
            g = np.broadcast_to(np.asarray(grade, dtype=np.float64), shape).reshape(-1)
            if self.grade_term is not None:
                f += self.grade_term(v, a, g)
            elif np.any(g != 0.0):
                raise ValueError(
                    f"fuel model {self.name!r} has no grade term (grade must be 0); "
                    "give FuelModel(grade_term=...) to model road grade"
                )
        return f.reshape(shape)

    def rate(
        self, speed: ArrayLike, accel: ArrayLike, grade: ArrayLike | None = None
    ) -> np.ndarray:
        """Fuel rate ``g(v, a)`` [g/s] with the model's floor.

        The arguments are those of :meth:`unfloored_rate`: speed v [m/s], acceleration a
        [m/s^2] and road grade (rise over run, ``None`` for grade 0).
        """
        f = self.unfloored_rate(speed, accel, grade)
        if self.fuel_cut_speed is None:
            np.maximum(f, self.beta, out=f)
            return f
        v = np.asarray(speed, dtype=np.float64)
        floor = np.where(v < self.fuel_cut_speed, self.beta, 0.0)
        np.maximum(f, floor, out=f)
        return f


PAPER = FuelModel(name="paper")
"""The paper's formula: ``g = max(f, beta)`` at every speed (default)."""

AUTHORS = FuelModel(name="authors", fuel_cut_speed=AUTHORS_FUEL_CUT_SPEED)
"""The authors' code variant: floor ``beta`` below 5.98 m/s, fuel cut (floor 0) above."""

CLEAR_RAV4 = FuelModel(
    # the RAV4_2019_COEFFS of the clear-reasoning/CLEAR repository (the CIRCLES consortium's
    # polynomial fit of a 2019 RAV4 to an Autonomie model), "beta0" as the floor
    name="clear_rav4",
    c0=0.2451048741649357, c1=0.0038917402957447927, c2=0.0, c3=3.300502213720286e-05,
    p0=0.014702037699569862, p1=0.05120281741913924, p2=0.0018737840688257043,
    q0=0.0, q1=0.018538661491841867, beta=0.19446296304000468,
)
"""The CIRCLES consortium's RAV4 2019 fit (another fit of the same car; for comparisons only)."""

FUEL_MODELS: dict[str, FuelModel] = {"paper": PAPER, "authors": AUTHORS, "clear_rav4": CLEAR_RAV4}
"""Named fuel models accepted wherever a model name is."""


def fuel_model(model: str | FuelModel = "paper") -> FuelModel:
    """Return a :class:`FuelModel` from a name (``"paper"``, ``"authors"``) or a model.

    Raises:
        ValueError: unknown name.
    """
    if isinstance(model, FuelModel):
        return model
    try:
        return FUEL_MODELS[model]
    except KeyError:
        raise ValueError(
            f"fuel model = {model!r} (must be one of: {', '.join(FUEL_MODELS)})"
        ) from None


def fuel_rate(
    speed: ArrayLike,
    accel: ArrayLike,
    model: str | FuelModel = "paper",
    grade: ArrayLike | None = None,
) -> np.ndarray:
    """Fuel rate ``g(v, a)`` [g/s] of Table IV's RAV4 model.

    Args:
        speed: speed v [m/s].
        accel: acceleration a [m/s^2].
        model: ``"paper"`` (default), ``"authors"`` or a :class:`FuelModel`.
        grade: road grade (rise over run); ``None``/0 as in the paper.
    """
    return fuel_model(model).rate(speed, accel, grade)


def grams_to_gallons(grams: ArrayLike) -> np.ndarray:
    """Convert fuel mass [g] to US gallons [gal] with the authors' 1 g/s = 1.268 gal/h."""
    return np.asarray(grams, dtype=np.float64) * (GAL_PER_HOUR_PER_GRAM_PER_SECOND / 3600.0)


def mpg(distance_m: ArrayLike, gallons: ArrayLike) -> np.ndarray:
    """Miles per gallon from distance [m] and fuel [gal]; NaN where no fuel was used.

    Args:
        distance_m: distance travelled [m].
        gallons: fuel used [gal].
    """
    d = np.asarray(distance_m, dtype=np.float64)
    gal = np.asarray(gallons, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = (d / METERS_PER_MILE) / gal
    return np.where(gal > 0.0, out, np.nan)
