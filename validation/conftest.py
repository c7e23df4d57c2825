"""Shared fixtures of the accuracy regression tests (``pytest validation/``).

``--reference-dir DIR`` runs them on another copy of the reference data (default
``validation/reference``), e.g. to show that a deleted file fails them.
"""

from pathlib import Path

import pytest

from validation import store


def pytest_addoption(parser):
    parser.addoption(
        "--reference-dir",
        type=Path,
        default=None,
        help="reference data folder the validation tests read (default validation/reference)",
    )


@pytest.fixture(scope="session")
def refdir(request):
    """The stored reference data folder (``--reference-dir``, default
    ``validation/reference``)."""
    return request.config.getoption("--reference-dir") or store.REFERENCE_DIR
