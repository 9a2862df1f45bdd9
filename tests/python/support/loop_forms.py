"""The closed forms of the actuator-mode loop (docs/models.md 3.1) and what the Welch H1
estimator makes of a response, shared by the loop tests and the campaign tests."""

import numpy as np
from scipy import signal

from reference import STUDY, closed_form_paths

TWO_PI = 2 * np.pi
# The study's tfestimate settings: 100 Hz records, segments of 8192 samples (docs/models.md 3.4).
FS, SEGMENT = 100.0, 8192


def closed_loop(f, g, feedforward, damping="viscous", measured_ground=True):
    """T1 = a1/a0 and T2 = a2/a0 of docs/models.md 3.1 with the seismometer H(s) on the
    VIBISIO's acceleration and, in the facility's loop (`measured_ground`), on the ground's:
    f_c = FF H a0 - g H~ H a1; the study's loop reads a0 itself: f_c = FF a0 - g H~ H a1."""
    P1, P2, S1, S2 = closed_form_paths(f, STUDY, damping)
    s = 2j * np.pi * f
    a, b = TWO_PI * 0.01, TWO_PI * 100.0
    H = s / (s + a) * b / (s + b)                                   # [3.38]
    w = TWO_PI * 0.01
    FB = g * s / (s * s + 2 * 0.707 * w * s + w * w)                # [3.41]
    alpha = TWO_PI * 0.209
    FF = -1 / (s + alpha) * (92.3824 + 2500.0 / (s + alpha)) if feedforward else 0 * s   # [3.54]
    FF = FF * H if measured_ground else FF
    T1 = (P1 + S1 * FF) / (1 + S1 * FB * H)
    T2 = P2 + S2 * FF - S2 * FB * H * T1
    return T1, T2


def as_estimated(response, f_bins):
    """What the Welch H1 estimator returns, on average, for a system `response(f)` driven by
    white noise: the response averaged over the spectral window |W(f_k - f)|^2 of the Hann
    segment. At the lightly damped open-loop resonance this averaging alone lowers the peak
    by about 1 dB, so the closed forms are compared as the estimator sees them."""
    window = signal.windows.hann(SEGMENT, sym=True)
    offsets = np.linspace(-8, 8, 641) * FS / SEGMENT          # +-8 bins around each bin
    n = np.arange(SEGMENT)
    kernel = np.abs(np.exp(-2j * np.pi * np.outer(offsets / FS, n)) @ window) ** 2
    kernel /= kernel.sum()
    return np.array([np.sum(response(fk + offsets) * kernel) for fk in f_bins])
