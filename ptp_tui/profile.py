"""Rest-to-rest jerk-limited (double-S, 7 phase) profiles, in closed form and vectorised.

A profile moves a distance d from rest to rest under |v| <= v_max, |a| <= a_max,
|j| <= j_max in minimum time. The acceleration half is jerk +j for Tj, constant
acceleration for Ta - 2 Tj, jerk -j for Tj; then a cruise of Tv at the peak
velocity; then the acceleration half mirrored in time. Every case (cruise reached
or not, a_max reached or not) has a closed form, so no iteration is needed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

PHASES = 7


@dataclass(frozen=True)
class Profiles:
    """Plain data for n double-S profiles: signed distance, jerk used and phase durations."""

    distance: np.ndarray  # signed displacement d
    jerk: np.ndarray  # jerk magnitude of the jerk phases
    t_jerk: np.ndarray  # Tj, duration of each of the four jerk phases
    t_acc: np.ndarray  # Ta, duration of the whole acceleration half (2 Tj + constant part)
    t_cruise: np.ndarray  # Tv, duration at peak velocity
    peak_acceleration: np.ndarray  # magnitude reached, <= a_max
    peak_velocity: np.ndarray  # magnitude reached, <= v_max

    def __len__(self) -> int:
        return int(self.distance.shape[0])

    @property
    def duration(self) -> np.ndarray:
        """Total time of each profile."""
        return 2.0 * self.t_acc + self.t_cruise

    @property
    def phase_durations(self) -> np.ndarray:
        """Durations of the 7 phases, shape (n, 7)."""
        tj, const = self.t_jerk, self.t_acc - 2.0 * self.t_jerk
        return np.stack([tj, const, tj, self.t_cruise, tj, const, tj], axis=1)

    @property
    def phase_ends(self) -> np.ndarray:
        """Time at the end of each phase since the profile's start, shape (n, 7)."""
        return np.cumsum(self.phase_durations, axis=1)

    @property
    def reaches_velocity(self) -> np.ndarray:
        """True where the profile cruises at its velocity limit."""
        return self.t_cruise > 0.0

    @property
    def reaches_acceleration(self) -> np.ndarray:
        """True where the profile holds its acceleration limit for a while."""
        return self.t_acc - 2.0 * self.t_jerk > 0.0

    def take(self, index: np.ndarray) -> Profiles:
        """The profiles at the given indices."""
        return type(self)(*(getattr(self, f)[index] for f in self.__dataclass_fields__))

    def half(self, braking: np.ndarray) -> Profiles:
        """The parameters of the half each entry is in (`braking` where in the second): both halves are alike."""
        return self


@dataclass(frozen=True)
class UnevenProfiles(Profiles):
    """Double-S profiles whose braking half has its own jerk and acceleration (`plan_uneven_profiles`).

    The inherited fields describe the accelerating half; both halves share the peak velocity.
    """

    brake_jerk: np.ndarray
    brake_t_jerk: np.ndarray
    brake_t_acc: np.ndarray
    brake_peak_acceleration: np.ndarray

    @property
    def duration(self) -> np.ndarray:
        return self.t_acc + self.t_cruise + self.brake_t_acc

    @property
    def phase_durations(self) -> np.ndarray:
        tj, btj = self.t_jerk, self.brake_t_jerk
        return np.stack([tj, self.t_acc - 2.0 * tj, tj, self.t_cruise, btj, self.brake_t_acc - 2.0 * btj, btj], axis=1)

    @property
    def reaches_acceleration(self) -> np.ndarray:
        """True where either half holds its acceleration limit for a while."""
        return (self.t_acc - 2.0 * self.t_jerk > 0.0) | (self.brake_t_acc - 2.0 * self.brake_t_jerk > 0.0)

    def half(self, braking: np.ndarray) -> Profiles:
        """Per entry, the braking half's jerk, times and acceleration where `braking`, else the accelerating half's."""
        first = (self.jerk, self.t_jerk, self.t_acc, self.peak_acceleration)
        second = (self.brake_jerk, self.brake_t_jerk, self.brake_t_acc, self.brake_peak_acceleration)
        j, tj, ta, acc = (np.where(braking, y, x) for x, y in zip(first, second))
        return Profiles(self.distance, j, tj, ta, self.t_cruise, acc, self.peak_velocity)


def plan_profiles(
    distance: np.ndarray, v_max: np.ndarray, a_max: np.ndarray, j_max: np.ndarray
) -> Profiles:
    """Minimum-time rest-to-rest profiles for each distance under its (v, a, j) limits.

    All arguments broadcast to one shape (n,); limits must be positive and finite.
    """
    d, v, a, j = np.broadcast_arrays(*(np.atleast_1d(np.asarray(x, float)) for x in (distance, v_max, a_max, j_max)))
    if not (np.all(v > 0) and np.all(a > 0) and np.all(j > 0)):
        raise ValueError("profile limits must be positive")
    dist = np.abs(d)

    # If v_max is reached: does the acceleration reach a_max on the way (v j >= a^2)?
    # Written with ratios so that limits far apart (1e-4 against 1e7) cannot overflow.
    tj_a = a / j
    full_acc = v / a >= tj_a
    tj_v = np.where(full_acc, tj_a, np.sqrt(v / j))
    ta_v = np.where(full_acc, tj_v + v / a, 2.0 * tj_v)
    cruise = dist >= v * ta_v

    # No cruise: a_max is reached iff it can be (full_acc) and d >= 2 a^3 / j^2.
    reach_acc = full_acc & (dist >= 2.0 * a * tj_a**2)
    ratio = dist / (2.0 * j)  # underflows to 0 for a subnormal distance (5e-324): then cbrt of each side
    tj_small = np.where((ratio > 0.0) | (dist == 0.0), np.cbrt(ratio), np.cbrt(dist) / np.cbrt(2.0 * j))
    tj_n = np.where(reach_acc, tj_a, tj_small)
    ta_n = np.where(reach_acc, 0.5 * (tj_n + np.sqrt(tj_n**2 + 4.0 * dist / a)), 2.0 * tj_n)

    tj = np.where(cruise, tj_v, tj_n)
    ta = np.where(cruise, ta_v, np.maximum(ta_n, 2.0 * tj_n))
    tv = np.where(cruise, np.maximum(dist / v - ta_v, 0.0), 0.0)
    acc_reached = np.where(cruise, full_acc, reach_acc)
    peak_a = np.where(acc_reached, a, j * tj)
    peak_v = np.where(cruise, v, np.where(reach_acc, a * (ta - tj), j * tj**2))
    return Profiles(d.copy(), j.copy(), tj, ta, tv, peak_a, peak_v)


def _rise(tau: np.ndarray, p: Profiles) -> tuple[np.ndarray, ...]:
    """Distance, velocity, acceleration and jerk magnitudes in the acceleration half, tau in [0, Ta]."""
    j, tj, ta, acc, vel = p.jerk, p.t_jerk, p.t_acc, p.peak_acceleration, p.peak_velocity
    left = ta - tau  # time remaining until the end of the acceleration half
    first = tau < tj
    last = ~first & (left < tj)
    tau2 = tau - tj
    x1, v1 = j * tj**3 / 6.0, 0.5 * j * tj**2
    x_end = 0.5 * vel * ta  # distance covered by the acceleration half (point symmetry)
    x = np.select(
        [first, last],
        [j * tau**3 / 6.0, x_end - vel * left + j * left**3 / 6.0],
        x1 + v1 * tau2 + 0.5 * acc * tau2**2,
    )
    v = np.select([first, last], [0.5 * j * tau**2, vel - 0.5 * j * left**2], v1 + acc * tau2)
    a = np.select([first, last], [j * tau, j * left], acc)
    jerk = np.select([first, last], [j, -j], 0.0)
    return x, v, a, jerk


def evaluate(p: Profiles, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Position, velocity, acceleration and jerk of profile k at time t[k] since its start.

    `p` holds one profile per entry of t (use `Profiles.take` to repeat profiles);
    times outside [0, duration] are clamped, so the motion rests at both ends.
    The deceleration half is the acceleration half mirrored (with its own jerk and
    acceleration in `UnevenProfiles`), which makes the end position exactly d and the
    end velocity exactly zero.
    """
    total = p.duration
    t = np.clip(np.asarray(t, float), 0.0, total)
    ta = p.t_acc
    decel = t > ta + p.t_cruise
    tau = np.where(decel, total - t, np.minimum(t, ta))
    x, v, a, jerk = _rise(tau, p.half(decel))
    cruising = ~decel & (t > ta)
    x_cruise = 0.5 * p.peak_velocity * ta + p.peak_velocity * (t - ta)
    x = np.where(decel, np.abs(p.distance) - x, np.where(cruising, x_cruise, x))
    v = np.where(cruising, p.peak_velocity, v)
    a = np.where(cruising, 0.0, np.where(decel, -a, a))
    jerk = np.where(cruising, 0.0, jerk)
    sign = np.sign(p.distance)
    return sign * x, sign * v, sign * a, sign * jerk


def plan_uneven_profiles(
    distance: np.ndarray, v_max: np.ndarray, speeding: tuple[np.ndarray, np.ndarray], braking: tuple[np.ndarray, np.ndarray],
) -> UnevenProfiles:
    """Minimum-time rest-to-rest profiles accelerating under `speeding` = (a_max, j_max) and braking under `braking`.

    Each half reaches the shared peak velocity w in time T(w) = a/j + w/a if w >= a^2/j (its
    acceleration limit reached), else 2 sqrt(w/j); the distance is D(w) = w (T1 + T2) / 2. It
    cruises at v_max if D(v_max) <= d, else w solves D(w) = d: in closed form when both halves
    or neither reach their limit, by Newton's method (D is convex and rises) when one does.
    """
    arrays = np.broadcast_arrays(*(np.atleast_1d(np.asarray(x, float)) for x in (distance, v_max, *speeding, *braking)))
    d, v, a1, j1, a2, j2 = arrays
    if not all(np.all(x > 0) for x in arrays[1:]):
        raise ValueError("profile limits must be positive")
    dist = np.abs(d)
    cruise = dist >= _reach_distance(v, a1, j1, a2, j2)
    w = np.where(cruise, v, _peak_velocity(dist, a1, j1, a2, j2))
    tj1, ta1 = _half_times(w, a1, j1)
    tj2, ta2 = _half_times(w, a2, j2)
    tv = np.where(cruise, np.maximum(dist / v - 0.5 * (ta1 + ta2), 0.0), 0.0)
    return UnevenProfiles(d.copy(), j1.copy(), tj1, ta1, tv, np.minimum(a1, j1 * tj1), w,
                          j2.copy(), tj2, ta2, np.minimum(a2, j2 * tj2))


def _half_times(w: np.ndarray, a: np.ndarray, j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Jerk-phase and whole duration of a half that reaches velocity w from rest under (a, j)."""
    full = w * j >= a * a
    tj = np.where(full, a / j, np.sqrt(w / j))
    return tj, np.where(full, tj + w / a, 2.0 * tj)


def _reach_distance(w: np.ndarray, a1: np.ndarray, j1: np.ndarray, a2: np.ndarray, j2: np.ndarray) -> np.ndarray:
    """D(w): the distance the two halves cover reaching velocity w and braking from it."""
    return 0.5 * w * (_half_times(w, a1, j1)[1] + _half_times(w, a2, j2)[1])


NEWTON = 60  # iterations at most; from above on a convex rising D they fall to the root without overshoot


def _peak_velocity(d: np.ndarray, a1: np.ndarray, j1: np.ndarray, a2: np.ndarray, j2: np.ndarray) -> np.ndarray:
    """The w with D(w) = d, for profiles that do not cruise."""
    w1, w2 = a1 * a1 / j1, a2 * a2 / j2  # the velocities at which each half reaches its acceleration limit
    low, high = np.minimum(w1, w2), np.maximum(w1, w2)
    neither = (d / (1.0 / np.sqrt(j1) + 1.0 / np.sqrt(j2))) ** (2.0 / 3.0)
    c2, c1 = 0.5 * (1.0 / a1 + 1.0 / a2), 0.5 * (a1 / j1 + a2 / j2)
    both = 2.0 * d / (c1 + np.sqrt(c1 * c1 + 4.0 * c2 * d))
    below, above = d <= _reach_distance(low, a1, j1, a2, j2), d >= _reach_distance(high, a1, j1, a2, j2)
    one = ~below & ~above
    return np.where(below, neither, np.where(above, both, _newton(d, high, a1, j1, a2, j2, one)))


def _newton(d: np.ndarray, w: np.ndarray, a1: np.ndarray, j1: np.ndarray, a2: np.ndarray, j2: np.ndarray,
            active: np.ndarray) -> np.ndarray:
    """Newton's method on D(w) = d from w (above the root), where `active`; D'(w) = D(w) / w + w (T1' + T2') / 2."""
    w = np.where(active, w, 1.0)
    for _ in range(NEWTON):
        slope = sum(np.where(w * j >= a * a, 1.0 / a, 1.0 / np.sqrt(w * j)) for a, j in ((a1, j1), (a2, j2)))
        value = _reach_distance(w, a1, j1, a2, j2)
        step = np.where(active, (value - d) / (value / w + 0.5 * w * slope), 0.0)
        if not np.any(step > 0.0):
            break
        w = w - np.maximum(step, 0.0)
    return w
