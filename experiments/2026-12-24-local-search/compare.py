#!/usr/bin/env python3
"""Compare gait-figures rows of two sets, body by body: fitness at each seed,
the ratio to random search (median and worst seed), the spread (worst seed's
fitness over the best's) and the lowest keep.

usage: compare.py BASE.txt OTHER.txt
"""
import statistics as st
import sys


def load(path):
    rows = {}
    for line in open(path):
        w = line.split()
        if len(w) < 4 or w[0] != "set":
            continue
        d = dict(zip(w[0::2], w[1::2]))
        rows[(d["body"], int(d["seed"]))] = d
    return rows


def main():
    a, b = load(sys.argv[1]), load(sys.argv[2])
    print("| body | base fitness | fitness | base ratio median / worst | ratio median / worst | base spread | spread | lowest keep |")
    print("|---|---|---|---:|---:|---:|---:|---:|")
    for body in sorted({k[0] for k in b}):
        def col(rows, key):
            return [float(rows[(body, s)][key]) for s in (1, 2, 3) if (body, s) in rows]
        fa, fb = col(a, "fitness"), col(b, "fitness")
        ra, rb = col(a, "ratio"), col(b, "ratio")
        kb = col(b, "keep")
        print(f"| {body} | {' '.join(f'{x:.2f}' for x in fa)} | {' '.join(f'{x:.2f}' for x in fb)} | "
              f"{st.median(ra):.2f} / {min(ra):.2f} | {st.median(rb):.2f} / {min(rb):.2f} | "
              f"{min(fa) / max(fa):.2f} | {min(fb) / max(fb):.2f} | {min(kb):.2f} |")


if __name__ == "__main__":
    main()
