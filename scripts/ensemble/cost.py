#!/usr/bin/env python3
"""The ensemble's measured cost and what larger K would need (docs/performance.md).

Reads a results folder's timings/ (written by the runner, not committed) and reports, over the
sampled vocabularies with all 27 cells timed, the thread-seconds per vocabulary (the sum of the
wall seconds of its cells' phases), optionally only for cells finished after --since (to leave
out cells computed while other work shared the cores). Then extrapolates: K vocabularies on C
cores take about K * t / C (the runner keeps its workers busy; the transition store's sharing,
which grows with K, is ignored, so this is an upper bound), and never less than the longest
chain of one vocabulary (a flat cell, then its slowest slope cell).

    python3 scripts/ensemble/cost.py results/ensemble [--since "2026-12-16 21:45"]
    python3 scripts/ensemble/cost.py results/ensemble --record results/ensemble/cost.csv

timings/ is not committed, and a working session's timings are gone in the next one; with
--record FILE the per-vocabulary figures timed here are merged into FILE (one row per
vocabulary: name, thread-seconds, longest chain, the date its last cell finished; rows of
vocabularies not timed here are kept), and the summary is over every row of FILE: the cost
measured over the whole run, session after session.
"""

import csv

import argparse
import collections
import glob
import json
import os
import statistics
import time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--since", help="only vocabularies whose cells all finished after this")
    ap.add_argument("--cores", default="2,16,64,256")
    ap.add_argument("--record", help="merge the figures into this CSV and summarise all of it")
    a = ap.parse_args()
    since = time.mktime(time.strptime(a.since, "%Y-%m-%d %H:%M")) if a.since else 0
    per_vocab = collections.defaultdict(dict)
    for f in glob.glob(os.path.join(a.dir, "timings", "*.json")):
        with open(f) as fh:
            d = json.load(fh)
        if "cell" not in d:
            continue
        v, ground = d["cell"].split("_")[0], d["cell"].rsplit("_", 1)[1]
        per_vocab[v][d["cell"]] = (sum(d["wall_s"].values()), ground, os.path.getmtime(f))
    rows = []
    for v, cells in sorted(per_vocab.items()):
        if not (v.startswith("E") and v[1:].isdigit()) or len(cells) != 27:
            continue
        if min(c[2] for c in cells.values()) < since:
            continue
        total = sum(c[0] for c in cells.values())
        chain = 0.0
        for head in ("original", "vertical", "round"):
            flat = cells.get(f"{v}_{head}_flat", (0, "", 0))[0]
            slopes = [c[0] for k, c in cells.items() if k.startswith(f"{v}_{head}_") and c[1] != "flat"]
            chain = max(chain, flat + max(slopes, default=0.0))
        finished = time.strftime("%Y-%m-%d %H:%M", time.gmtime(max(c[2] for c in cells.values())))
        rows.append((v, total, chain, finished))
    if a.record:
        rows = merge_record(a.record, rows)
    if not rows:
        print("no complete sampled vocabulary timed" + (" since " + a.since if a.since else ""))
        return
    totals = [r[1] for r in rows]
    t = statistics.mean(totals)
    chain = max(r[2] for r in rows)
    print(f"vocabularies timed: {len(rows)} ({rows[0][0]}..{rows[-1][0]})")
    print(f"thread-seconds per vocabulary: mean {t:.1f}, median {statistics.median(totals):.1f}, "
          f"min {min(totals):.1f}, max {max(totals):.1f}; longest chain {chain:.1f} s")
    for k in (300, 1000):
        parts = []
        for c in (int(x) for x in a.cores.split(",")):
            s = max(k * t / c, chain)
            parts.append(f"{c} cores {s / 3600:.2f} h" if s >= 3600 else f"{c} cores {s / 60:.1f} min")
        print(f"K = {k}: " + ", ".join(parts))


def merge_record(path, rows):
    """Rows of `path` (if it exists) updated with `rows`, written back sorted by name."""
    merged = {}
    if os.path.exists(path):
        with open(path, newline="") as fh:
            for r in csv.DictReader(fh):
                merged[r["vocabulary"]] = (r["vocabulary"], float(r["thread_s"]),
                                           float(r["chain_s"]), r["finished_utc"])
    for r in rows:
        merged[r[0]] = r
    out = [merged[k] for k in sorted(merged)]
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["vocabulary", "thread_s", "chain_s", "finished_utc"])
        for v, t, c, f in out:
            w.writerow([v, f"{t:.1f}", f"{c:.1f}", f])
    os.replace(tmp, path)
    return out


if __name__ == "__main__":
    main()
