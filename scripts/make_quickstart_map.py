#!/usr/bin/env python3
"""Generates the 2D grid maps bundled with mra, in Moving AI format.

The generated files under configs/maps/ are committed, but this script is their source of truth:
regenerate them with

    cd configs/maps
    python3 ../../scripts/make_quickstart_map.py --kind quickstart --out quickstart.map
    python3 ../../scripts/make_quickstart_map.py --kind narrow_passage --out narrow_passage.map

Kinds:
  quickstart      A StarCraft-like map in the spirit of the MRA* paper's test maps (Fig. 1 and
                  Fig. 3): large open regions with scattered obstacles, joined only by narrow
                  passages 1-5 cells wide (too narrow for 7x7 and 21x21 coarse cells), plus
                  partition walls with narrow gaps, U-shaped traps and dead-end corridors that are
                  local minima for a greedy search. The border is blocked and the free space is one
                  4-connected component.
  narrow_passage  Two empty rooms joined only by one zig-zag corridor 3 cells wide. No straight run
                  of more than 7 collinear free cells crosses the corridor, so a planner whose
                  coarse moves span 7 or 21 cells cannot get through (whether it checks whole cells
                  or the cells along each move), while resolution 1 can. --seed is ignored.

The output is deterministic for a given --kind, --seed, --width and --height (the seeded
sequences of the random.Random calls used here are stable since Python 3.2). Stdlib only.

Format: "type octile", "height H", "width W", "map", then H rows of W characters: '.' free,
'@' blocked. LF line endings.
"""

import argparse
import random
import struct
import sys
import zlib
from collections import deque

FREE = 0
BLOCKED = 1


class Grid:
    def __init__(self, width, height, value=BLOCKED):
        self.w = width
        self.h = height
        self.cells = bytearray([value]) * (width * height)

    def get(self, x, y):
        return self.cells[y * self.w + x]

    def fill_rect(self, x0, y0, x1, y1, value, clip=None):
        """Fills [x0, x1) x [y0, y1), clipped to the map and to clip=(cx0, cy0, cx1, cy1)."""
        cx0, cy0, cx1, cy1 = clip if clip else (0, 0, self.w, self.h)
        x0, x1 = max(x0, cx0, 0), min(x1, cx1, self.w)
        y0, y1 = max(y0, cy0, 0), min(y1, cy1, self.h)
        if x0 >= x1:
            return
        run = bytes([value]) * (x1 - x0)
        for y in range(y0, y1):
            self.cells[y * self.w + x0:y * self.w + x1] = run

    def fill_ellipse(self, cx, cy, rx, ry, value, clip=None):
        rx, ry = max(rx, 0.5), max(ry, 0.5)
        for y in range(int(cy - ry), int(cy + ry) + 1):
            t = (y - cy) / ry
            if t * t > 1.0:
                continue
            half = rx * (1.0 - t * t) ** 0.5
            self.fill_rect(int(round(cx - half)), y, int(round(cx + half)) + 1, y + 1, value, clip)

    def free_fraction(self, x0, y0, x1, y1):
        x0, x1 = max(x0, 0), min(x1, self.w)
        y0, y1 = max(y0, 0), min(y1, self.h)
        if x0 >= x1 or y0 >= y1:
            return 0.0
        free = sum(self.cells[y * self.w + x0:y * self.w + x1].count(FREE) for y in range(y0, y1))
        return free / ((x1 - x0) * (y1 - y0))

    def block_border(self):
        self.fill_rect(0, 0, self.w, 1, BLOCKED)
        self.fill_rect(0, self.h - 1, self.w, self.h, BLOCKED)
        self.fill_rect(0, 0, 1, self.h, BLOCKED)
        self.fill_rect(self.w - 1, 0, self.w, self.h, BLOCKED)

    def components(self):
        """Labels the 4-connected components of free space. Returns (labels, sizes), where
        labels[i] is -1 for blocked cells and sizes[k] is the size of component k."""
        w, h, cells = self.w, self.h, self.cells
        labels = [-1] * (w * h)
        sizes = []
        for start in range(w * h):
            if cells[start] != FREE or labels[start] != -1:
                continue
            k = len(sizes)
            labels[start] = k
            stack = [start]
            n = 0
            while stack:
                i = stack.pop()
                n += 1
                x = i % w
                for j in (i - w, i + w, i - 1 if x > 0 else -1, i + 1 if x < w - 1 else -1):
                    if 0 <= j < w * h and cells[j] == FREE and labels[j] == -1:
                        labels[j] = k
                        stack.append(j)
            sizes.append(n)
        return labels, sizes

    def to_moving_ai(self):
        lines = ["type octile", "height %d" % self.h, "width %d" % self.w, "map"]
        table = bytes.maketrans(bytes([FREE, BLOCKED]), b".@")
        for y in range(self.h):
            lines.append(bytes(self.cells[y * self.w:(y + 1) * self.w]).translate(table).decode())
        return "\n".join(lines) + "\n"


def ensure_connected(grid, rng, min_pocket=100, log=None):
    """Makes the free space one 4-connected component: pockets smaller than min_pocket cells are
    filled, larger ones are joined to the main component by a 1-2 cell wide tunnel along a
    shortest 4-connected path through the obstacles."""
    w, h = grid.w, grid.h
    while True:
        labels, sizes = grid.components()
        if len(sizes) <= 1:
            return
        main = max(range(len(sizes)), key=lambda k: sizes[k])
        pocket = next(k for k in range(len(sizes)) if k != main)
        members = [i for i, lab in enumerate(labels) if lab == pocket]
        if sizes[pocket] < min_pocket:
            for i in members:
                grid.cells[i] = BLOCKED
            if log:
                log("filled pocket of %d cells" % sizes[pocket])
            continue
        # Multi-source BFS from the pocket, through anything except the outer border.
        parent = {i: -1 for i in members}
        queue = deque(members)
        target = -1
        while queue and target < 0:
            i = queue.popleft()
            x, y = i % w, i // w
            for j, nx, ny in ((i - w, x, y - 1), (i + w, x, y + 1), (i - 1, x - 1, y),
                              (i + 1, x + 1, y)):
                if nx < 1 or ny < 1 or nx >= w - 1 or ny >= h - 1 or j in parent:
                    continue
                parent[j] = i
                if labels[j] == main:
                    target = j
                    break
                queue.append(j)
        width = rng.choice((1, 2))
        i = target
        length = 0
        while i >= 0:
            x, y = i % w, i // w
            grid.fill_rect(x, y, x + width, y + width, FREE, (1, 1, w - 1, h - 1))
            i = parent[i]
            length += 1
        if log:
            log("joined pocket of %d cells by a %d-wide tunnel of length %d"
                % (sizes[pocket], width, length))


class Region:
    """One cell of the coarse layout: a room carved inside the box [x0, x1) x [y0, y1), which is
    its layout cell shrunk by a wall margin on each side."""

    def __init__(self, col, row, x0, y0, x1, y1):
        self.col, self.row = col, row
        self.x0, self.y0, self.x1, self.y1 = x0, y0, x1, y1

    @property
    def box(self):
        return (self.x0, self.y0, self.x1, self.y1)


def make_quickstart(width, height, seed, log):
    rng = random.Random(seed)
    grid = Grid(width, height, BLOCKED)
    reserved = Grid(width, height, 0)  # 1 where obstacles must not go (corridor mouths)

    # Layout: a jittered grid of regions about 340 cells apart (3x3 on a 1024 map). Walls between
    # regions are 24-56 cells thick.
    cols = max(2, round(width / 340))
    rows = max(2, round(height / 340))
    xs = [0] + [round(i * width / cols + rng.uniform(-0.15, 0.15) * width / cols)
                for i in range(1, cols)] + [width]
    ys = [0] + [round(j * height / rows + rng.uniform(-0.15, 0.15) * height / rows)
                for j in range(1, rows)] + [height]
    regions = {}
    for j in range(rows):
        for i in range(cols):
            m = [rng.randint(12, 28) for _ in range(4)]  # left, top, right, bottom
            regions[(i, j)] = Region(i, j, xs[i] + m[0], ys[j] + m[1], xs[i + 1] - m[2],
                                     ys[j + 1] - m[3])

    # Rooms: a large base shape plus overlapping lobes, each lobe centred on an existing room
    # cell so that the room stays connected.
    for reg in regions.values():
        bw, bh = reg.x1 - reg.x0, reg.y1 - reg.y0
        cx, cy = reg.x0 + bw / 2, reg.y0 + bh / 2
        if rng.random() < 0.5:
            grid.fill_ellipse(cx, cy, bw * rng.uniform(0.35, 0.5), bh * rng.uniform(0.35, 0.5),
                              FREE, reg.box)
        else:
            rw, rh = bw * rng.uniform(0.55, 0.85), bh * rng.uniform(0.55, 0.85)
            grid.fill_rect(int(cx - rw / 2), int(cy - rh / 2), int(cx + rw / 2), int(cy + rh / 2),
                           FREE, reg.box)
        for _ in range(rng.randint(3, 6)):
            while True:
                px, py = rng.randrange(reg.x0, reg.x1), rng.randrange(reg.y0, reg.y1)
                if grid.get(px, py) == FREE:
                    break
            sw, sh = bw * rng.uniform(0.15, 0.4), bh * rng.uniform(0.15, 0.4)
            if rng.random() < 0.5:
                grid.fill_ellipse(px, py, sw, sh, FREE, reg.box)
            else:
                grid.fill_rect(int(px - sw), int(py - sh), int(px + sw), int(py + sh), FREE,
                               reg.box)

    # Room extents, before obstacles: per row the first/last free x, per column the first/last
    # free y, inside the region's box.
    for reg in regions.values():
        reg.row_span = {}
        for y in range(reg.y0, reg.y1):
            row = grid.cells[y * width + reg.x0:y * width + reg.x1]
            first = row.find(FREE)
            if first >= 0:
                reg.row_span[y] = (reg.x0 + first, reg.x0 + row.rfind(FREE))
        reg.col_span = {}
        for x in range(reg.x0, reg.x1):
            col = grid.cells[reg.y0 * width + x:reg.y1 * width + x:width]
            first = col.find(FREE)
            if first >= 0:
                reg.col_span[x] = (reg.y0 + first, reg.y0 + col.rfind(FREE))

    # Passages between neighbouring regions: a random spanning tree plus a few extra edges for
    # alternative routes. Every passage is 1-5 cells wide, most are 1-3.
    edges = []
    for j in range(rows):
        for i in range(cols):
            if i + 1 < cols:
                edges.append(((i, j), (i + 1, j)))
            if j + 1 < rows:
                edges.append(((i, j), (i, j + 1)))
    rng.shuffle(edges)
    parent = {k: k for k in regions}

    def find(k):
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    tree, extra = [], []
    for a, b in edges:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[ra] = rb
            tree.append((a, b))
        else:
            extra.append((a, b))
    passages = tree + extra[:max(1, len(extra) // 2)]
    widths = [1, 2, 2, 3, 3, 3, 4, 5]

    def carve(u0, v0, u1, v1, horizontal):
        """Frees [u0, u1] x [v0, v1] (inclusive) in passage coordinates: u runs across the wall
        being crossed, v along it. Reserves a margin around it for obstacles."""
        if u0 > u1:
            u0, u1 = u1, u0
        if horizontal:
            x0, y0, x1, y1 = u0, v0, u1, v1
        else:
            x0, y0, x1, y1 = v0, u0, v1, u1
        grid.fill_rect(x0, y0, x1 + 1, y1 + 1, FREE)
        reserved.fill_rect(x0 - 8, y0 - 8, x1 + 9, y1 + 9, 1)

    passage_log = []
    for a, b in passages:
        ra, rb = regions[a], regions[b]
        horizontal = a[1] == b[1]  # regions side by side: the passage runs in x
        w = rng.choice(widths)
        if horizontal:
            span_a, span_b = ra.row_span, rb.row_span
            near_a, far_b = ra.x1, rb.x0  # the wall between them lies in [near_a, far_b)
        else:
            span_a, span_b = ra.col_span, rb.col_span
            near_a, far_b = ra.y1, rb.y0

        def bands(span):
            return [v for v in sorted(span) if all(v + t in span for t in range(w))]

        # Keep passages away from the region corners so they cannot meet another passage.
        ok_a = [v for v in bands(span_a) if v - min(span_a) > 10 and max(span_a) - v > 10 + w]
        ok_b = [v for v in bands(span_b) if v - min(span_b) > 10 and max(span_b) - v > 10 + w]
        common = sorted(set(ok_a) & set(ok_b))
        if common and rng.random() < 0.4:
            v1 = v2 = rng.choice(common)
        else:
            v1, v2 = rng.choice(ok_a), rng.choice(ok_b)
        u_mid = rng.randint(near_a + 2, far_b - w - 2)
        for t in range(w):  # from room a to the jog, then the jog, then to room b
            carve(span_a[v1 + t][1] + 1, v1 + t, u_mid + w - 1, v1 + t, horizontal)
            carve(u_mid, v2 + t, span_b[v2 + t][0] - 1, v2 + t, horizontal)
        carve(u_mid, min(v1, v2), u_mid + w - 1, max(v1, v2) + w - 1, horizontal)
        passage_log.append((a, b, w, "straight" if v1 == v2 else "jog"))

    def clear_of_reserved(x0, y0, x1, y1):
        x0, x1 = max(x0, 0), min(x1, width)
        y0, y1 = max(y0, 0), min(y1, height)
        return all(1 not in reserved.cells[y * width + x0:y * width + x1] for y in range(y0, y1))

    features = {"partition": 0, "u_trap": 0, "dead_end": 0, "obstacle": 0}

    for key in sorted(regions):
        reg = regions[key]
        bw, bh = reg.x1 - reg.x0, reg.y1 - reg.y0

        # Partition walls spanning the room, with one or two narrow gaps (chokepoints).
        if rng.random() < 0.45:
            for _ in range(20):
                vertical = rng.random() < 0.5
                thick = rng.randint(3, 8)
                if vertical:
                    pos = reg.x0 + int(bw * rng.uniform(0.3, 0.7))
                    wall = (pos, reg.y0, pos + thick, reg.y1)
                else:
                    pos = reg.y0 + int(bh * rng.uniform(0.3, 0.7))
                    wall = (reg.x0, pos, reg.x1, pos + thick)
                if not clear_of_reserved(*wall):
                    continue
                # Gap positions where the room is open on both sides of the wall.
                if vertical:
                    along = [y for y in range(reg.y0 + 4, reg.y1 - 9)
                             if all(grid.get(pos - 1, y + t) == FREE
                                    and grid.get(pos + thick, y + t) == FREE for t in range(5))]
                else:
                    along = [x for x in range(reg.x0 + 4, reg.x1 - 9)
                             if all(grid.get(x + t, pos - 1) == FREE
                                    and grid.get(x + t, pos + thick) == FREE for t in range(5))]
                if len(along) < 20:
                    continue
                grid.fill_rect(*wall, BLOCKED)
                gaps = sorted(rng.sample(along, rng.choice((1, 1, 2))))
                if len(gaps) == 2 and gaps[1] - gaps[0] < 30:
                    gaps = gaps[:1]
                for g in gaps:
                    gw = rng.choice(widths)
                    if vertical:
                        grid.fill_rect(pos, g, pos + thick, g + gw, FREE)
                        reserved.fill_rect(pos - 8, g - 8, pos + thick + 8, g + gw + 8, 1)
                    else:
                        grid.fill_rect(g, pos, g + gw, pos + thick, FREE)
                        reserved.fill_rect(g - 8, pos - 8, g + gw + 8, pos + thick + 8, 1)
                features["partition"] += 1
                break

        # U-shaped traps: three walls around a pocket, open on one side.
        for _ in range(rng.randint(1, 3)):
            for _attempt in range(30):
                uw, ud = rng.randint(30, min(110, bw - 10)), rng.randint(30, min(110, bh - 10))
                t = rng.randint(3, 6)
                opening = rng.choice("NESW")
                if opening in "EW":
                    uw, ud = ud, uw
                x0 = rng.randint(reg.x0 + 2, max(reg.x0 + 2, reg.x1 - uw - 2))
                y0 = rng.randint(reg.y0 + 2, max(reg.y0 + 2, reg.y1 - ud - 2))
                x1, y1 = x0 + uw, y0 + ud
                if x1 > reg.x1 or y1 > reg.y1:
                    continue
                if grid.free_fraction(x0 - 4, y0 - 4, x1 + 4, y1 + 4) < 0.9:
                    continue
                if not clear_of_reserved(x0 - 4, y0 - 4, x1 + 4, y1 + 4):
                    continue
                walls = {
                    "N": (x0, y0, x0 + t, y1), "S": (x1 - t, y0, x1, y1),  # left / right
                    "W": (x0, y0, x1, y0 + t), "E": (x0, y1 - t, x1, y1),  # top / bottom
                }
                # The side named by `opening` stays open; the other three become walls.
                sides = {"N": ("N", "S", "E"), "S": ("N", "S", "W"), "W": ("W", "E", "S"),
                         "E": ("W", "E", "N")}[opening]
                for s in sides:
                    grid.fill_rect(*walls[s], BLOCKED)
                reserved.fill_rect(x0 - 2, y0 - 2, x1 + 2, y1 + 2, 1)
                features["u_trap"] += 1
                break

        # Dead-end corridors from the room into the surrounding wall (cul-de-sacs).
        for _ in range(rng.randint(0, 2)):
            for _attempt in range(30):
                w = rng.choice((2, 3, 4, 5, 6))
                side = rng.choice("LRTB")
                if side in "LR":
                    ys_ok = [y for y in reg.row_span if all(y + t in reg.row_span
                                                            for t in range(w))]
                    y = rng.choice(ys_ok)
                    if side == "L":
                        end = max(2, xs[key[0]] - (2 if key[0] > 0 else -3))
                        start = min(reg.row_span[y + t][0] for t in range(w))
                        rect = (end, y, start, y + w)
                    else:
                        end = min(width - 2, xs[key[0] + 1] + (2 if key[0] + 1 < cols else -3))
                        start = max(reg.row_span[y + t][1] for t in range(w)) + 1
                        rect = (start, y, end, y + w)
                else:
                    xs_ok = [x for x in reg.col_span if all(x + t in reg.col_span
                                                            for t in range(w))]
                    x = rng.choice(xs_ok)
                    if side == "T":
                        end = max(2, ys[key[1]] - (2 if key[1] > 0 else -3))
                        start = min(reg.col_span[x + t][0] for t in range(w))
                        rect = (x, end, x + w, start)
                    else:
                        end = min(height - 2, ys[key[1] + 1] + (2 if key[1] + 1 < rows else -3))
                        start = max(reg.col_span[x + t][1] for t in range(w)) + 1
                        rect = (x, start, x + w, end)
                rx0, ry0, rx1, ry1 = rect
                if rx1 - rx0 < 1 or ry1 - ry0 < 1 or max(rx1 - rx0, ry1 - ry0) < 12:
                    continue
                if not clear_of_reserved(rx0 - 6, ry0 - 6, rx1 + 6, ry1 + 6):
                    continue
                grid.fill_rect(*rect, FREE)
                reserved.fill_rect(rx0 - 6, ry0 - 6, rx1 + 6, ry1 + 6, 1)
                features["dead_end"] += 1
                break

        # Scattered obstacles: boulders, buildings and clusters of rocks.
        area = len(reg.row_span) * bw
        for _ in range(area // 3000):
            for _attempt in range(10):
                px, py = rng.randrange(reg.x0, reg.x1), rng.randrange(reg.y0, reg.y1)
                kind = rng.random()
                if kind < 0.5:
                    rx, ry = rng.uniform(2, 10), rng.uniform(2, 10)
                elif kind < 0.8:
                    rx, ry = rng.uniform(3, 14), rng.uniform(3, 14)
                else:
                    rx, ry = rng.uniform(1, 3), rng.uniform(1, 3)
                bbox = (int(px - rx) - 3, int(py - ry) - 3, int(px + rx) + 4, int(py + ry) + 4)
                if not clear_of_reserved(*bbox):
                    continue
                if kind < 0.5:
                    grid.fill_ellipse(px, py, rx, ry, BLOCKED)
                elif kind < 0.8:
                    grid.fill_rect(int(px - rx), int(py - ry), int(px + rx), int(py + ry), BLOCKED)
                else:  # a cluster of pebbles around (px, py)
                    for _ in range(rng.randint(4, 9)):
                        qx, qy = px + rng.uniform(-12, 12), py + rng.uniform(-12, 12)
                        if clear_of_reserved(int(qx) - 6, int(qy) - 6, int(qx) + 7, int(qy) + 7):
                            grid.fill_ellipse(qx, qy, rng.uniform(1, 3), rng.uniform(1, 3),
                                              BLOCKED)
                features["obstacle"] += 1
                break

    grid.block_border()
    ensure_connected(grid, rng, log=log)
    grid.block_border()

    for a, b, w, shape in passage_log:
        log("passage %s-%s: width %d, %s" % (a, b, w, shape))
    log("features: %s" % ", ".join("%s=%d" % kv for kv in sorted(features.items())))
    return grid


def make_narrow_passage(width, height, log):
    """Two empty rooms separated by a thick wall, joined by one 3-wide zig-zag corridor."""
    grid = Grid(width, height, BLOCKED)
    # The corridor is a chain of 3x3 blocks on two levels 4 rows apart, 4 columns apart, joined
    # by 1-cell links: it meanders right along one level, steps to the other level, and so on.
    # Every straight run of free cells inside it (in x, y or diagonally) is at most 7 long, and
    # the wall is far thicker than two coarse moves, so no 7- or 21-cell move sequence crosses.
    n = max(7, (width // 8) // 4 + 1)  # blocks along the corridor
    wall_thick = 4 * (n - 1) + 3
    wall_x0 = (width - wall_thick) // 2
    wall_x1 = wall_x0 + wall_thick
    grid.fill_rect(1, 1, wall_x0, height - 1, FREE)
    grid.fill_rect(wall_x1, 1, width - 1, height - 1, FREE)
    cy = height // 2 - 3
    levels = (cy, cy + 4)

    def block(i, level):
        x = wall_x0 + 4 * i
        grid.fill_rect(x, levels[level], x + 3, levels[level] + 3, FREE)

    level = 0
    block(0, level)
    for i in range(n - 1):
        x = wall_x0 + 4 * i
        grid.fill_rect(x + 3, levels[level], x + 4, levels[level] + 3, FREE)  # link to i + 1
        block(i + 1, level)
        if i + 1 < n - 1:  # step to the other level
            grid.fill_rect(x + 4, cy + 3, x + 7, cy + 4, FREE)
            level = 1 - level
            block(i + 1, level)
    grid.block_border()
    log("rooms: x in [1, %d) and [%d, %d), y in [1, %d); corridor: x in [%d, %d), y in [%d, %d)"
        % (wall_x0, wall_x1, width - 1, height - 1, wall_x0, wall_x1, cy, cy + 7))
    return grid


def preview(grid, step):
    """Downsampled ASCII view: ' ' all blocked, '.' all free, '+' mostly free, '#' mostly
    blocked."""
    out = []
    for by in range(0, grid.h, step):
        line = []
        for bx in range(0, grid.w, step):
            f = grid.free_fraction(bx, by, bx + step, by + step)
            line.append(" " if f == 0 else "." if f == 1 else "+" if f >= 0.5 else "#")
        out.append("".join(line))
    return "\n".join(out)


def write_png(grid, path, scale=1):
    """Greyscale PNG: free white, blocked black."""
    raw = bytearray()
    for y in range(grid.h):
        row = bytes(255 if c == FREE else 0 for c in grid.cells[y * grid.w:(y + 1) * grid.w])
        if scale > 1:
            row = bytes(v for v in row for _ in range(scale))
        for _ in range(scale):
            raw += b"\x00" + row

    def chunk(tag, data):
        body = tag + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    ihdr = struct.pack(">IIBBBBB", grid.w * scale, grid.h * scale, 8, 0, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9))
                + chunk(b"IEND", b""))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--kind", choices=("quickstart", "narrow_passage"), default="quickstart")
    parser.add_argument("--seed", type=int, default=20200207)
    parser.add_argument("--width", type=int, default=None,
                        help="default 1024 (quickstart) or 256 (narrow_passage)")
    parser.add_argument("--height", type=int, default=None, help="default: same as width")
    parser.add_argument("--out", required=True, help="output .map file ('-' for stdout)")
    parser.add_argument("--preview", type=int, default=0, metavar="N",
                        help="print an ASCII preview downsampled by N to stderr")
    parser.add_argument("--png", default=None, help="also render the map to this PNG file")
    parser.add_argument("--quiet", action="store_true", help="do not log what was generated")
    args = parser.parse_args()

    default_size = 1024 if args.kind == "quickstart" else 256
    width = args.width or default_size
    height = args.height or width
    min_size = 256 if args.kind == "quickstart" else 64
    if width < min_size or height < min_size:
        parser.error("--width and --height must be at least %d for --kind %s"
                     % (min_size, args.kind))

    def log(msg):
        if not args.quiet:
            print("make_quickstart_map: " + msg, file=sys.stderr)

    if args.kind == "quickstart":
        grid = make_quickstart(width, height, args.seed, log)
    else:
        grid = make_narrow_passage(width, height, log)

    _, sizes = grid.components()
    assert len(sizes) == 1, "free space is not connected"
    text = grid.to_moving_ai()
    if args.out == "-":
        sys.stdout.write(text)
    else:
        with open(args.out, "w", newline="\n") as f:
            f.write(text)
    log("wrote %s: %dx%d, %.1f%% free, one connected component"
        % (args.out, width, height, 100.0 * sizes[0] / (width * height)))
    if args.preview:
        print(preview(grid, args.preview), file=sys.stderr)
    if args.png:
        write_png(grid, args.png)


if __name__ == "__main__":
    main()
