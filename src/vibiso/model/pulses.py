"""Shock excitations: the classical pulses and measured records, as foundation acceleration.

A :class:`Pulse` is one of :data:`PULSE_SHAPES`, given by its peak in g and
its duration; a :class:`Record` is a measured acceleration sampled at
increasing times (read from CSV by :func:`vibiso.io.shock_record.read_record`).
Both give the acceleration in m/s^2 on any time grid
(``excitation.acceleration_at(times_s)``), zero outside the pulse or record, and
``excitation.sample(time_step_s)`` is the same excitation as a :class:`Record`
on a uniform grid, the form the time integration and the shock response
spectrum read.  g is :data:`vibiso.model.units.GRAVITY`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ModelError, did_you_mean
from . import coerce
from .units import GRAVITY

__all__ = ["PULSE_SHAPES", "Pulse", "Record"]

#: The pulse shapes :class:`Pulse` knows.
PULSE_SHAPES = ("half-sine", "haversine", "sawtooth", "trapezoid", "double-half-sine")

#: Which optional parameters apply to which shape.
_OPTIONS = {"rise_s": ("trapezoid",), "fall_s": ("trapezoid", "sawtooth"),
            "second_peak_g": ("double-half-sine",), "second_duration_s": ("double-half-sine",)}


def _half_sine(t: NDArray[np.float64], start: float, length: float) -> NDArray[np.float64]:
    inside = (t >= start) & (t <= start + length)
    return np.where(inside, np.sin(np.pi * np.clip((t - start) / length, 0.0, 1.0)), 0.0)


@dataclass(frozen=True)
class Pulse:
    """A classical shock pulse of foundation acceleration, starting at ``t = 0``.

    Parameters
    ----------
    shape : {"half-sine", "haversine", "sawtooth", "trapezoid", "double-half-sine"}
        ``"half-sine"``: ``A sin(pi t / T)``; ``"haversine"``:
        ``A sin^2(pi t / T)``; ``"sawtooth"``: the terminal-peak sawtooth
        ``A t / T`` that drops to zero at ``T`` (over ``fall_s``, default 0);
        ``"trapezoid"``: a linear rise over ``rise_s``, a dwell at ``A`` and a
        linear fall over ``fall_s``, ``duration_s`` the whole;
        ``"double-half-sine"``: a half-sine ``(peak_g, duration_s)`` followed at
        once by a second ``(second_peak_g, second_duration_s)``, by default of
        the opposite sign and of the peak that brings the foundation's velocity
        back to zero (``-peak_g duration_s / second_duration_s``), as in BV 0430.
    peak_g : float
        The peak acceleration ``A`` in g (signed).
    duration_s : float
        ``T``, s, > 0.
    rise_s, fall_s : float, optional
        Trapezoid (and the sawtooth's fall), s, >= 0; the trapezoid's default
        ``duration_s / 10`` each, and ``rise_s + fall_s <= duration_s``.
    second_peak_g, second_duration_s : float, optional
        The double half-sine's second pulse; ``second_duration_s`` is required.
    """

    shape: str
    peak_g: float
    duration_s: float
    rise_s: float | None = None
    fall_s: float | None = None
    second_peak_g: float | None = None
    second_duration_s: float | None = None

    def __post_init__(self) -> None:
        try:
            self._check()
        except ModelError as err:
            raise err.located(element=f"pulse {self.shape!r}") from None

    def _check(self) -> None:
        if self.shape not in PULSE_SHAPES:
            raise ModelError(f"unknown pulse shape {self.shape!r}"
                             f"{did_you_mean(str(self.shape), PULSE_SHAPES)}; the shapes are "
                             f"{', '.join(PULSE_SHAPES)}", key="shape")
        set_ = object.__setattr__
        set_(self, "peak_g", coerce.as_scalar(self.peak_g, "peak_g"))
        set_(self, "duration_s", coerce.as_scalar(self.duration_s, "duration_s", minimum=0.0,
                                                  strict=True))
        for key, shapes in _OPTIONS.items():
            value = getattr(self, key)
            if value is None:
                continue
            if self.shape not in shapes:
                raise ModelError(f"applies only to a {' or '.join(shapes)} pulse, not to a "
                                 f"{self.shape}", key=key)
            strict = key == "second_duration_s"
            minimum = None if key == "second_peak_g" else 0.0
            set_(self, key, coerce.as_scalar(value, key, minimum=minimum, strict=strict))
        if self.shape == "trapezoid":
            rise = self.duration_s / 10 if self.rise_s is None else self.rise_s
            fall = self.duration_s / 10 if self.fall_s is None else self.fall_s
            if rise + fall > self.duration_s * (1 + 1e-12):
                raise ModelError(f"rise_s + fall_s ({rise:g} + {fall:g} s) must not exceed "
                                 f"duration_s ({self.duration_s:g} s)", key="rise_s")
            set_(self, "rise_s", rise)
            set_(self, "fall_s", fall)
        if self.shape == "sawtooth" and self.fall_s is None:
            set_(self, "fall_s", 0.0)
        if self.shape == "double-half-sine":
            if self.second_duration_s is None:
                raise ModelError("a double half-sine needs second_duration_s (s, > 0), the "
                                 "second half-sine's duration", key="second_duration_s")
            if self.second_peak_g is None:
                set_(self, "second_peak_g",
                     -self.peak_g * self.duration_s / self.second_duration_s)

    @property
    def end_s(self) -> float:
        """When the pulse is over, s."""
        # __post_init__ sets each option its shape uses, so none of these is None.
        if self.shape == "double-half-sine":
            assert self.second_duration_s is not None
            return self.duration_s + self.second_duration_s
        if self.shape == "sawtooth":
            assert self.fall_s is not None
            return self.duration_s + self.fall_s
        return self.duration_s

    @property
    def breakpoints_s(self) -> tuple[float, ...]:
        """The times where the pulse has a corner (a time grid should hold them)."""
        T = self.duration_s
        points: tuple[float, ...]
        if self.shape == "trapezoid":
            assert self.rise_s is not None and self.fall_s is not None
            points = (0.0, self.rise_s, T - self.fall_s, T)
        elif self.shape == "sawtooth":
            assert self.fall_s is not None
            points = (0.0, T, T + self.fall_s)
        elif self.shape == "double-half-sine":
            points = (0.0, T, self.end_s)
        else:
            points = (0.0, T)
        return tuple(sorted(set(points)))

    @property
    def peak(self) -> float:
        """The largest absolute acceleration, m/s^2."""
        second = abs(self.second_peak_g) if self.second_peak_g is not None else 0.0
        return max(abs(self.peak_g), second) * GRAVITY

    def acceleration_at(self, times_s: ArrayLike) -> NDArray[np.float64]:
        """``(ntimes,)`` the foundation's acceleration at ``times_s``, m/s^2 (0 outside)."""
        t = np.asarray(times_s, dtype=float)
        T, A = self.duration_s, self.peak_g * GRAVITY
        if self.shape == "half-sine":
            return A * _half_sine(t, 0.0, T)
        if self.shape == "haversine":
            return A * _half_sine(t, 0.0, T) ** 2
        if self.shape == "sawtooth":
            up = np.where((t >= 0) & (t <= T), t / T, 0.0)
            assert self.fall_s is not None
            if self.fall_s > 0:
                down = (t > T) & (t < T + self.fall_s)
                up = np.where(down, 1 - (t - T) / self.fall_s, up)
            return A * up
        if self.shape == "trapezoid":
            rise, fall = self.rise_s, self.fall_s
            assert rise is not None and fall is not None
            ramp_up = np.clip(t / rise, 0.0, 1.0) if rise > 0 else (t >= 0).astype(float)
            ramp_down = np.clip((T - t) / fall, 0.0, 1.0) if fall > 0 else \
                (t <= T).astype(float)
            return A * np.where((t >= 0) & (t <= T), np.minimum(ramp_up, ramp_down), 0.0)
        assert self.second_peak_g is not None and self.second_duration_s is not None
        second = self.second_peak_g * GRAVITY
        return A * _half_sine(t, 0.0, T) + second * np.where(
            t > T, _half_sine(t, T, self.second_duration_s), 0.0)

    def sample(self, time_step_s: float, *, end_s: float | None = None) -> Record:
        """The pulse sampled every ``time_step_s`` from 0 to ``end_s`` (default its end)."""
        return _sample(self, time_step_s, end_s, f"{self.shape} {self.peak_g:g} g "
                       f"{self.duration_s * 1e3:g} ms")


@dataclass(frozen=True, eq=False)
class Record:
    """A measured (or computed) foundation acceleration, sampled at increasing times.

    Between samples the acceleration is linear; before the first and after
    the last it is zero.

    Parameters
    ----------
    times_s : (nsamples,) array_like
        s, finite and strictly increasing, at least 2 samples.
    acceleration : (nsamples,) array_like
        m/s^2, finite.
    source : str
        Where it came from (a file name), for labels.
    """

    times_s: NDArray[np.float64]
    acceleration: NDArray[np.float64]
    source: str = ""

    if TYPE_CHECKING:
        # What the constructor accepts; __post_init__ stores read-only float arrays.
        def __init__(self, times_s: ArrayLike, acceleration: ArrayLike,
                     source: str = "") -> None: ...

    def __post_init__(self) -> None:
        try:
            self._check()
        except ModelError as err:
            raise err.located(element=f"record {self.source}" if self.source else "record") \
                from None

    def _check(self) -> None:
        times = coerce.as_float_array(self.times_s, "times_s")
        acc = coerce.as_float_array(self.acceleration, "acceleration")
        if times.ndim != 1 or acc.ndim != 1:
            raise ModelError(f"expected 1-D arrays, got shapes {times.shape} and {acc.shape}",
                             key="times_s")
        if times.size == 0:
            raise ModelError("the record is empty; give at least 2 samples", key="times_s")
        if times.size != acc.size:
            raise ModelError(f"{times.size} times but {acc.size} accelerations; give one "
                             "acceleration per time", key="acceleration")
        if times.size < 2:
            raise ModelError("the record has 1 sample; give at least 2", key="times_s")
        steps = np.diff(times)
        if not np.all(steps > 0):
            k = int(np.argmax(~(steps > 0))) + 1
            raise ModelError(f"time must increase: sample {k} ({times[k]:g} s) is not after "
                             f"sample {k - 1} ({times[k - 1]:g} s)", key="times_s")
        times.flags.writeable = False
        acc = acc.copy() if acc is self.acceleration else acc
        acc.flags.writeable = False
        object.__setattr__(self, "times_s", times)
        object.__setattr__(self, "acceleration", acc)

    @property
    def end_s(self) -> float:
        """The last sample's time, s."""
        return float(self.times_s[-1])

    @property
    def breakpoints_s(self) -> tuple[float, ...]:
        """The first and last sample times, s."""
        return (float(self.times_s[0]), self.end_s)

    @property
    def peak(self) -> float:
        """The largest absolute acceleration, m/s^2."""
        return float(np.abs(self.acceleration).max())

    @property
    def time_step_s(self) -> float:
        """The shortest interval between samples, s."""
        return float(np.diff(self.times_s).min())

    def acceleration_at(self, times_s: ArrayLike) -> NDArray[np.float64]:
        """``(ntimes,)`` the acceleration at ``times_s``, m/s^2, linear between samples."""
        t = np.asarray(times_s, dtype=float)
        return np.interp(t, self.times_s, self.acceleration, left=0.0, right=0.0)

    def sample(self, time_step_s: float, *, end_s: float | None = None) -> Record:
        """The record resampled (linearly) every ``time_step_s`` from 0 to ``end_s``."""
        return _sample(self, time_step_s, end_s, self.source)


def _sample(excitation: Pulse | Record, time_step_s: float, end_s: float | None,
            source: str) -> Record:
    step = coerce.as_scalar(time_step_s, "time_step_s", minimum=0.0, strict=True)
    end = excitation.end_s if end_s is None else coerce.as_scalar(end_s, "end_s", minimum=0.0,
                                                                   strict=True)
    n = max(math.ceil(end / step - 1e-9), 1)
    times = np.arange(n + 1) * step
    return Record(times_s=times, acceleration=excitation.acceleration_at(times), source=source)
