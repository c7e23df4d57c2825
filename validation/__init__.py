"""Validation: reference data, accuracy regression tests (``pytest validation/``),
comparison scripts and benchmarks."""

import fem as _fem  # noqa: F401  (registers the finite-element model in filters.models)
