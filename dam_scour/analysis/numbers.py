"""Numbers to the precision their interval supports: the half-width of the interval to
two significant figures, and the value and the ends to the same decimal place
("-4.4 mm (-9.4 to 0.7)", not "-4.363 mm (-9.39 to 0.6638)")."""

import math


def decimals(half_width, default=1) -> int:
    """Decimal places that give `half_width` two significant figures (none below the
    units for a half-width of 10 or more); `default` where there is no finite width."""
    if half_width is None or not math.isfinite(half_width) or half_width <= 0:
        return default
    return max(0, 1 - math.floor(math.log10(half_width)))


def _finite(v):
    return v is not None and math.isfinite(v)


def with_interval(value, low, high, scale=1.0, default=1):
    """'value (low to high)' scaled, to the precision of the interval; 'value' alone
    (to `default` places) where an end is missing; '-' for no value."""
    if not _finite(value):
        return "-"
    if not (_finite(low) and _finite(high)):
        return value_at(value, low, high, scale, default)
    return f"{value_at(value, low, high, scale, default)} ({interval(low, high, scale, default)})"


def value_at(value, low, high, scale=1.0, default=1):
    """The value alone, to the precision of its interval (`default` places without one)."""
    if not _finite(value):
        return "-"
    ok = _finite(low) and _finite(high)
    d = decimals(0.5 * (high - low) * scale, default) if ok else default
    return f"{value * scale:.{d}f}"


def interval(low, high, scale=1.0, default=1):
    """'low to high' to the precision of its own width; '-' where an end is missing."""
    if not (_finite(low) and _finite(high)):
        return "-"
    d = decimals(0.5 * (high - low) * scale, default)
    return f"{low * scale:.{d}f} to {high * scale:.{d}f}"
