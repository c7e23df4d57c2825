"""The cores this process may run on (threaded sweeps and the demo's realisations)."""

from __future__ import annotations

import os


def available_cores() -> int:
    """Cores available to this process: its CPU affinity where the system has one
    (Linux), else the machine's count, at least 1."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # no affinity on this system
        return os.cpu_count() or 1
