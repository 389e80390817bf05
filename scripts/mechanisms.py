#!/usr/bin/env python3
"""The mechanism tables of docs/BEYOND.md, from batch records and `cll atlas --format json` files.

  scripts/mechanisms.py ea LL.jsonl CLL.jsonl ATLAS.json...
      Per atlas (one subtask and layer of the CLL batch): the named pairs' long-term-memory fates,
      and per run the Spearman correlation of the share of named pairs drawn back / back by the
      end with the run's CLL - LL gain at the end (paired on seed).
  scripts/mechanisms.py q SWEEP_DIR [ATLAS.json...]
      Per sweep point: the final layer's share of state-action pairs tried (per agent: distinct
      pairs taken in a training episode of the layer, over every action of the states met there),
      and the survey score at the end; then each atlas' summary.

Standard library only. Intervals are 95 % percentile bootstraps (10,000 resamples, seed 1);
Spearman p-values are two-sided permutation tests (10,000 permutations, seed 1).
"""
import json
import random
import statistics
import sys

RESAMPLES = 10_000


def records(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def final_scores(record):
    return record["layers"][-1]["scores"]


def ranks(xs):
    order = sorted(range(len(xs)), key=lambda i: xs[i])
    out = [0.0] * len(xs)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and xs[order[j + 1]] == xs[order[i]]:
            j += 1
        for k in range(i, j + 1):
            out[order[k]] = (i + j) / 2 + 1
        i = j + 1
    return out


def pearson(a, b):
    ma, mb = statistics.fmean(a), statistics.fmean(b)
    sa = sum((x - ma) ** 2 for x in a) ** 0.5
    sb = sum((y - mb) ** 2 for y in b) ** 0.5
    if sa == 0 or sb == 0:
        return float("nan")
    return sum((x - ma) * (y - mb) for x, y in zip(a, b)) / (sa * sb)


def spearman(x, y):
    return pearson(ranks(x), ranks(y))


def spearman_test(x, y):
    """rho, permutation p, bootstrap 95 % interval."""
    rho = spearman(x, y)
    rng = random.Random(1)
    ry = list(y)
    extreme = 0
    for _ in range(RESAMPLES):
        rng.shuffle(ry)
        r = spearman(x, ry)
        if r == r and abs(r) >= abs(rho) - 1e-12:
            extreme += 1
    p = (extreme + 1) / (RESAMPLES + 1)
    boots = []
    n = len(x)
    for _ in range(RESAMPLES):
        idx = [rng.randrange(n) for _ in range(n)]
        r = spearman([x[i] for i in idx], [y[i] for i in idx])
        if r == r:
            boots.append(r)
    boots.sort()
    lo = boots[int(0.025 * len(boots))] if boots else float("nan")
    hi = boots[int(0.975 * len(boots)) - 1] if boots else float("nan")
    return rho, p, lo, hi


def mean_interval(xs):
    rng = random.Random(1)
    n = len(xs)
    boots = sorted(statistics.fmean(rng.choices(xs, k=n)) for _ in range(RESAMPLES))
    return statistics.fmean(xs), boots[int(0.025 * RESAMPLES)], boots[int(0.975 * RESAMPLES) - 1]


def ea(ll_path, cll_path, atlases):
    ll = {r["provenance"]["seed"]: r for r in records(ll_path)}
    cll = {r["provenance"]["seed"]: r for r in records(cll_path)}
    seeds = [s for s in cll if s in ll]
    subtasks = list(final_scores(next(iter(cll.values()))).keys())
    same = sum(1 for s in seeds if [l["scores"] for l in ll[s]["layers"][:-1]] == [l["scores"] for l in cll[s]["layers"][:-1]])
    print(f"paired runs: {len(seeds)}; with the same layer-end scores before the final layer: {same}")
    for sub in subtasks:
        gains = [final_scores(cll[s])[sub] - final_scores(ll[s])[sub] for s in seeds]
        m, lo, hi = mean_interval(gains)
        print(f"  CLL - LL at the end, {sub}: {m:+.4f} [{lo:+.4f}, {hi:+.4f}]")
    for path in atlases:
        with open(path) as f:
            atlas = json.load(f)
        runs = atlas["run_list"]
        with_pairs = [r for r in runs if r["pairs"] > 0]
        pairs = sum(r["pairs"] for r in runs)
        print(f"\n{path}: {atlas['memory']}, subtask {atlas['subtask']}, layer {atlas['layer']}, at {atlas['at']}: "
              f"{atlas['runs']} runs, {atlas['events']} events, {len(with_pairs)} runs with named pairs, {pairs} pairs")
        if pairs == 0 or atlas["memory"] != "cll":
            continue
        tot = {k: sum(r[k] for r in runs) for k in ("in_ltm", "reintroduced", "recovered")}
        print(f"  of the {pairs} named pairs: in long-term memory {tot['in_ltm']} ({tot['in_ltm'] / pairs:.1%}), "
              f"drawn back {tot['reintroduced']} ({tot['reintroduced'] / pairs:.1%}), "
              f"back by the end {tot['recovered']} ({tot['recovered'] / pairs:.1%})")
        if tot["in_ltm"]:
            print(f"  of those in long-term memory: drawn back {tot['reintroduced'] / tot['in_ltm']:.1%}, "
                  f"back by the end {tot['recovered'] / tot['in_ltm']:.1%}")
        none_before = sum(s["before"].get("(none)", 0) for s in atlas["states"])
        state_runs = sum(s["runs"] for s in atlas["states"])
        print(f"  state-runs named: {state_runs}; of them with no action before the drop (state new since the reference): {none_before}")
        causal = [st for st in atlas["states"] if st["in_restoring_set"] >= 5]
        for st in causal:
            print(f"  {st['state_label']}: named in {st['runs']} runs, in the smallest restoring set in {st['in_restoring_set']}, "
                  f"mean share alone {st['mean_restored_alone']:.3f}; runs with its lost action in long-term memory "
                  f"{st['in_ltm']}, drawn back {st['reintroduced']}, back by the end {st['recovered']}")
        for share in ("reintroduced", "recovered"):
            x = [r[share] / r["pairs"] for r in with_pairs]
            m, lo, hi = mean_interval(x)
            print(f"  per run, share {share}: mean {m:.3f} [{lo:.3f}, {hi:.3f}] (n {len(x)})")
            for sub in subtasks:
                y = [final_scores(cll[r["seed"]])[sub] - final_scores(ll[r["seed"]])[sub] for r in with_pairs]
                rho, p, lo, hi = spearman_test(x, y)
                print(f"    Spearman with CLL - LL {sub} at the end: rho {rho:+.3f} [{lo:+.3f}, {hi:+.3f}], p {p:.4f}, n {len(x)}")


def tried_share(record):
    """The final layer's share of pairs tried, the mean over agents that met a state."""
    last = record["layers"][-1]
    per_agent = [t / v for t, v in zip(last["pairs_tried"], last["pairs_of_visited_states"]) if v]
    return statistics.fmean(per_agent)


def q(sweep, atlases):
    with open(f"{sweep}/manifest.json") as f:
        manifest = json.load(f)
    print("point | set | runs | share of the final layer's pairs tried [95 %] | survey at end [95 %] | LTM draws per run")
    by_point = {}
    for k, point in enumerate(manifest["points"], 1):
        recs = records(f"{sweep}/{point['file']}")
        shares = [tried_share(r) for r in recs]
        by_point[k] = (point, {r["provenance"]["seed"]: r for r in recs})
        sm, slo, shi = mean_interval(shares)
        survey = [final_scores(r)["survey"] for r in recs]
        vm, vlo, vhi = mean_interval(survey)
        draws = statistics.fmean(r["ltm_draws"] for r in recs)
        tried = statistics.fmean(sum(r["layers"][-1]["pairs_tried"]) for r in recs)
        met = statistics.fmean(sum(r["layers"][-1]["pairs_of_visited_states"]) for r in recs)
        print(f"{k} | {' '.join(point['set'])} | {len(recs)} | {sm:.4f} [{slo:.4f}, {shi:.4f}] "
              f"(pairs tried {tried:.1f} of {met:.1f}, all agents) | {vm:.4f} [{vlo:.4f}, {vhi:.4f}] | {draws:,.0f}")
        rho, p, lo, hi = spearman_test(shares, survey)
        print(f"    within the point, Spearman(share tried, survey at end): rho {rho:+.3f} [{lo:+.3f}, {hi:+.3f}], p {p:.4f}, n {len(shares)}")
    ll = [v for v in by_point.values() if "memory=ll" in v[0]["set"]]
    if ll:
        ll = ll[0][1]
        dx, dy = [], []
        for point, recs in by_point.values():
            if "memory=ll" in point["set"] or "ltm_probability=0" in point["set"]:
                continue
            x = [tried_share(r) - tried_share(ll[s]) for s, r in recs.items() if s in ll]
            y = [final_scores(r)["survey"] - final_scores(ll[s])["survey"] for s, r in recs.items() if s in ll]
            rho, p, lo, hi = spearman_test(x, y)
            print(f"{' '.join(point['set'])}: paired on seed, Spearman(CLL - LL share tried, CLL - LL survey): "
                  f"rho {rho:+.3f} [{lo:+.3f}, {hi:+.3f}], p {p:.4f}, n {len(x)}")
            dx += x
            dy += y
        rho, p, lo, hi = spearman_test(dx, dy)
        print(f"pooled over those points: rho {rho:+.3f} [{lo:+.3f}, {hi:+.3f}], p {p:.4f}, n {len(dx)}")
    for path in atlases:
        with open(path) as f:
            atlas = json.load(f)
        runs = atlas["run_list"]
        pairs = sum(r["pairs"] for r in runs)
        line = (f"\n{path}: {atlas['memory']}, subtask {atlas['subtask']}, layer {atlas['layer']}: {atlas['runs']} runs, "
                f"{atlas['events']} events, {sum(1 for r in runs if r['events'])} runs with events, {pairs} pairs named, "
                f"{len(atlas['states'])} states, {len(atlas['never_changed'])} never changed; events per run "
                f"{min(r['events'] for r in runs)} to {max(r['events'] for r in runs)}")
        print(line)
        if atlas["memory"] == "cll" and pairs:
            tot = {k: sum(r[k] for r in runs) for k in ("in_ltm", "reintroduced", "recovered")}
            print(f"  of the named pairs: in long-term memory {tot['in_ltm'] / pairs:.1%}, drawn back "
                  f"{tot['reintroduced'] / pairs:.1%}, back by the end {tot['recovered'] / pairs:.1%}")
        for s in atlas["states"][:3]:
            print(f"  {s['state_label']}: {s['runs']} runs, in restoring set {s['in_restoring_set']}, "
                  f"mean restored alone {s['mean_restored_alone']:.3f}, after {s['after']}")


def main():
    if len(sys.argv) >= 4 and sys.argv[1] == "ea":
        ea(sys.argv[2], sys.argv[3], sys.argv[4:])
    elif len(sys.argv) >= 3 and sys.argv[1] == "q":
        q(sys.argv[2], sys.argv[3:])
    else:
        print(__doc__, file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
