#!/usr/bin/env python3
"""How much of a vocabulary's search tree another vocabulary already has (docs/performance.md,
session 6): every sequence of up to DEPTH primitives from one start, each primitive's
Don't-Care motors resolved to the targets in force (S0..S5 for the start's), compared as
sequences of commanded targets, the key of the runner's transition store. Prints, per length,
the share of the last vocabulary's sequences that no earlier vocabulary has, and the union
over all ÷ the sum of each alone. No simulation.

    runner ensemble sample --count 300 --seed 1 --out /tmp/ens300.yaml
    python3 scripts/ensemble/sequence_overlap.py /tmp/ens300.yaml 50
"""
import re
import sys


def vocabularies(path):
    out, current = [], None
    for line in open(path, encoding="utf-8"):
        if re.match(r'\s*- name: "', line):
            current = []
            out.append(current)
        m = re.search(r'motors: "([-0+x]{6})"', line)
        if m and current is not None:
            current.append(m.group(1))
    return out


def sequences(vocabulary, depth):
    found = set()

    def walk(targets, history):
        if len(history) == depth:
            return
        for p in vocabulary:
            t = tuple(targets[i] if p[i] == "x" else p[i] for i in range(6))
            found.add(history + (t,))
            walk(t, history + (t,))

    walk(tuple(f"S{i}" for i in range(6)), ())
    return found


def main():
    path, count = sys.argv[1], int(sys.argv[2])
    depth = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    trees = [sequences(v, depth) for v in vocabularies(path)[:count]]
    for length in range(1, depth + 1):
        of = [{s for s in t if len(s) == length} for t in trees]
        earlier = set().union(*of[:-1])
        union = earlier | of[-1]
        new = len(of[-1] - earlier) / len(of[-1])
        ratio = len(union) / sum(len(s) for s in of)
        print(f"length {length}: new for vocabulary {count}: {new:.3f}; "
              f"union / sum alone: {ratio:.3f}")


if __name__ == "__main__":
    main()
