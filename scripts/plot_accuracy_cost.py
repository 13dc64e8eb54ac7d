#!/usr/bin/python3
"""Error against wall time for every table of docs/accuracy_vs_cost.md that has an error (or
difference) column in percent and a wall-time column: one panel per table, written to
docs/accuracy_vs_cost.png. Usage: /usr/bin/python3 scripts/plot_accuracy_cost.py [DOC]"""
import os
import re
import sys

from plot_common import plt, save


def tables(text):
    """(title, header, rows) for each markdown table, title = the last '## ' heading above it."""
    title, out, lines = "", [], text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("## "):
            title = line[3:].strip()
        if line.startswith("|") and i + 1 < len(lines) and set(lines[i + 1].replace("|", "").strip()) <= set("-: "):
            header = [c.strip() for c in line.strip("|").split("|")]
            rows, i = [], i + 2
            while i < len(lines) and lines[i].startswith("|"):
                rows.append([c.strip() for c in lines[i].strip("|").split("|")])
                i += 1
            out.append((title, header, rows))
            continue
        i += 1
    return out


def number(cell):
    m = re.search(r"[-+]?\d+(\.\d+)?(e[-+]?\d+)?", cell.replace(" ", ""))
    return float(m.group(0)) if m else None


def main(doc):
    panels = []
    for title, header, rows in tables(open(doc).read()):
        err = [k for k, h in enumerate(header) if "error" in h or "difference" in h]
        wall = [k for k, h in enumerate(header) if "wall time" in h]
        if not err or not wall:
            continue
        e, w = err[-1], wall[0]
        pts = [(number(r[w]), abs(number(r[e])), r[0] + ("" if len(header) < 3 or "tol" not in header[1] else " / " + r[1]))
               for r in rows if len(r) > max(e, w) and number(r[w]) is not None and number(r[e]) is not None]
        if pts:
            panels.append((title, header[e], pts))
    if not panels:
        print("no table with an error and a wall-time column in", doc)
        return 1
    fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels), 4), squeeze=False)
    for ax, (title, label, pts) in zip(axes[0], panels):
        for t, e, name in pts:
            ref = e == 0.  # the reference row of the table (drawn on the floor)
            ax.plot(t, max(e, 1e-3), "s" if ref else "o", color="C1" if ref else "C0")
            ax.annotate(name + (" (reference)" if ref else ""), (t, max(e, 1e-3)), fontsize=7, xytext=(3, 3),
                        textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time, s")
        ax.set_ylabel("|error| against the reference, %")
        ax.set_title(title, fontsize=9)
    out = os.path.join(os.path.dirname(doc), "accuracy_vs_cost.png")
    save(fig, out)
    print("wrote", out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "docs",
                                                                       "accuracy_vs_cost.md")))
