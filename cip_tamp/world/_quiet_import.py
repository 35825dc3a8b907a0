"""Import pybullet without its build-time banner on stderr.

Why: every CLI error is one line on stderr; pybullet's C extension writes "pybullet build time: ..."
to file descriptor 2 when first imported, which would make it two. Imported first by this package.
"""

from __future__ import annotations

import os
import sys


def _import_quietly() -> None:
    if "pybullet" in sys.modules:
        return
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 2)
            import pybullet  # noqa: F401
    finally:
        os.dup2(saved, 2)
        os.close(saved)


_import_quietly()
