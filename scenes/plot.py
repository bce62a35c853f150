"""The ladder's plot: each EEVEE set-up's error against Cycles over its render time, Cycles'
own time marked, drawn into an 8-bit image with ``picture``'s glyphs (no plotting library in
Blender's Python)."""

import numpy as np

from . import picture

SIZE = (300, 920)  # height, width
MARGIN = {"left": 52, "right": 440, "top": 28, "bottom": 40}  # the legend right of the axes
POINT = 4  # half the side of a point's square
INK, GRID, SETUP, CYCLES, NOISE = (0, 0, 0), (225, 225, 225), (30, 70, 200), (200, 40, 30), (150, 150, 150)


def nice_step(span, ticks=5):
    """The 1, 2 or 5 times a power of ten that cuts ``span`` into about ``ticks`` steps."""
    raw = span / ticks
    power = 10.0 ** np.floor(np.log10(raw))
    return next(m * power for m in (1.0, 2.0, 5.0, 10.0) if m * power >= raw)


class Axes:
    """Seconds along x from 0, error along y from 0, each to a nice step above the largest value."""

    def __init__(self, max_seconds, max_error):
        self.x_step = nice_step(max_seconds)
        self.y_step = nice_step(max_error)
        self.x_max = self.x_step * np.ceil(max_seconds * 1.05 / self.x_step)
        self.y_max = self.y_step * np.ceil(max_error * 1.05 / self.y_step)
        height, width = SIZE
        self.left, self.right = MARGIN["left"], width - MARGIN["right"]
        self.top, self.bottom = MARGIN["top"], height - MARGIN["bottom"]

    def pixel(self, seconds, error):
        """(row, column) of a value."""
        column = self.left + seconds / self.x_max * (self.right - self.left)
        row = self.bottom - error / self.y_max * (self.bottom - self.top)
        return int(round(row)), int(round(column))


def axes_for(ladder):
    return Axes(max([ladder["cycles_seconds"]] + [row["seconds"] for row in ladder["rungs"]]),
                max([row["block_mean"] for row in ladder["rungs"]] + [ladder.get("block_noise") or 0.0]))


def ladder_plot(ladder):
    """The statistics' "ladder" entry (rungs with seconds and block_mean, cycles_seconds,
    block_noise) as an image: a square per set-up numbered as in the legend, Cycles at its
    time and no error, the reference's noise floor as a grey line."""
    axes = axes_for(ladder)
    image = np.full(SIZE + (3,), 255, dtype=np.uint8)
    for k in range(int(round(axes.y_max / axes.y_step)) + 1):
        row, _ = axes.pixel(0.0, k * axes.y_step)
        image[row, axes.left:axes.right] = GRID
        label = f"{100 * k * axes.y_step:g}%"
        picture.draw_text(image, label, axes.left - 6 - picture.text_width(label), row - 5)
    for k in range(int(round(axes.x_max / axes.x_step)) + 1):
        _, column = axes.pixel(k * axes.x_step, 0.0)
        image[axes.top:axes.bottom, column] = GRID
        label = f"{k * axes.x_step:g}"
        picture.draw_text(image, label, column - picture.text_width(label) // 2, axes.bottom + 6)
    image[axes.top:axes.bottom + 1, axes.left] = INK
    image[axes.bottom, axes.left:axes.right + 1] = INK
    picture.draw_text(image, "render seconds", (axes.left + axes.right - picture.text_width("render seconds")) // 2,
                      axes.bottom + 22)
    picture.draw_text(image, "error against Cycles, per 8 x 8 block", axes.left, 8)
    if ladder.get("block_noise"):
        row, _ = axes.pixel(0.0, ladder["block_noise"])
        image[row, axes.left:axes.right:4] = NOISE
        picture.draw_text(image, "noise", axes.right - picture.text_width("noise"), row - 12, colour=NOISE)
    points = [(str(number), f"{row['setup']}: {100 * row['block_mean']:.1f}%, {row['seconds']:.0f} s",
               row["seconds"], row["block_mean"], SETUP) for number, row in enumerate(ladder["rungs"], start=1)]
    points.append(("C", f"Cycles {ladder['cycles_samples']} samples, {ladder['cycles_seconds']:.0f} s",
                   ladder["cycles_seconds"], 0.0, CYCLES))
    for line, (mark, legend, seconds, error, colour) in enumerate(points):
        row, column = axes.pixel(seconds, error)
        image[max(row - POINT, 0):row + POINT + 1, max(column - POINT, 0):column + POINT + 1] = colour
        picture.draw_text(image, mark, column + 2 * POINT, row - 14, colour=colour)
        picture.draw_text(image, f"{mark} {legend}", axes.right + 24, axes.top + 18 * line, colour=colour)
    return image
