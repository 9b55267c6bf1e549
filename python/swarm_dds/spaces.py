"""Observation and action spaces.

``gymnasium.spaces`` objects when gymnasium can be imported; otherwise these
stand-ins, which have the attributes and methods trainers use (``shape``,
``dtype``, ``low``, ``high``, ``n``, ``start``, ``sample``, ``contains``,
``seed``) and behave as gymnasium 0.29's do for them.
"""
from __future__ import annotations

import numpy as np

try:  # pragma: no cover - gymnasium is not packaged in Debian 12
    import gymnasium.spaces as _gym_spaces
except ImportError:
    _gym_spaces = None

HAVE_GYMNASIUM = _gym_spaces is not None


class Space:
    """What Box and Discrete share: a shape, a dtype and a random stream."""

    def __init__(self, shape, dtype, seed=None):
        self._shape = None if shape is None else tuple(int(s) for s in shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self._np_random = None
        if seed is not None:
            self.seed(seed)

    @property
    def shape(self):
        return self._shape

    @property
    def np_random(self) -> np.random.Generator:
        if self._np_random is None:
            self.seed()
        return self._np_random

    def seed(self, seed=None):
        """Seeds the space's own stream (for sample()); returns the seed list."""
        seq = np.random.SeedSequence(seed)
        self._np_random = np.random.Generator(np.random.PCG64(seq))
        return [seq.entropy]

    def __contains__(self, x) -> bool:
        return self.contains(x)


class Box(Space):
    """A box in R^n: every element between low and high."""

    def __init__(self, low, high, shape, dtype=np.float32, seed=None):
        super().__init__(shape, dtype, seed)
        self.low = np.full(self.shape, low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype)

    def sample(self, mask=None) -> np.ndarray:
        if mask is not None:
            raise ValueError("Box.sample takes no mask")
        return self.np_random.uniform(self.low, self.high, size=self.shape).astype(self.dtype)

    def contains(self, x) -> bool:
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(
            np.can_cast(x.dtype, self.dtype)
            and x.shape == self.shape
            and np.all(x >= self.low)
            and np.all(x <= self.high)
        )

    def __repr__(self) -> str:
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    def __eq__(self, other) -> bool:
        return (
            isinstance(other, Box)
            and self.shape == other.shape
            and self.dtype == other.dtype
            and np.array_equal(self.low, other.low)
            and np.array_equal(self.high, other.high)
        )


class Discrete(Space):
    """The integers start .. start + n - 1."""

    def __init__(self, n: int, seed=None, start: int = 0):
        super().__init__((), np.int64, seed)
        self.n = np.int64(n)
        self.start = np.int64(start)

    def sample(self, mask=None) -> np.int64:
        if mask is not None:
            mask = np.asarray(mask, dtype=np.int8)
            if mask.shape != (self.n,):
                raise ValueError(f"mask has shape {mask.shape}; expected ({self.n},)")
            allowed = np.flatnonzero(mask)
            if allowed.size == 0:
                return self.start
            return self.start + np.int64(self.np_random.choice(allowed))
        return self.start + np.int64(self.np_random.integers(self.n))

    def contains(self, x) -> bool:
        if isinstance(x, (int, np.integer)) and not isinstance(x, bool):
            value = int(x)
        elif isinstance(x, np.ndarray) and x.shape == () and np.issubdtype(x.dtype, np.integer):
            value = int(x)
        else:
            return False
        return bool(self.start <= value < self.start + self.n)

    def __repr__(self) -> str:
        return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"

    def __eq__(self, other) -> bool:
        return isinstance(other, Discrete) and self.n == other.n and self.start == other.start


def box(low, high, shape, dtype=np.float32):
    """gymnasium.spaces.Box when gymnasium is there, else the stand-in."""
    if _gym_spaces is not None:  # pragma: no cover
        return _gym_spaces.Box(low=low, high=high, shape=tuple(shape), dtype=dtype)
    return Box(low, high, shape, dtype)


def discrete(n: int):
    """gymnasium.spaces.Discrete when gymnasium is there, else the stand-in."""
    if _gym_spaces is not None:  # pragma: no cover
        return _gym_spaces.Discrete(n)
    return Discrete(n)
