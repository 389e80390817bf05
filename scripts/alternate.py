#!/usr/bin/env python3
"""Times builds of `cll` on one command, the builds alternating round by round (every other round
in reverse order), so that a machine whose speed drifts slows them alike. Prints each build's
user + system seconds per round and their minimum / first quartile / median, and for each build
after the first the first's time over its own: the totals' ratio, with a 95 % bootstrap interval
over the paired rounds (`scripts/pool.py` pools several such sets).

Usage: scripts/alternate.py ROUNDS BUILD... -- ARGS...
  scripts/alternate.py 40 ./old/cll target/release/cll -- batch QL_4UAV_LL.json --runs 4 \\
      --jobs 1 --episodes 300 --profile compat-2014 --out {out}
Each `{out}` in ARGS becomes a new path in a temporary directory, removed after the round. An
even ROUNDS gives every build each place equally often.
"""
import os
import random
import subprocess
import sys
import tempfile

RESAMPLES = 20_000


def cpu_seconds(build, args, scratch, run):
    """User + system seconds of one run of `build args`."""
    out = os.path.join(scratch, f"round-{run}")
    argv = [build] + [a.replace("{out}", out) for a in args]
    try:
        child = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    except OSError as e:
        sys.exit(f"alternate.py: cannot run {build}: {e.strerror}")
    try:
        _, status, usage = os.wait4(child.pid, 0)
    except KeyboardInterrupt:
        # Interrupted alone (not by a terminal's Ctrl-C, which reaches the build too): the
        # build stops as well, before its temporary directory goes.
        child.kill()
        child.wait()
        raise
    # Reaped here, for its resource usage: the Popen object must not wait for it again.
    child.returncode = os.waitstatus_to_exitcode(status)
    if child.returncode != 0:
        sys.exit(f"alternate.py: {' '.join(argv)} failed (status {child.returncode})")
    if os.path.exists(out):
        os.remove(out)
    return usage.ru_utime + usage.ru_stime


def spread(times):
    """Minimum / first quartile / median, as the rounds' own values."""
    s = sorted(times)
    n = len(s)
    return s[0], s[(n + 3) // 4 - 1], s[(n + 1) // 2 - 1]


def ratio_interval(base, other):
    """sum(base) / sum(other), and its 95 % interval over resampled paired rounds."""
    rng = random.Random(1)
    n = len(base)
    ratios = []
    for _ in range(RESAMPLES):
        picks = [rng.randrange(n) for _ in range(n)]
        ratios.append(sum(base[i] for i in picks) / sum(other[i] for i in picks))
    ratios.sort()
    return sum(base) / sum(other), ratios[RESAMPLES // 40], ratios[RESAMPLES - RESAMPLES // 40]


def main():
    if "--" not in sys.argv or len(sys.argv) < 4:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    split = sys.argv.index("--")
    head, args = sys.argv[1:split], sys.argv[split + 1 :]
    try:
        rounds, builds = int(head[0]), head[1:]
    except (IndexError, ValueError):
        rounds, builds = 0, []
    if rounds < 2 or not builds or not args:
        print("alternate.py: needs ROUNDS (2 or more), at least one BUILD and ARGS", file=sys.stderr)
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    # By position, so that a build may be given twice (a build against itself shows the noise).
    times = [[] for _ in builds]
    with tempfile.TemporaryDirectory() as scratch:
        for r in range(rounds):
            # Every other round in reverse order, so that coming first or last favours no build.
            order = range(len(builds)) if r % 2 == 0 else reversed(range(len(builds)))
            for i in order:
                times[i].append(cpu_seconds(builds[i], args, scratch, r * len(builds) + i))
    for b, t in zip(builds, times):
        print(f"{b}: {' '.join(f'{x:.2f}' for x in t)}")
        print(f"{b}: min / q1 / median {' / '.join(f'{x:.2f}' for x in spread(t))} (n={rounds})")
    if len(builds) > 1 and min(min(t) for t in times) <= 0:
        sys.exit("alternate.py: a round took no measurable time; give the command more work")
    for b, t in zip(builds[1:], times[1:]):
        total, low, high = ratio_interval(times[0], t)
        print(f"{builds[0]} over {b}: totals' ratio {total:.3f}, 95 % interval {low:.3f}-{high:.3f}")


if __name__ == "__main__":
    try:
        main()
    except KeyboardInterrupt:
        # The running build is stopped and the temporary directory removed by now.
        sys.exit("alternate.py: interrupted, nothing printed")
