"""Tests for sandbox.face.visemes: phonemes to visemes, and lip-sync keyframe tracks."""

import doctest
import warnings

import numpy as np
import pytest

from sandbox.face import visemes
from sandbox.face import generic_face
from sandbox.face import ACTION_UNITS, blend, canonical_key
from sandbox.face import (
    COMPONENTS, lip_sync_action_units, lip_sync_track, phoneme_to_viseme, PHONEMES,
    viseme_action_units, VISEME_NAMES, VISEMES,
)

ARPABET = ("AA AE AH AO AW AY B CH D DH EH ER EY F G HH IH IY JH K L M N NG OW OY P R S SH "
           "T TH UH UW V W Y Z ZH").split()


def random_phonemes(rng, n=12, gaps=True):
    symbols = rng.choice(ARPABET, size=n)
    durations = rng.uniform(0.05, 0.25, n)
    pauses = rng.uniform(0, 0.5, n) * (rng.random(n) < 0.2) if gaps else np.zeros(n)
    starts = np.cumsum(np.concatenate([[0.1], (durations + pauses)[:-1]]))
    return [(str(s), float(t), float(t + d)) for s, t, d in zip(symbols, starts, durations)]


def smoothstep_oracle(times, names, t):
    """Slow oracle for tension 1: zero tangents at every key make each segment a smoothstep
    blend of its two key poses."""
    k = min(max(int(np.searchsorted(times, t, side="right")) - 1, 0), len(times) - 2)
    x = np.clip((t - times[k]) / (times[k + 1] - times[k]), 0, 1)
    h = x * x * (3 - 2 * x)
    out = np.zeros(len(VISEME_NAMES))
    out[VISEME_NAMES.index(names[k])] += 1 - h
    out[VISEME_NAMES.index(names[k + 1])] += h
    return out


# -- (a) reference values -------------------------------------------------------------
def test_the_viseme_set_is_preston_blairs_ten():
    assert set(VISEME_NAMES) == {"rest", "AI", "E", "O", "U", "WQ", "L", "MBP", "FV", "etc"}
    for viseme in VISEMES.values():
        for key, a in viseme.action_units.items():
            assert canonical_key(key)[0] in ACTION_UNITS and 0 <= a <= 1


def test_every_arpabet_phoneme_has_one_viseme():
    assert sorted(p for p in PHONEMES if p not in ("SIL", "SP", "PAU")) == sorted(ARPABET)
    assert {phoneme_to_viseme(p) for p in ("M", "B", "P")} == {"MBP"}
    assert (phoneme_to_viseme("f"), phoneme_to_viseme("W"), phoneme_to_viseme("UW1")) == ("FV", "WQ", "U")
    assert phoneme_to_viseme("AA") == phoneme_to_viseme("ay") == "AI"
    assert phoneme_to_viseme("pau") == "rest"


def test_closed_lips_for_mbp_and_open_for_ai():
    face = generic_face()
    gap = {}
    for name in ("MBP", "AI", "O", "rest"):
        v = blend(face, dict(VISEMES[name].action_units))
        up, low = face.landmarks["upper_lip_center"], face.landmarks["lower_lip_center"]
        gap[name] = float(np.linalg.norm(v[up] - v[low]))
    assert gap["MBP"] < 0.01 and gap["rest"] == 0.0
    assert gap["AI"] > gap["O"] > 0.1


def test_keys_of_a_short_word():
    clip = lip_sync_track([("HH", 0.0, 0.1), ("EH", 0.1, 0.2), ("L", 0.2, 0.3), ("OW", 0.3, 0.5)])
    np.testing.assert_allclose(clip.times, [0.0, 0.05, 0.15, 0.25, 0.4, 0.5])
    assert clip.visemes == ("rest", "etc", "E", "L", "O", "rest")


# -- the acceptance test: each viseme is hit at its phoneme's time ---------------------------
def test_lip_sync_hits_each_viseme_at_its_phonemes_time():
    rng = np.random.default_rng(20)
    for _ in range(10):
        phonemes = random_phonemes(rng)
        clip = lip_sync_track(phonemes)
        for symbol, start, end in phonemes:
            w = clip.weights(0.5 * (start + end))
            expected = np.zeros(len(VISEME_NAMES))
            expected[VISEME_NAMES.index(phoneme_to_viseme(symbol))] = 1.0
            np.testing.assert_allclose(w, expected, atol=1e-12)


def test_mouth_rests_at_the_ends_and_in_long_pauses_only():
    clip = lip_sync_track([("M", 0.0, 0.1), ("AA", 0.1, 0.3), ("P", 1.0, 1.1), ("AA", 1.15, 1.3)],
                          rest_gap=0.3)
    assert clip.visemes == ("rest", "MBP", "AI", "rest", "rest", "MBP", "AI", "rest")
    np.testing.assert_allclose(clip.times[[3, 4]], [0.3, 1.0])  # the pause, not the 0.05 s gap
    rest = VISEME_NAMES.index("rest")
    assert clip.weights(0.65)[rest] == pytest.approx(1.0)


# -- (b) properties: a convex blend of key poses -------------------------------------
def test_default_weights_stay_in_range_and_sum_to_one():
    rng = np.random.default_rng(21)
    for _ in range(5):
        clip = lip_sync_track(random_phonemes(rng))
        t = np.linspace(clip.times[0] - 0.5, clip.times[-1] + 0.5, 4001)
        w = clip.weights(t)
        assert w.min() >= -1e-12 and w.max() <= 1 + 1e-12
        np.testing.assert_allclose(w.sum(axis=1), 1.0, atol=1e-12)
        a = lip_sync_action_units(clip, t)
        assert set(a) == set(COMPONENTS) and all(v.shape == t.shape for v in a.values())


def test_catmull_rom_overshoots_and_is_clipped_with_a_warning():
    phonemes = [("AA", 0.0, 0.1), ("M", 0.1, 0.2), ("AA", 0.2, 0.3), ("M", 0.3, 0.4)]
    clip = lip_sync_track(phonemes, tension=0.0)
    t = np.linspace(0, 0.4, 401)
    assert clip.weights(t).min() < -1e-3  # Hermite overshoot below zero
    with pytest.warns(UserWarning, match="overshoots"):
        a = lip_sync_action_units(clip, t)
    assert min(v.min() for v in a.values()) >= 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        lip_sync_action_units(lip_sync_track(phonemes), t)  # tension 1: no warning


# -- (c) finite differences: every key is an extreme with zero slope -------------------
def test_default_track_is_smooth_with_flat_keys():
    clip = lip_sync_track(random_phonemes(np.random.default_rng(22), gaps=False))
    h = 1e-8  # one-sided slopes: curvature error f'' h / 2 < 1e-4 on the shortest segment
    for t in clip.times:
        left = (clip.weights(t) - clip.weights(t - h)) / h
        right = (clip.weights(t + h) - clip.weights(t)) / h
        assert np.abs(left).max() < 1e-3 and np.abs(right).max() < 1e-3
    mid = 0.5 * (clip.times[1:] + clip.times[:-1])
    h = 1e-6
    d_fd = (clip.weights(mid + h) - clip.weights(mid - h)) / (2 * h)
    np.testing.assert_allclose(d_fd, clip.track.derivative(mid), atol=1e-4)


# -- (d) slow oracle ------------------------------------------------------------------
def test_weights_match_a_smoothstep_oracle():
    rng = np.random.default_rng(23)
    clip = lip_sync_track(random_phonemes(rng))
    for t in rng.uniform(clip.times[0], clip.times[-1], 200):
        np.testing.assert_allclose(clip.weights(t), smoothstep_oracle(clip.times, clip.visemes, t),
                                   atol=1e-12)


def test_action_units_of_a_clip_are_the_mixed_viseme_maps():
    clip = lip_sync_track([("M", 0.0, 0.2), ("AA", 0.2, 0.4), ("UW", 0.4, 0.6)])
    t = 0.45  # between AI (0.3) and U (0.5)
    w = clip.weights(t)
    a = lip_sync_action_units(clip, t)
    expected = {}
    for name, weight in zip(VISEME_NAMES, w):
        for key, value in VISEMES[name].action_units.items():
            for comp in ([key] if ACTION_UNITS[canonical_key(key)[0]].sided is False
                         else [f"{key}L", f"{key}R"]):
                expected[comp] = expected.get(comp, 0.0) + weight * value
    for comp in COMPONENTS:
        assert float(a[comp]) == pytest.approx(expected.get(comp, 0.0), abs=1e-12)
    np.testing.assert_allclose(viseme_action_units(np.eye(len(VISEME_NAMES)))[VISEME_NAMES.index("rest")], 0)


# -- bad input -------------------------------------------------------------------------
@pytest.mark.parametrize("phonemes, message", [
    ([("AA", 0.0, 0.2), ("B", 0.1, 0.3)], r"overlaps `phonemes\[0\]`"),
    ([("AA", 0.5, 0.7), ("B", 0.1, 0.3)], "not in time order"),
    ([("AA", 0.3, 0.3)], "must end after it starts"),
    ([("AA", 0.3, 0.2)], "must end after it starts"),
    ([("QQ", 0.0, 0.1)], "unknown phoneme 'QQ'"),
    ([("AA", 0.0, float("nan"))], "finite"),
    ([("AA", 0.0)], r"must be \(phoneme, start, end\)"),
    ([], "at least one"),
    ("AA", "sequence of"),
])
def test_bad_phoneme_tracks_are_refused(phonemes, message):
    with pytest.raises(ValueError, match=message):
        lip_sync_track(phonemes)


def test_resource_guard_and_other_parameters(monkeypatch):
    monkeypatch.setattr(visemes, "MAX_PHONEMES", 3)
    with pytest.raises(ValueError, match="MAX_PHONEMES = 3"):
        lip_sync_track([("AA", k, k + 0.5) for k in range(4)])
    monkeypatch.undo()
    with pytest.raises(ValueError, match="rest_gap"):
        lip_sync_track([("AA", 0, 1)], rest_gap=-1)
    with pytest.raises(ValueError, match="tension"):
        lip_sync_track([("AA", 0, 1)], tension=2)
    with pytest.raises(ValueError, match="must be a LipSync"):
        lip_sync_action_units("clip", 0.0)


def test_docstring_examples_run():
    result = doctest.testmod(visemes)
    assert result.failed == 0 and result.attempted >= 4
