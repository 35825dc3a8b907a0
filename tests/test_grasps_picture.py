"""`cip-tamp grasps`: the picture shows the classifier fitted on the hold trials, with a legend per mark.

Before: 12 of 12 held trials left the classifier unfitted (one class only), so every grasp was drawn at
P = 0.5, and the picture had a colour bar but no legend for its marks.
"""

from __future__ import annotations

import argparse

import numpy as np
import pytest

from cip_tamp.cip import grasp_trial
from cip_tamp.cip.classifier import GraspClassifier
from cip_tamp.cli import grasps as grasps_cli
from cip_tamp.perception import plot


def test_outcomes_of_one_class_still_move_the_classifier_off_the_prior():
    rng = np.random.default_rng(0)
    X = rng.normal(size=(12, 5))
    held, failed = GraspClassifier().fit(X, np.ones(12)), GraspClassifier().fit(X, np.zeros(12))
    assert held.probabilities(X).min() > 0.7 and failed.probabilities(X).max() < 0.3
    far = held.probabilities(X + 3.0)  # away from the data: less sure
    assert 0.5 < far.max() < held.probabilities(X).min()
    assert GraspClassifier().fit(X[:0], np.ones(0)).probabilities(X[:2]).tolist() == [0.5, 0.5]


@pytest.mark.slow
def test_grasps_picture_colours_by_the_fitted_classifier_and_has_a_legend(tmp_path, monkeypatch):
    seen = {}

    def spy(module, name):
        real = getattr(module, name)

        def wrapper(*args, **kwargs):
            seen[name] = out = real(*args, **kwargs)
            return out
        monkeypatch.setattr(module, name, wrapper)

    spy(grasp_trial, "learn_from_trials")
    spy(plot, "plot_grasps")
    out = tmp_path / "grasps.png"
    args = argparse.Namespace(domain="drawer", part=None, seed=0, out=out, skill=None, trials=6)
    assert grasps_cli.run(args) == 0 and out.stat().st_size > 0
    iset, trials = seen["learn_from_trials"]
    drawn = seen["plot_grasps"]
    assert all(t.held for t in trials)  # the reproduced case: every trial held
    assert np.allclose(drawn.probabilities, iset.grasp_probabilities())
    assert drawn.probabilities.min() > 0.5 and drawn.probabilities[:len(trials)].min() > 0.7
    assert drawn.colorbar == "P(hold)"
    assert drawn.legend == ["handle cloud (perceived)", "scene points nearby", "reachable grasp (colour: P(hold))",
                            "perceived, unreachable grasp", "tried: held"]
