"""What the pybullet runners of several chapters share (ragdoll, articulated)."""

from __future__ import annotations

import os
import sys


def direct_client():
    """A DIRECT pybullet client of its own (several can live side by side). pybullet's C code
    prints "argv[0]=" on stdout when it connects: stdout is kept for the runners' JSON."""
    import pybullet
    import pybullet_utils.bullet_client as bc

    sys.stdout.flush()
    saved = os.dup(1)
    os.dup2(2, 1)
    try:
        return bc.BulletClient(connection_mode=pybullet.DIRECT)
    finally:
        os.dup2(saved, 1)
        os.close(saved)
