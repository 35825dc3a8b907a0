"""cip-tamp: task and motion planning over learned Composable Interaction Primitives (CIPs).

Importing the package stays cheap (every CLI command starts here), so it imports Gymnasium and the
learning layer only for a program that already uses Gymnasium: then ``gymnasium.make("cip_tamp/...")``
works after ``import cip_tamp``, as it would through a plugin entry point, which Gymnasium >= 1.0 no
longer loads. Without Gymnasium imported first, ``import cip_tamp.learning`` registers the ids, and
``gymnasium.make("cip_tamp.learning:cip_tamp/<task>-<ablation>-v1")`` imports it by itself.
"""

import sys

__version__ = "0.1.0"

if "gymnasium" in sys.modules:
    import cip_tamp.learning  # noqa: F401  (registers the environments)
