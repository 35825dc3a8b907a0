"""cip-tamp: task and motion planning over learned Composable Interaction Primitives (CIPs)."""

__version__ = "0.1.0"
