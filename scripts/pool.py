#!/usr/bin/env python3
"""Pools the ratios of several sets of `scripts/alternate.py` into one estimate. Each set is given
as RATIO:LOW-HIGH, its totals' ratio and 95 % interval; its standard error on the log scale is read
off the interval, (ln HIGH - ln LOW) / (2 * 1.96). The sets are taken to differ by more than their
own noise (the machine's speed moves from hour to hour), so the estimate is a random-effects mean
of the log ratios (DerSimonian-Laird between-set variance) and its interval the modified
Hartung-Knapp one: a t quantile with k - 1 degrees of freedom, on a variance never below the
random-effects model's own (sets that agree more closely than their widths say do not narrow it).

Usage: scripts/pool.py RATIO:LOW-HIGH... [--times FACTOR]
       scripts/pool.py --help
  scripts/pool.py 1.330:1.284-1.380 1.302:1.263-1.342 1.276:1.221-1.334 --times 39.8
With --times, the estimate and its interval are printed multiplied by FACTOR as well.
"""
import math
import re
import sys

Z_975 = 1.959963984540054


def t_quantile_975(df):
    """The 0.975 quantile of Student's t with `df` degrees of freedom: the point where the
    density's integral from 0 reaches 0.475 (Simpson's rule, bisection)."""
    log_c = math.lgamma((df + 1) / 2) - math.lgamma(df / 2) - 0.5 * math.log(df * math.pi)

    def density(x):
        return math.exp(log_c - (df + 1) / 2 * math.log1p(x * x / df))

    def mass(x, steps=4000):
        h = x / steps
        inner = sum((4 if i % 2 else 2) * density(i * h) for i in range(1, steps))
        return h / 3 * (density(0) + inner + density(x))

    low, high = 0.0, 1.0
    while mass(high) < 0.475:
        high *= 2
    for _ in range(60):
        mid = (low + high) / 2
        (low, high) = (mid, high) if mass(mid) < 0.475 else (low, mid)
    return (low + high) / 2


NUMBER = r"(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
SET = re.compile(rf"({NUMBER}):({NUMBER})-({NUMBER})")


def parse_set(text):
    """RATIO:LOW-HIGH as three finite positive numbers with LOW <= RATIO <= HIGH and LOW < HIGH."""
    match = SET.fullmatch(text)
    if match is None:
        return None
    ratio, low, high = (float(g) for g in match.groups())
    if not (0 < low <= ratio <= high and low < high) or math.isinf(high):
        return None
    return ratio, low, high


def exp_or_inf(x):
    """e**x, or infinity past the largest float."""
    try:
        return math.exp(x)
    except OverflowError:
        return math.inf


def shown(x):
    """A ratio to three decimals, or in scientific form when that would be too long."""
    return f"{x:.3f}" if x < 1e6 else f"{x:.4g}"


def usage(message):
    print(f"pool.py: {message}", file=sys.stderr)
    print(__doc__, file=sys.stderr)
    sys.exit(2)


def main():
    args, factor = sys.argv[1:], None
    if any(a in ("-h", "--help") for a in args):
        print(__doc__)
        sys.exit(0)
    if args.count("--times") > 1:
        usage("--times given twice")
    if "--times" in args:
        i = args.index("--times")
        try:
            factor = float(args[i + 1])
        except (IndexError, ValueError):
            usage("--times needs a number")
        if not (factor > 0 and math.isfinite(factor)):
            usage("--times needs a finite positive number")
        args = args[:i] + args[i + 2 :]
    sets = [parse_set(a) for a in args]
    if len(sets) < 2:
        usage("needs two sets or more")
    for a, s in zip(args, sets):
        if s is None:
            usage(f"{a!r} is not RATIO:LOW-HIGH with 0 < LOW <= RATIO <= HIGH")
    logs = [math.log(r) for r, _, _ in sets]
    variances = [((math.log(h) - math.log(l)) / (2 * Z_975)) ** 2 for _, l, h in sets]
    k = len(sets)
    # Fixed-effect weights, the heterogeneity Q and the between-set variance.
    w = [1 / v for v in variances]
    fixed = sum(wi * x for wi, x in zip(w, logs)) / sum(w)
    q = sum(wi * (x - fixed) ** 2 for wi, x in zip(w, logs))
    tau2 = max(0.0, (q - (k - 1)) / (sum(w) - sum(wi * wi for wi in w) / sum(w)))
    # Random-effects weights, mean and the modified Hartung-Knapp interval: the sets' own
    # scatter about the mean, but never less than the model's variance 1 / sum(w_re).
    w_re = [1 / (v + tau2) for v in variances]
    mean = sum(wi * x for wi, x in zip(w_re, logs)) / sum(w_re)
    scatter = sum(wi * (x - mean) ** 2 for wi, x in zip(w_re, logs)) / (k - 1)
    half = t_quantile_975(k - 1) * math.sqrt(max(1.0, scatter) / sum(w_re))
    for (r, l, h), v in zip(sets, variances):
        print(f"set {r:.3f} ({l:.3f}-{h:.3f}): log standard error {math.sqrt(v):.5f}")
    print(f"heterogeneity Q {q:.2f} on {k - 1} degrees of freedom, between-set variance {tau2:.6f}")
    print(f"scatter about the mean {scatter:.3f} times the model's (taken as 1 if less)")
    estimate, low, high = exp_or_inf(mean), exp_or_inf(mean - half), exp_or_inf(mean + half)
    print(f"pooled ratio {shown(estimate)}, 95 % interval {shown(low)}-{shown(high)} ({k} sets)")
    if factor is not None:
        print(f"times {factor:g}: {estimate * factor:.1f}, 95 % interval {low * factor:.1f}-{high * factor:.1f}")


if __name__ == "__main__":
    main()
