"""The named spectra of track irregularities, their realisations, and the track as inputs.

References: the spectra's closed forms at their asymptotes (a form is checked where it reduces
to one term, not against its own transcription), their published ordering (FRA class 6 the
best, German high above low), the band integral of each spectrum (a different algorithm:
quadrature on a log grid) for a realisation's variance, and Welch's estimate for its spectrum,
with the statistical error of Bendat & Piersol (*Random Data*, 4th ed., 2010, §8.5.4).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from irw_symbolic.runtime.track import spectra
from irw_symbolic.runtime.track.curves import Curve
from irw_symbolic.runtime.track.inputs import TrackInput
from irw_symbolic.runtime.track.irregularities import IrregularityError, spectrum_estimate


def test_the_spectra_reduce_to_their_asymptotes():
    far = 50.0  # rad/m, far above every corner frequency
    german = spectra.german("low")
    a_a, a_v, a_g = spectra.GERMAN_LEVELS["low"]
    wc2 = spectra.GERMAN_OMEGA_C**2
    assert german.alignment(far) == pytest.approx(a_a * wc2 / far**4, rel=1e-3)
    # the cross level's height: (2b)² (A_v/b²) Ω_c²/Ω⁴ = 4 A_v Ω_c²/Ω⁴
    assert german.cross_level(far) == pytest.approx(4 * a_v * wc2 / far**4, rel=1e-3)
    assert german.gauge(far) == pytest.approx(a_g * wc2 / far**4, rel=1e-3)
    fra = spectra.fra(5)
    a_v5, a_a5, _ = spectra.FRA_CLASSES[5]
    k, wc2 = spectra.FRA_K, spectra.FRA_OMEGA_C**2
    assert fra.alignment(far) == pytest.approx(1e-4 * k * a_a5 * wc2 / far**4, rel=1e-3)
    assert fra.cross_level(far) == pytest.approx(1e-4 * 4 * k * a_v5 * wc2 / far**4, rel=1e-3)


def test_better_track_has_smaller_irregularities():
    omega = np.geomspace(2 * math.pi / 150, 2 * math.pi / 1.0, 50)
    for worse, better in zip(range(1, 6), range(2, 7), strict=True):
        assert np.all(spectra.fra(better).alignment(omega) <= spectra.fra(worse).alignment(omega))
    low, high = spectra.german("low"), spectra.german("high")
    assert np.all(low.alignment(omega) < high.alignment(omega))
    assert np.all(low.cross_level(omega) < high.cross_level(omega))


@pytest.mark.parametrize("name", ["fra5", "german-low"])
def test_a_realisation_has_the_named_spectrum_it_was_drawn_from(name):
    spectrum = spectra.spectrum(name)
    band, step, segment = (2.0, 100.0), 0.25, 2048
    track = spectrum.realise(40_000.0, seed=5, step=step, band=band)
    for values, psd in ((track.alignment, spectrum.alignment),
                        (track.cross_level, spectrum.cross_level)):  # fmt: skip
        assert np.var(values) == pytest.approx(spectra.band_variance(psd, band), rel=0.1)
        omega, estimate = spectrum_estimate(values, step, segment=segment)
        inside = (omega > 1.5 * 2 * math.pi / band[1]) & (omega < 0.8 * 2 * math.pi / band[0])
        ratio = estimate[inside] / psd(omega[inside])
        per_bin = 1.0 / math.sqrt(len(values) // segment)
        assert np.all(np.abs(ratio - 1.0) < 4.5 * per_bin), (name, ratio.min(), ratio.max())


def test_a_seed_reproduces_the_track_and_its_channels_are_independent():
    a = spectra.spectrum("german-high").realise(5000.0, seed=3)
    b = spectra.spectrum("german-high").realise(5000.0, seed=3)
    c = spectra.spectrum("german-high").realise(5000.0, seed=4)
    assert np.array_equal(a.alignment, b.alignment) and np.array_equal(a.gauge, b.gauge)
    assert not np.allclose(a.alignment, c.alignment)
    correlation = np.corrcoef(a.alignment, a.cross_level)[0, 1]
    assert abs(correlation) < 0.2


def test_unknown_spectra_are_a_one_line_error():
    with pytest.raises(IrregularityError, match="fra1, fra2"):
        spectra.spectrum("fra7")
    with pytest.raises(IrregularityError, match="1 to 6"):
        spectra.fra(0)


def test_the_track_inputs_follow_the_curve_and_the_irregularity():
    curve = Curve(radius=-400.0, cant=0.12, transition=60.0, length=100.0, lead=20.0)
    v = 15.0
    track = TrackInput(curve=curve)
    t = np.linspace(0.0, 15.0, 3001)
    values = track.values(v, t)
    kappa = values["track_curvature"]
    # κ̇ = v dκ/ds: against the central difference of κ(s(t)) inside the transitions
    numeric = np.gradient(kappa, t)
    inside = np.abs(values["track_curvature_rate"]) > 0
    interior = inside & np.roll(inside, 1) & np.roll(inside, -1)
    assert np.allclose(numeric[interior], values["track_curvature_rate"][interior], rtol=1e-9)
    assert kappa.min() == pytest.approx(-1 / 400.0)  # the curve turns towards −y
    assert values["track_roll"].min() == pytest.approx(-0.12 / 1.5)  # the right rail raised
    irregular = TrackInput(irregularity=spectra.spectrum("fra6").realise(2000.0, seed=1))
    u = irregular.values(v, t)
    s = v * t
    at = irregular.irregularity.at(s)
    assert np.allclose(u["track_alignment"], at["alignment"])
    assert np.allclose(u["track_roll"], at["cross_level"] / 1.5)
