#!/usr/bin/env python3
"""The per-family table of BENCHMARKS.md (issue #10) from `antnav bench --json` documents.

    antnav bench MAP --bucket longest --algos haco,astar,thetastar --seeds 5 --json > m.json
    python3 benches/family_table.py m.json [more.json ...]

One row per map: medians of A*, Theta* and HACO plan time over all runs, HACO / A* (the
medians' ratio), the worst pair (HACO's median over seeds on that pair / A*'s time on it),
Theta* / A*, each planner's mean length / .scen optimum, and the share of pairs on which
HACO's median length is no longer than Theta*'s.
"""
import json
import statistics as st
import sys
from collections import defaultdict


def main():
    print("| map | A* ms | Theta* ms | HACO ms | HACO / A* (median) | HACO / A* worst pair "
          "| Theta* / A* | A* / .scen | Theta* / .scen | HACO / .scen | pairs HACO <= Theta* |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for f in sys.argv[1:]:
        runs = json.load(open(f))["results"]
        by = defaultdict(lambda: defaultdict(list))
        name = None
        for r in runs:
            name = r["map"].split("/")[-1].removesuffix(".map").removesuffix(".yaml")
            if r["found"]:
                by[r["algo"]][r["pair"]].append(r)
        med = {a: st.median(x["plan_ms"] for p in by[a].values() for x in p) for a in by}

        def pair_median(a, p, key):
            return st.median(x[key] for x in by[a][p])

        def scen_ratio(a):
            v = [x["length"] / x["optimal"] for p in by[a].values() for x in p
                 if x.get("optimal")]
            return f"{st.mean(v):.4f}" if v else "-"

        pairs = sorted(set(by["haco"]) & set(by["astar"]))
        worst = max(pair_median("haco", p, "plan_ms") / pair_median("astar", p, "plan_ms")
                    for p in pairs)
        both = sorted(set(by["haco"]) & set(by["thetastar"]))
        shorter = sum(pair_median("haco", p, "length")
                      <= pair_median("thetastar", p, "length") * (1 + 1e-6) for p in both)
        print(f"| {name} | {med['astar']:.2f} | {med['thetastar']:.2f} | {med['haco']:.2f} "
              f"| {med['haco'] / med['astar']:.2f} | {worst:.2f} "
              f"| {med['thetastar'] / med['astar']:.2f} | {scen_ratio('astar')} "
              f"| {scen_ratio('thetastar')} | {scen_ratio('haco')} "
              f"| {100 * shorter / max(len(both), 1):.0f} % |")


if __name__ == "__main__":
    main()
