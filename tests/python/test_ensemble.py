"""The logistic fit of P(fragment | v) (python/dustsph/ensemble.py)."""
import math

import numpy as np

from dustsph import ensemble


def synthetic(v50, width, speeds, per_speed, seed):
    """Outcomes drawn from the logistic with the given v50 and width."""
    rng = np.random.default_rng(seed)
    v = np.repeat(np.asarray(speeds, float), per_speed)
    k = (rng.random(len(v)) < ensemble.probability(v, v50, width)).astype(int)
    return v, k


def test_fit_recovers_a_known_threshold_within_its_interval():
    # 20 draws of 200 runs: the 68 % interval holds the true v50 in about
    # 68 % of them (binomial: at least 9 of 20 is a 1e-3 tail for p = 0.68).
    hits = 0
    for seed in range(20):
        v, k = synthetic(12.3, 1.5, [10, 11, 12, 13, 14, 15], 30, seed)
        f = ensemble.fit(v, k)
        assert f["bracketed"]
        assert f["v50_lo"] < f["v50"] < f["v50_hi"]
        assert abs(f["v50"] - 12.3) < 0.5
        hits += f["v50_lo"] <= 12.3 <= f["v50_hi"]
        assert 0.8 < f["width"] < 2.5
    assert 9 <= hits <= 19


def test_separated_outcomes_give_the_gap():
    # Every run at 12 sticks, every run at 13 and 14 fragments: v50 lies in the gap.
    f = ensemble.fit([12, 12, 12, 13, 13, 13, 14, 14, 14], [0, 0, 0, 1, 1, 1, 1, 1, 1])
    assert 12.0 < f["v50_lo"] < 12.2 and 12.8 < f["v50_hi"] < 13.0
    assert abs(f["v50"] - 12.5) < 0.01
    assert f["width_lo"] == 0.0 and f["width_hi"] < 1.0


def test_unbracketed_outcomes_give_an_open_interval():
    f = ensemble.fit([12, 13, 14], [0, 0, 0])
    assert not f["bracketed"] and f["v50_hi"] == math.inf and f["v50_lo"] > 14
    f = ensemble.fit([12, 13, 14], [1, 1, 1])
    assert f["v50_lo"] == -math.inf and f["v50_hi"] < 12


def test_outcome_classes():
    assert ensemble.outcome(0.80) == "fragment"
    assert ensemble.outcome(0.9) == "between"
    assert ensemble.outcome(0.95) == "stick"
