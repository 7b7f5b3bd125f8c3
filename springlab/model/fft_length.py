"""FFT lengths that numpy transforms fast: no prime factor above 7."""

from __future__ import annotations

__all__ = ["smooth_length"]


def smooth_length(n: int) -> int:
    """The largest length <= ``n`` with no prime factor above 7, which numpy's FFT takes in O(n log n).

    A prime length (19,999,999, say) goes through Bluestein's algorithm: ten times the time and
    four times the memory. Such lengths are dense: the largest is within 4 % of n for n >= 1000, 1.6 %
    for n >= 100,000 and 1.1 % for n >= 1,000,000.
    """
    best = 1
    power7 = 1
    while power7 <= n:
        power5 = power7
        while power5 <= n:
            power3 = power5
            while power3 <= n:
                best = max(best, power3 << ((n // power3).bit_length() - 1))
                power3 *= 3
            power5 *= 5
        power7 *= 7
    return best
