"""The initiation classifier I(g) → [0, 1]: Bayesian logistic regression on grasp features.

Why this model, for calibration: a skill records tens to a few hundred outcomes. Logistic regression
minimises log loss (a proper scoring rule), so its probabilities match frequencies where the model
fits; a Gaussian prior and the Laplace posterior make it say "unsure" (towards 0.5) away from the
data instead of extrapolating to 0 or 1 -- a small MLP is overconfident on so few points, and a GP
costs O(n³) and kernel tuning for the same effect. Features are standardised, with squares added so
a "sweet spot" (not too shallow, not too deep) is representable. Fitted by Newton's method (IRLS).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from cip_tamp.schema import require


@dataclass(frozen=True)
class ClassifierConfig:
    prior_precision: float = 1.0  # Gaussian prior on the weights of standardised features
    # A weak but proper prior on the bias (sd 10 in logit): outcomes of one class only (12 of 12 hold
    # trials held) give a finite fit, ~0.85 near them, instead of none at all (0.5 everywhere); weak
    # enough that two-class fits barely move (the shipped skills rank their grasps as before).
    bias_precision: float = 0.01
    iterations: int = 50
    tolerance: float = 1e-8

    def __post_init__(self) -> None:
        require(self.prior_precision > 0, "prior_precision", "expected a positive precision")
        require(self.bias_precision > 0, "bias_precision", "expected a positive precision")
        require(self.iterations >= 1, "iterations", "expected at least 1")


def _sigmoid(z: np.ndarray) -> np.ndarray:
    return 1.0 / (1.0 + np.exp(-np.clip(z, -40.0, 40.0)))


class GraspClassifier:
    """Untrained it answers 0.5 for every grasp; :meth:`fit` on (features, success) rows."""

    def __init__(self, config: ClassifierConfig = ClassifierConfig()) -> None:
        self.config = config
        self.mean: np.ndarray | None = None
        self.scale: np.ndarray | None = None
        self.weights: np.ndarray | None = None
        self.covariance: np.ndarray | None = None

    @property
    def trained(self) -> bool:
        return self.weights is not None

    def _design(self, X: np.ndarray) -> np.ndarray:
        Z = (np.asarray(X, dtype=float) - self.mean) / self.scale
        return np.column_stack([np.ones(len(Z)), Z, Z**2])

    def fit(self, X: np.ndarray, y: np.ndarray) -> GraspClassifier:
        """MAP weights and their Laplace covariance (with no rows: stay at the prior)."""
        X, y = np.asarray(X, dtype=float), np.asarray(y, dtype=float)
        if len(X) == 0:
            return self
        self.mean, self.scale = X.mean(axis=0), X.std(axis=0) + 1e-9
        Phi = self._design(X)
        prior = np.full(Phi.shape[1], self.config.prior_precision)
        prior[0] = self.config.bias_precision
        w = np.zeros(Phi.shape[1])
        for _ in range(self.config.iterations):
            p = _sigmoid(Phi @ w)
            H = Phi.T @ (Phi * (p * (1 - p))[:, None]) + np.diag(prior)
            step = np.linalg.solve(H, Phi.T @ (p - y) + prior * w)
            w -= step
            if np.max(np.abs(step)) < self.config.tolerance:
                break
        p = _sigmoid(Phi @ w)
        H = Phi.T @ (Phi * (p * (1 - p))[:, None]) + np.diag(prior)
        self.weights, self.covariance = w, np.linalg.inv(H)
        return self

    def probabilities(self, grasps: np.ndarray) -> np.ndarray:
        """P(success) per feature row, moderated by the weights' uncertainty (MacKay's probit approximation)."""
        grasps = np.atleast_2d(np.asarray(grasps, dtype=float))
        if not self.trained:
            return np.full(len(grasps), 0.5)
        Phi = self._design(grasps)
        variance = np.einsum("ni,ij,nj->n", Phi, self.covariance, Phi)
        return _sigmoid((Phi @ self.weights) / np.sqrt(1.0 + np.pi * variance / 8.0))

    def to_dict(self) -> dict[str, Any]:
        if not self.trained:
            return {}
        return {name: getattr(self, name).tolist() for name in ("mean", "scale", "weights", "covariance")}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], config: ClassifierConfig = ClassifierConfig()) -> GraspClassifier:
        out = cls(config)
        if data:
            for name in ("mean", "scale", "weights", "covariance"):
                setattr(out, name, np.asarray(data[name], dtype=float))
            n = len(out.mean)
            if out.scale.shape != (n,) or out.weights.shape != (2 * n + 1,) or out.covariance.shape != (2 * n + 1,) * 2:
                raise ValueError(f"classifier arrays do not fit {n} features")
        return out
