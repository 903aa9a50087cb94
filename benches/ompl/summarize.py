#!/usr/bin/env python3
"""Tables of benches/ompl/run.sh's outputs (OUT directory), as Markdown, on stdout."""

import json
import statistics
import sys
from pathlib import Path

out = Path(sys.argv[1])


def jsonl(path):
    return [json.loads(l) for l in path.read_text().splitlines() if l.strip()]


def med(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def fmt(x, nd=2):
    return "–" if x is None else f"{x:.{nd}f}"


def g(x, spec):
    return "–" if x is None else format(x, spec)


def spread(xs, nd=2):
    xs = [x for x in xs if x is not None]
    if not xs:
        return "–"
    return f"{statistics.median(xs):.{nd}f} ({min(xs):.{nd}f}–{max(xs):.{nd}f})"


# (a) lengths without obstacles
antnav_len = json.loads((out / "antnav_lengths.json").read_text())
rows = jsonl(out / "ompl_lengths.jsonl")
summary = rows[-1]
disagree = rows[:-1]
print("### Lengths without obstacles (OMPL 1.5.2 against `antnav::planner::car::connections`)")
print()
print(
    f"{summary['random']} seeded random pose pairs (seed {antnav_len['seed']}; a third each with the goal "
    "within 2 radii, 6 radii and 30 m of the start; headings uniform; radii uniform in [0.5, 5] m), "
    f"then {summary['edge']} edge cases (`car_anchor.rs`: 20 hand-picked ones, the same pose, straight "
    "ahead and behind, half a turn on the spot, goals exactly 2 and 4 radii away, headings a hair off; "
    "and 100 goals reached by a single turn of the start's circle). antnav's length is the shortest "
    "over all the words `connections` returns (its first is the cheapest by its cost, with turn and "
    "reverse penalties). Statistics over the random pairs; the edge cases' disagreements below. "
    f"Times: the fastest of {antnav_len['rounds']} rounds of {antnav_len['calls_per_round']} calls (the "
    "first 1000 random pairs); OMPL's `distance()` computes the one shortest length, antnav's "
    "`connections()` builds, integrates, checks and sorts every word (6 Dubins, and with reverse the "
    "Reeds-Shepp crate's too)."
)
print()
print(
    "| space | random pairs: max abs diff (m) | max rel diff | mean rel diff | > 1e-6 rel | "
    "edge cases > 1e-6 rel (antnav none / longer / shorter) | antnav's first not the shortest (max excess) | "
    "OMPL `distance()` µs/call | antnav `connections()` µs/call |"
)
print("|---|---|---|---|---|---|---|---|---|")
for key, name, ns in [
    ("dubins", "Dubins (reverse = false)", "dubins_ns_per_call"),
    ("reeds_shepp", "Reeds-Shepp (reverse = true)", "reeds_shepp_ns_per_call"),
]:
    s = summary[key]
    print(
        f"| {name} | {s['max_abs']:.1e} | {s['max_rel']:.1e} | {s['mean_rel']:.1e} | {s['over_1e-6']} | "
        f"{s['edge_over_1e-6']} of {summary['edge']} ({s['antnav_none']} / {s['ompl_shorter']} / "
        f"{s['antnav_shorter']}) | {s['antnav_first_not_shortest']} "
        f"(+{100 * s['antnav_first_excess_max_rel']:.1f} %) | {s['ompl_ns_per_call'] / 1e3:.2f} | "
        f"{antnav_len[ns] / 1e3:.2f} |"
    )
print()
if disagree:
    print("Pairs that disagree by more than 1e-6 relative (each word integrated independently here; "
          "end error = position error + rho x heading error):")
    print()
    print("| space | kind | pair | rho | OMPL | antnav | OMPL word (end error) | antnav word (end error) |")
    print("|---|---|---|---|---|---|---|---|")
    shown = [d for d in disagree if d["kind"] != "edge_one_turn"]
    turns = [d for d in disagree if d["kind"] == "edge_one_turn"]
    if turns:
        shown += sorted(turns, key=lambda d: -d["rel"])[:3]
    for d in shown:
        print(
            f"| {d['disagree']} | {d['kind']} | {d['pair']} | {d['rho']:.3f} | {d['ompl']:.6f} | "
            f"{g(d['antnav'], '.6f') if d['antnav'] is not None else 'none'} | "
            f"`{d['ompl_word']}` ({g(d['ompl_word_end_error'], '.1e')}) | "
            f"`{d['antnav_word']}` ({g(d['antnav_word_end_error'], '.1e')}) |"
        )
    if turns:
        kinds = sorted({d["disagree"] for d in turns})
        print()
        print(
            f"One-turn goals: {len(turns)} of 100 disagree ({', '.join(kinds)}; the 3 worst above), "
            f"relative difference (|Δ| / the longer) {min(d['rel'] for d in turns):.3f}–{max(d['rel'] for d in turns):.3f}; "
            f"OMPL's words end within {max(d['ompl_word_end_error'] for d in turns):.0e}, antnav's within "
            f"{max(d['antnav_word_end_error'] for d in turns):.0e} (both valid paths: antnav's is a longer one)."
        )
    print()

# (b) planning
plans = jsonl(out / "ompl_plans.jsonl")
checks = {}
for p in out.glob("runs/*.check.json"):
    checks[p.name[: -len(".check.json")]] = json.loads(p.read_text())

for world in ["tugger", "parking"]:
    ant = jsonl(out / f"antnav_{world}.jsonl")
    a0 = ant[0]
    drive = a0["drive"]
    print(f"### Planning on `worlds/{world}.toml`")
    print()
    ws = [r for r in plans if r["world"] == world]
    if not ws:
        continue
    g = ws[0]["goal"]
    safety = next(float(l.split()[1]) for l in (out / f"{world}.txt").read_text().splitlines()
                  if l.startswith("safety "))
    print(
        f"OMPL `{ws[0]['space']}` space, rho = {ws[0]['rho']:.4f} m, goal ({g[0]:.2f}, {g[1]:.2f}, "
        f"{g[2]:.4f} rad); 10 seeds per row; lengths in m, times in s (median (min–max)); "
        "clearance: the footprint's least distance to an obstacle or the border along the "
        "simplified path (dense: states 1 mm apart; exact: antnav's `World::arc_clearance`), "
        f"safety {safety}."
    )
    print()
    print(
        "| planner | budget (s) | solved | time to first (s) | first length | raw length | "
        "simplified length | simplify (s) | cusps (simplified) | least clearance dense / exact | "
        "exact check keeps safety |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for planner in ["RRTstar", "InformedRRTstar", "BITstar"]:
        for t in sorted({r["seconds"] for r in ws}):
            rs = [r for r in ws if r["planner"] == planner and r["seconds"] == t]
            if not rs:
                continue
            ok = [r for r in rs if "raw_length" in r]
            aborted = sum(1 for r in rs if r["status"].startswith("aborted"))
            ex = [checks.get(r["run"]) for r in ok]
            ex = [e for e in ex if e]
            keeps = sum(1 for e in ex if e["keeps_safety"])
            dense = min((r["simplified_dense_clearance"] for r in ok), default=None)
            exact = min((e["clearance"] for e in ex), default=None)
            print(
                f"| {planner} | {t:g} | {len(ok)}/{len(rs)}{f' ({aborted} aborted)' if aborted else ''} | {spread([r['first_s'] for r in ok], 3)} | "
                f"{spread([r['first_length'] for r in ok])} | {spread([r['raw_length'] for r in ok])} | "
                f"{spread([r['simplified_length'] for r in ok])} | {spread([r['simplify_s'] for r in ok], 3)} | "
                f"{spread([r['simplified_cusps'] for r in ok], 0)} | {fmt(dense, 3)} / {fmt(exact, 3)} | "
                f"{keeps}/{len(ex)} |"
            )
    lengths = [a["length"] for a in ant if a.get("length") is not None]
    ms = [a["plan_ms"] for a in ant]
    stages = sorted({a["drive"]["stage"] or "none" for a in ant})
    revs = [len(a["drive"]["reversals"]) for a in ant]
    clear = [a["drive"]["clearance"] for a in ant if a["drive"]["clearance"] is not None]
    print(
        f"| **antnav** `plan --json` (algo {a0['algo']}, seeds 1–10, stage {', '.join(stages)}) | – | "
        f"{len(lengths)}/{len(ant)} | {spread([m / 1e3 for m in ms], 3)} (plan_ms) | – | – | "
        f"{spread(lengths)} | – | {spread(revs, 0)} | exact {fmt(min(clear) if clear else None, 3)} | "
        f"{sum(1 for c in clear if c >= safety - 1e-6)}/{len(ant)} |"
    )
    print()
