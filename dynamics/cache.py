"""The one per-arm cache: values derived from an arm, keyed by its content.

``@arm_cache()`` caches ``fn(arm, *args)`` under ``(arm.content_hash, key(*args))``
(``key`` defaults to the arguments themselves, which must then be hashable), so
two arms with the same definition share an entry, an edited definition never
meets a stale one, and nothing is keyed by object identity or stored on the
(frozen) arm. Least recently used entries beyond ``maxsize`` are dropped (arms
made per request, with payloads, must not pile up). Thread-safe; the value may
be computed twice by racing threads, never stored inconsistently.
"""

from __future__ import annotations

import functools
import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Any, Concatenate, ParamSpec, TypeVar

from dynamics.model import Arm

P = ParamSpec("P")
R = TypeVar("R")


def arm_cache(maxsize: int = 64, key: Callable[..., Hashable] | None = None
              ) -> Callable[[Callable[Concatenate[Arm, P], R]], Callable[Concatenate[Arm, P], R]]:
    """Decorator: cache ``fn(arm, *args)`` by the arm's content hash and
    ``key(*args)`` (default: ``args``); at most ``maxsize`` entries (LRU)."""

    def decorate(fn: Callable[Concatenate[Arm, P], R]) -> Callable[Concatenate[Arm, P], R]:
        store: OrderedDict[Hashable, Any] = OrderedDict()
        lock = threading.Lock()

        @functools.wraps(fn)
        def cached(arm: Arm, *args: P.args, **kwargs: P.kwargs) -> R:
            k = (arm.content_hash, args if key is None else key(*args), tuple(kwargs.items()))
            with lock:
                if k in store:
                    store.move_to_end(k)
                    return store[k]  # type: ignore[no-any-return]
            value = fn(arm, *args, **kwargs)
            with lock:
                store[k] = value
                while len(store) > maxsize:
                    store.popitem(last=False)
            return value

        def cache_clear() -> None:
            with lock:
                store.clear()

        cached.cache_clear = cache_clear  # type: ignore[attr-defined]
        return cached

    return decorate
