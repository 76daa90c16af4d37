"""The shock response spectrum (SRS) of a base acceleration pulse or record.

The SRS is the peak response of a family of single-DOF base-excited
oscillators, one per natural frequency ``fn``, all of quality factor ``Q``
(damping ratio ``zeta = 1 / (2 Q)``), to the same base acceleration ``u(t)``.
With ``z`` the oscillator's displacement relative to its base::

    z'' + 2 zeta wn z' + wn^2 z = -u(t)        absolute acceleration a = u + z''

Three spectra are given, each the *maximax* (the largest absolute value over
the record and the residual response after it):

* ``acceleration``: ``max |a(t)|``, m/s^2;
* ``relative_displacement``: ``max |z(t)|``, m;
* ``pseudo_velocity``: ``wn max |z(t)|``, m/s, derived from the relative
  displacement (it is not the peak relative velocity).

Each oscillator is a ramp-invariant digital filter (Smallwood, 1981; ISO
18431-4): its samples are the exact response to the base acceleration
interpolated linearly between its samples.  The absolute-acceleration filter
is Smallwood's; the relative-displacement filter is the ramp-invariant
(first-order-hold) transform of ``-1 / (s^2 + 2 zeta wn s + wn^2)``, built
from a matrix exponential so that it keeps its digits at low ``fn / fs``
(:func:`ramp_invariant_filters`).  Each runs through
:func:`scipy.signal.lfilter`, one call per frequency and quantity (a C loop
over the samples), so that a grid of hundreds of frequencies and a record of
10^6 samples take seconds.

The record is taken as rising linearly from zero over the sample interval
before its first sample (the oscillators at rest there), and as ending in zero
one interval after its last.  The residual (free) response is included by
appending zeros to the record: one period ``1 / fn`` of the oscillator's natural
frequency (a damped free vibration reaches its largest value within half a
period), unless
``residual_s`` says otherwise.

The peaks are those of the samples, so they can be low by up to
``1 - cos(pi fn / fs)``: 5 % at 10 samples per period of ``fn``, 0.2 % at 50.
A record with fewer than :data:`SAMPLES_PER_PERIOD` samples per period of the
highest frequency of the grid gets a :class:`~vibiso.errors.CoarseRecordWarning`.

The default grid is 1/12-octave, base 2 (``1000 * 2**(k/12)`` Hz, the
practice of MIL-STD-810 and of ISO 18431-4), from the highest such frequency
at or below ``fs / 10`` down over ten octaves (121 frequencies); for a
:class:`~vibiso.model.pulses.Pulse`, from the highest at or below
``10 / T`` (``T`` its shortest part: a half-sine's duration, a trapezoid's
rise), the pulse then sampled 50 times per period of that frequency.
"""

from __future__ import annotations

import math
import numbers
import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.signal
from numpy.typing import ArrayLike, NDArray

from ...errors import AnalysisError, CoarseRecordWarning, ModelError
from ...model import coerce
from ...model.pulses import Pulse, Record
from ...model.units import GRAVITY, angular

__all__ = ["ShockSpectrum", "shock_response_spectrum", "ramp_invariant_filters",
           "default_srs_frequencies", "SAMPLES_PER_PERIOD", "OCTAVES", "BANDS_PER_OCTAVE",
           "PULSE_STEPS", "PULSE_FN_T"]

#: Fewer samples than this per period of the highest SRS frequency: a warning
#: (the sampled peak can then be low by more than 5 %).
SAMPLES_PER_PERIOD = 10
#: A pulse is sampled with this many steps over its shortest part, and per period of
#: the highest frequency (the sampled peaks are then low by at most 0.2 %).
PULSE_STEPS = 50
#: A pulse's default grid reaches fn T = PULSE_FN_T for its shortest part T.
PULSE_FN_T = 10.0
#: The default grid spans this many octaves ...
OCTAVES = 10
#: ... in bands of 1/12 octave.
BANDS_PER_OCTAVE = 12


@dataclass(frozen=True, eq=False)
class ShockSpectrum:
    """The maximax shock response spectrum of one base acceleration record.

    Attributes
    ----------
    frequencies_hz : (nfreq,) ndarray
        The oscillators' natural frequencies.
    acceleration : (nfreq,) ndarray
        Maximax absolute acceleration, m/s^2.
    relative_displacement : (nfreq,) ndarray
        Maximax displacement relative to the base, m.
    q : float
        The oscillators' quality factor, ``1 / (2 zeta)``.
    sample_rate_hz : float
        The record's sample rate.
    residual_s : (nfreq,) ndarray
        The duration of the zeros appended for each frequency's residual response.
    source : str
        The record's source, or the pulse's description.
    method : str
        ``"ramp-invariant filter"`` (Smallwood, 1981).
    """

    frequencies_hz: NDArray[np.float64]
    acceleration: NDArray[np.float64]
    relative_displacement: NDArray[np.float64]
    q: float
    sample_rate_hz: float
    residual_s: NDArray[np.float64]
    source: str = ""
    method: str = "ramp-invariant filter"

    @property
    def pseudo_velocity(self) -> NDArray[np.float64]:
        """``(nfreq,)`` pseudo-velocity ``wn * relative_displacement``, m/s."""
        return angular(self.frequencies_hz) * self.relative_displacement

    @property
    def acceleration_g(self) -> NDArray[np.float64]:
        """``(nfreq,)`` :attr:`acceleration` in units of :data:`~vibiso.model.units.GRAVITY`."""
        return self.acceleration / GRAVITY


def ramp_invariant_filters(frequencies_hz: ArrayLike, q: float, dt: float
                           ) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                      NDArray[np.float64]]:
    """The ramp-invariant digital filters of the base-excited oscillator.

    Both filters give, at the samples, the exact response to a base acceleration
    that is linear between its samples.  With ``E = exp(-zeta wn dt)``,
    ``K = wd dt``, ``C = E cos K`` and ``S = E sin K``:

    * absolute acceleration per base acceleration (Smallwood, 1981):
      ``b = [1 - S/K, 2 (S/K - C), E^2 - S/K]``, ``a = [1, -2 C, E^2]``;
    * relative displacement per base acceleration: the triangle-hold
      (first-order-hold) transform of the state-space model
      ``x = [z, z']``, ``x' = [[0, 1], [-wn^2, -2 zeta wn]] x + [0, -1] u``, from
      one matrix exponential of the augmented ``(4, 4)`` matrix per frequency.
      Its closed form in ``E``, ``C`` and ``S`` (the same derivation as
      Smallwood's) loses all its digits to cancellation once ``wn dt`` is below
      about 1e-5; the matrix exponential keeps them.

    Parameters
    ----------
    frequencies_hz : (nfreq,) array_like
        > 0 Hz.
    q : float
        > 0.5 (an underdamped oscillator), or ``inf``.
    dt : float
        Sample interval, s.

    Returns
    -------
    acceleration : (nfreq, 3) ndarray
        Numerator of absolute acceleration per base acceleration.
    displacement : (nfreq, 3) ndarray
        Numerator of relative displacement per base acceleration (s^2).
    denominator : (nfreq, 3) ndarray
        ``[1, -2 C, E^2]``, shared.
    """
    wn = angular(frequencies_hz)
    zeta = 1.0 / (2.0 * q)
    wd = wn * math.sqrt(1.0 - zeta**2)
    e = np.exp(-zeta * wn * dt)
    c, s = e * np.cos(wd * dt), e * np.sin(wd * dt)
    denominator = np.stack([np.ones_like(wn), -2 * c, e**2], axis=1)
    ratio = s / (wd * dt)
    acceleration = np.stack([1 - ratio, 2 * (ratio - c), e**2 - ratio], axis=1)
    # the first-order hold, as scipy.signal.cont2discrete(method="foh") builds it
    block = np.zeros((len(wn), 4, 4))
    block[:, 0, 1] = dt
    block[:, 1, 0] = -wn**2 * dt
    block[:, 1, 1] = -2 * zeta * wn * dt
    block[:, 1, 2] = -dt
    block[:, 2, 3] = 1.0
    exp = scipy.linalg.expm(block)
    phi, g1, g2 = exp[:, :2, :2], exp[:, :2, 2], exp[:, :2, 3]
    bd = g1 - g2 + np.einsum("kij,kj->ki", phi, g2)
    dd = g2[:, 0]  # the feed-through of z
    # z(z) / u(z) = [1, 0] adj(zI - phi) bd / det(zI - phi) + dd, det = denominator
    displacement = np.stack([dd,
                             bd[:, 0] + dd * denominator[:, 1],
                             -phi[:, 1, 1] * bd[:, 0] + phi[:, 0, 1] * bd[:, 1]
                             + dd * denominator[:, 2]], axis=1)
    return acceleration, displacement, denominator


def default_srs_frequencies(sample_rate_hz: float) -> NDArray[np.float64]:
    """The default SRS grid of a record sampled at ``sample_rate_hz``.

    1/12-octave base-2 frequencies ``1000 * 2**(k/12)`` Hz: the highest at or
    below ``sample_rate_hz / 10``, then :data:`OCTAVES` octaves down from it.
    """
    top = math.floor(BANDS_PER_OCTAVE * math.log2(sample_rate_hz / SAMPLES_PER_PERIOD / 1000)
                     + 1e-9)
    k = np.arange(top - OCTAVES * BANDS_PER_OCTAVE, top + 1)
    return 1000.0 * 2.0 ** (k / BANDS_PER_OCTAVE)


def _uniform(times: NDArray[np.float64]) -> float:
    """The time step of a uniformly sampled record, or an AnalysisError."""
    steps = np.diff(times)
    dt = (times[-1] - times[0]) / (len(times) - 1)
    if np.abs(steps - dt).max() > 1e-6 * dt:
        raise AnalysisError(f"record: the SRS needs uniform sampling; the time steps range "
                            f"from {steps.min():g} to {steps.max():g} s (resample it with "
                            "record.sample(time_step_s))")
    return float(dt)


def _shortest(pulse: Pulse) -> float:
    """The pulse's shortest part (rise, dwell, fall or half-sine), s."""
    steps = np.diff(pulse.breakpoints_s)
    return float(steps.min()) if len(steps) else pulse.end_s


def _sampled(excitation: object, frequencies_hz: NDArray[np.float64] | None,
             time_step_s: float | None) -> Record:
    """The excitation as a uniformly sampled :class:`Record`."""
    if isinstance(excitation, Record):
        if time_step_s is not None:
            raise AnalysisError("time_step_s goes with a Pulse; a Record keeps its own "
                                "sampling (resample it with record.sample(time_step_s))")
        return excitation
    if not isinstance(excitation, Pulse):
        raise AnalysisError(f"excitation: expected a Record or a Pulse, got "
                            f"{type(excitation).__name__}")
    if time_step_s is None:
        time_step_s = _shortest(excitation) / PULSE_STEPS
        if frequencies_hz is not None:
            time_step_s = min(time_step_s, 1.0 / (PULSE_STEPS * float(frequencies_hz.max())))
    return excitation.sample(time_step_s)


def shock_response_spectrum(excitation: Record | Pulse,
                            frequencies_hz: ArrayLike | None = None, *, q: float = 10.0,
                            residual_s: float | None = None,
                            time_step_s: float | None = None) -> ShockSpectrum:
    """The maximax shock response spectrum of a base acceleration record or pulse.

    Parameters
    ----------
    excitation : Record or Pulse
        A record must be uniformly sampled (``Record.sample`` resamples one); a
        pulse is sampled every ``time_step_s``.
    frequencies_hz : (nfreq,) array_like, optional
        The natural frequencies, > 0 Hz; default :func:`default_srs_frequencies`.
    q : float
        Quality factor of the oscillators, > 0.5; default 10 (5 % damping); ``inf``
        for undamped oscillators.
    residual_s : float, optional
        Duration of the zeros appended for the residual response, >= 0 s; default
        one period of each frequency.
    time_step_s : float, optional
        A pulse's sample interval; default its shortest part (rise, dwell, fall or
        half-sine) in :data:`PULSE_STEPS` steps, and at most ``1 / (PULSE_STEPS
        fmax)``.

    Returns
    -------
    ShockSpectrum

    Warns
    -----
    CoarseRecordWarning
        Fewer than :data:`SAMPLES_PER_PERIOD` samples per period of the highest frequency.
    """
    freq = None
    if frequencies_hz is not None:
        try:
            freq = coerce.as_float_array(frequencies_hz, "frequencies_hz")
        except ModelError as err:
            raise AnalysisError(str(err)) from None
        if freq.ndim != 1 or not freq.size or not np.all(freq > 0):
            raise AnalysisError(f"frequencies_hz must be a non-empty 1-D array of frequencies "
                                f"> 0 Hz, got {frequencies_hz!r}")
    if freq is None and isinstance(excitation, Pulse):
        # fn T up to PULSE_FN_T for the pulse's shortest part T, ten octaves down
        freq = default_srs_frequencies(SAMPLES_PER_PERIOD * PULSE_FN_T / _shortest(excitation))
    record = _sampled(excitation, freq, time_step_s)
    acceleration = record.acceleration
    dt = _uniform(record.times_s)
    rate = 1.0 / dt
    if isinstance(q, bool) or not isinstance(q, numbers.Real) or not 0.5 < q <= math.inf:
        raise AnalysisError(f"q must be a number > 0.5 (an underdamped oscillator; inf for "
                            f"none), got {q!r}")
    if freq is None:
        freq = default_srs_frequencies(rate)
    if residual_s is not None and not (isinstance(residual_s, numbers.Real)
                                       and 0 <= residual_s < math.inf):
        raise AnalysisError(f"residual_s must be a duration >= 0 s, got {residual_s!r}")
    top = float(freq.max())
    if rate < SAMPLES_PER_PERIOD * top * (1 - 1e-9):  # 10 per period exactly is enough
        warnings.warn(f"record: sampled at {rate:g} Hz, {rate / top:.3g} samples per period "
                      f"of the highest SRS frequency {top:g} Hz (fewer than "
                      f"{SAMPLES_PER_PERIOD}): the spectrum there can be low by "
                      f"{100 * (1 - math.cos(math.pi * min(top / rate, 0.5))):.0f} % or more; "
                      f"sample at {SAMPLES_PER_PERIOD * top:g} Hz or more, or stop the grid at "
                      f"{rate / SAMPLES_PER_PERIOD:g} Hz", CoarseRecordWarning, stacklevel=2)
    pads = (np.ceil(rate / freq).astype(np.int64) if residual_s is None
            else np.full(len(freq), math.ceil(residual_s * rate), dtype=np.int64))
    padded = np.zeros(len(acceleration) + int(pads.max()))
    padded[:len(acceleration)] = acceleration
    b_acc, b_disp, a = ramp_invariant_filters(freq, q, dt)
    peak_acc, peak_disp = np.empty(len(freq)), np.empty(len(freq))
    for k in range(len(freq)):
        x = padded[:len(acceleration) + pads[k]]
        peak_acc[k] = np.abs(scipy.signal.lfilter(b_acc[k], a[k], x)).max()
        peak_disp[k] = np.abs(scipy.signal.lfilter(b_disp[k], a[k], x)).max()
    return ShockSpectrum(frequencies_hz=freq, acceleration=peak_acc,
                         relative_displacement=peak_disp, q=float(q), sample_rate_hz=rate,
                         residual_s=pads / rate, source=_label(excitation))


def _label(excitation: Record | Pulse) -> str:
    if isinstance(excitation, Pulse):
        return f"{excitation.shape} {excitation.peak_g:g} g {excitation.duration_s * 1e3:g} ms"
    return excitation.source
