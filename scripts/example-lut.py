#!/usr/bin/env python3
"""Writes presets/luts/teal-orange.cube, lookdev's example creative LUT (a look's
grading.lut_file): display-encoded sRGB in and out, 17 points per axis, red fastest.
A gentle S-curve, shadows pushed to teal and highlights to orange, saturation eased
back 10 %. Run from the repository root: python3 scripts/example-lut.py"""

N = 17


def s_curve(x):
    """Smoothstep blended 45 % into the identity: more contrast, 0 and 1 kept."""
    return x + 0.45 * (x * x * (3 - 2 * x) - x)


def clamp01(x):
    return min(1.0, max(0.0, x))


lines = [
    '# lookdev example creative LUT "teal and orange": display-encoded sRGB in and out (a look\'s',
    "# grading.lut_file slot, applied after grading). A gentle S-curve, shadows pushed to teal and",
    "# highlights to orange, saturation eased back 10 %; written by scripts/example-lut.py.",
    'TITLE "teal and orange"',
    f"LUT_3D_SIZE {N}",
    "DOMAIN_MIN 0.0 0.0 0.0",
    "DOMAIN_MAX 1.0 1.0 1.0",
]
for bi in range(N):
    for gi in range(N):
        for ri in range(N):
            r, g, b = ri / (N - 1), gi / (N - 1), bi / (N - 1)
            luma = 0.2126 * r + 0.7152 * g + 0.0722 * b
            r, g, b = (luma + 0.9 * (c - luma) for c in (r, g, b))
            shadow, highlight = (1 - luma) ** 2 * 0.06, luma**2 * 0.06
            r, g, b = r - shadow + highlight, g + 0.4 * shadow + 0.35 * highlight, b + shadow - highlight
            r, g, b = (clamp01(s_curve(clamp01(c))) for c in (r, g, b))
            lines.append(f"{r:.6f} {g:.6f} {b:.6f}")
with open("presets/luts/teal-orange.cube", "w") as f:
    f.write("\n".join(lines) + "\n")
