"""One call signature for the two questions of a contact model (:mod:`filters.models`).

The contract makes a model's ``blocked_force`` accept exactly the arguments of its
``equivalent_roughness`` (scene, x, r, positions, lateral and the fields of its
``Options``, with the same defaults). :func:`same_call_as` states that once: the model
writes the full signature on ``equivalent_roughness`` and gives ``blocked_force`` the
same call, so that the two cannot drift apart. Internal to the package.
"""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable

__all__ = ["same_call_as"]


def same_call_as[**P, R](
    model_call: Callable[P, R],
) -> Callable[[Callable[..., R]], Callable[P, R]]:
    """Decorator: the decorated function takes the call of ``model_call``.

    The arguments are bound to the signature of ``model_call`` (a wrong or missing
    argument raises TypeError naming the decorated function, as Python does), its
    defaults are filled in, and the decorated body receives them all, by position for
    the positional parameters and by keyword for the others. ``inspect.signature`` and
    ``help`` show the signature of ``model_call``; name and docstring stay the
    decorated function's own.

    Examples
    --------
    >>> def area(width, *, height=2.0):
    ...     return width * height
    >>> @same_call_as(area)
    ... def perimeter(width, **options):
    ...     return 2 * (width + options["height"])
    >>> perimeter(3.0), str(inspect.signature(perimeter))
    (10.0, '(width, *, height=2.0)')
    >>> perimeter(3.0, depth=1.0)
    Traceback (most recent call last):
    ...
    TypeError: perimeter() got an unexpected keyword argument 'depth'
    """
    signature = inspect.signature(model_call)

    def decorate(body: Callable[..., R]) -> Callable[P, R]:
        @functools.wraps(body)
        def call(*args: P.args, **kwargs: P.kwargs) -> R:
            try:
                bound = signature.bind(*args, **kwargs)
            except TypeError as exc:
                raise TypeError(f"{body.__name__}() {exc}") from None
            bound.apply_defaults()
            return body(*bound.args, **bound.kwargs)

        call.__signature__ = signature  # type: ignore[attr-defined]
        return call

    return decorate
