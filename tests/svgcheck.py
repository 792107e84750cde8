#!/usr/bin/env python3
"""svgcheck.py PAGE.html ... — every SVG figure of shakelab's pages, read as
a reader reads it (Python's standard library only, nothing of shakelab's).

For each <svg> on each page, the texts PLplot drew are placed where they
stand on the page (each text's transform, its anchor, and its font size: a
box of 0.55 em per character, the mean advance of DejaVu Sans, Chromium's
sans-serif here, from 0.75 em above the baseline to 0.2 em below). Then:

 - no two texts' boxes overlap (by more than 1 px either way: two boxes
   that only touch are apart); the data's marks (a text of no letter or
   digit, PLplot's circles) are points, not text, and may;
 - every y axis has its label and at least three tick labels: each number
   set right-aligned (a y tick label) belongs to the nearest rotated label
   to its left, no further than 120 px, and each rotated label has three or
   more;
 - every x axis has its label and at least three tick labels: the numbers
   set centred on one baseline are an axis's (panels side by side share
   it); there are three or more, and a label below them within three lines.

It prints each figure's count of texts, axes and ticks, and exits 1 naming
every figure and text at fault.
"""
import html
import re
import sys
from html.parser import HTMLParser

EM_WIDTH = 0.55
ASCENT, DESCENT = 0.75, 0.2
NUMBER = re.compile(r"[-\u2212]?[0-9]+(\.[0-9]+)?")


class Texts(HTMLParser):
    """every <svg>'s texts: (content, font size, anchor, matrix) and its height"""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.figs, self.cur, self.depth = [], None, 0

    def handle_starttag(self, tag, a):
        a = dict(a)
        if tag == "svg":
            self.depth += 1
            if self.depth == 1:
                vb = [float(v) for v in a.get("viewbox", a.get("viewBox", "0 0 0 0")).split()]
                self.figs.append({"h": vb[3], "w": vb[2], "texts": []})
        elif tag == "text" and self.depth:
            m = [float(v) for v in re.findall(r"[-0-9.e+]+", a.get("transform", "matrix(1 0 0 1 0 0)"))]
            self.cur = {"fs": float(a.get("font-size", "10")), "anchor": a.get("text-anchor", "start"),
                        "m": m, "x": float(a.get("x", "0")), "y": float(a.get("y", "0")), "s": ""}

    def handle_data(self, d):
        if self.cur is not None:
            self.cur["s"] += d

    def handle_endtag(self, tag):
        if tag == "text" and self.cur is not None:
            self.cur["s"] = html.unescape(self.cur["s"]).strip()
            if self.cur["s"]:
                self.figs[-1]["texts"].append(self.cur)
            self.cur = None
        elif tag == "svg":
            self.depth -= 1


def place(t, height):
    """the text's box on the page (x0, y0, x1, y1; y down), whether it is
    rotated, and where its anchor stands"""
    a, b, c, d, e, f = t["m"]
    w = EM_WIDTH * t["fs"] * len(t["s"])
    x0 = {"start": 0.0, "middle": -w / 2, "end": -w}[t["anchor"]] + t["x"]
    corners = []
    for lx in (x0, x0 + w):
        for ly in (t["y"] - ASCENT * t["fs"], t["y"] + DESCENT * t["fs"]):
            X, Yup = a * lx + c * ly + e, b * lx + d * ly + f
            corners.append((X, height - Yup))  # PLplot's outer group flips y
    xs, ys = [p[0] for p in corners], [p[1] for p in corners]
    ax, ayup = a * t["x"] + c * t["y"] + e, b * t["x"] + d * t["y"] + f
    return (min(xs), min(ys), max(xs), max(ys)), abs(b) > 0.5, (ax, height - ayup)


def check(fig, name):
    faults = []
    items = []
    for t in fig["texts"]:
        box, rot, at = place(t, fig["h"])
        items.append({"s": t["s"], "box": box, "rot": rot, "at": at, "anchor": t["anchor"],
                      "num": bool(NUMBER.fullmatch(t["s"])), "fs": t["fs"]})
    words = [t for t in items if any(ch.isalnum() for ch in t["s"])]  # not the data's marks
    for i in range(len(words)):
        for j in range(i + 1, len(words)):
            p, q = words[i]["box"], words[j]["box"]
            ox = min(p[2], q[2]) - max(p[0], q[0])
            oy = min(p[3], q[3]) - max(p[1], q[1])
            if ox > 1 and oy > 1:
                faults.append("%s: '%s' and '%s' overlap (%.0f x %.0f px)" % (name, words[i]["s"], words[j]["s"], ox, oy))
    # y axes: right-aligned numbers, each to the nearest rotated label on its left
    labels = [t for t in items if t["rot"] and not t["num"]]
    yt = [t for t in items if t["num"] and not t["rot"] and t["anchor"] == "end"]
    owned = {id(l): 0 for l in labels}
    for t in yt:
        near = [l for l in labels if 0 < t["at"][0] - l["at"][0] < 120]
        if not near:
            faults.append("%s: the y tick label '%s' has no axis label" % (name, t["s"]))
            continue
        yc = (t["box"][1] + t["box"][3]) / 2
        best = min(near, key=lambda l: abs((l["box"][1] + l["box"][3]) / 2 - yc))
        owned[id(best)] += 1
    for l in labels:
        if owned[id(l)] < 3:
            faults.append("%s: the y axis '%s' has %d tick labels" % (name, l["s"], owned[id(l)]))
    # x axes: centred numbers on one baseline, a label below
    xt = [t for t in items if t["num"] and not t["rot"] and t["anchor"] == "middle"]
    rows = {}
    for t in xt:
        rows.setdefault(round(t["at"][1]), []).append(t)
    for y, row in sorted(rows.items()):
        x0, x1 = min(t["box"][0] for t in row), max(t["box"][2] for t in row)
        below = [l for l in items if not l["num"] and not l["rot"] and 0 < l["at"][1] - y <= 3 * l["fs"]
                 and l["box"][0] < x1 and l["box"][2] > x0]
        if len(row) < 3:
            faults.append("%s: the x axis at y %d has %d tick labels" % (name, y, len(row)))
        if not below:
            faults.append("%s: the x axis at y %d (%s ...) has no label" % (name, y, row[0]["s"]))
    return faults, len(items), len(labels) + len(rows), len(yt) + len(xt)


def main(pages):
    faults, nfig = [], 0
    for page in pages:
        p = Texts()
        p.feed(open(page, encoding="utf-8").read())
        for i, fig in enumerate(p.figs):
            name = "%s figure %d" % (page, i + 1)
            f, ntext, naxes, nticks = check(fig, name)
            print("svgcheck: %s: %d texts, %d axes, %d tick labels, %d faults" % (name, ntext, naxes, nticks, len(f)))
            faults += f
            nfig += 1
    for f in faults:
        print("svgcheck: " + f, file=sys.stderr)
    if not nfig:
        print("svgcheck: no figure in %s" % " ".join(pages), file=sys.stderr)
    return 0 if nfig and not faults else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
