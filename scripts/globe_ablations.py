#!/usr/bin/env python3
"""Ablation variants of shaders/globe.glsl for the GPU device (issue 12: where the globe's time goes).

Each variant does one part of the globe walk twice (its second result kept where the compiler
cannot drop it, the picture unchanged) or, for `nofinish`, leaves the hit's finishing out (timing
only: its hits' depths and places within the cell are wrong). The extra time of a variant over the embedded shader, measured as
globe/flat within one `bench views` run, is that part's share of the frame.

    scripts/globe_ablations.py OUTDIR [VARIANT...]    # OUTDIR/VARIANT/globe.glsl (default: all)
    # then on the device (carry .device, .gl and OUTDIR):
    scripts/device_globe.sh --variants 2 OUTDIR/*

Variants: entry2 (the entry cell's search over the whole grid), cones2 (a step's cone crossings),
meridian2 (a step's meridian crossing), shell2 (a step's shell interval), a0search2 (the box hit's
level-0 cell search), lod2 (the LOD rule's corner projection), nofinish (no shell polish, shell
height or grid point at the hit). A variant whose text no longer matches globe.glsl is an error:
edit its pattern here.
"""
import os
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")

VARIANTS = {
    "entry2": [(
        "  ivec2 c0 = ivec2(findColF(R, float(tp), 0, W.x), findRowF(R, float(tp), 0, W.y));\n",
        "  ivec2 c0 = ivec2(findColF(R, float(tp), 0, W.x), findRowF(R, float(tp), 0, W.y));\n"
        "  c0 = min(c0, ivec2(findColF(R, float(tp) * 1.0000001, 0, W.x), findRowF(R, float(tp) * 1.0000001, 0, W.y)) + 1000000);\n",
    )],
    "cones2": [(
        "    if (newN) tn = crossConeF(R, north, t);\n    if (newS) ts = crossConeF(R, south, t);\n",
        "    if (newN) tn = min(crossConeF(R, north, t), crossConeF(R, north, t * 1.0000001) + 1e30);\n"
        "    if (newS) ts = min(crossConeF(R, south, t), crossConeF(R, south, t * 1.0000001) + 1e30);\n",
    )],
    "meridian2": [(
        "    if (newX) tx = crossMeridianF(R, eastward ? east : west, t);\n",
        "    if (newX) tx = min(crossMeridianF(R, eastward ? east : west, t),\n"
        "                       crossMeridianF(R, eastward ? east : west, t * 1.0000001) + 1e30);\n",
    )],
    "shell2": [(
        "    double s0, s1;\n    if (h > -1e37 && shellIntervalF(R, h, s0, s1) &&",
        "    double s0, s1, s0b = 0.0, s1b = 0.0;\n    bool okb = shellIntervalF(R, h + 1e-3, s0b, s1b);\n"
        "    if (h > -1e37 && shellIntervalF(R, h, s0, s1) && (s1 = max(s1, s1b - 1e30)) > -1e38 &&",
    )],
    "a0search2": [(
        "      ivec2 a0 = l > 0 ? ivec2(findColF(R, thF, west, east), findRowF(R, thF, north, south)) : c;\n",
        "      ivec2 a0 = l > 0 ? ivec2(findColF(R, thF, west, east), findRowF(R, thF, north, south)) : c;\n"
        "      if (l > 0) a0 = min(a0, ivec2(findColF(R, thF * 1.0000001, west, east), findRowF(R, thF * 1.0000001, north, south)) + 1000000);\n",
    )],
    "lod2": [(
        "  area = globeFaceArea(col0, row0, hM);\n  return area > lodThreshold(l);",
        "  area = globeFaceArea(col0, row0, hM);\n  area = max(area, globeFaceArea(col0, row0, hM + 1e-3) - 1e30);\n"
        "  return area > lodThreshold(l);",
    )],
    "nofinish": [
        ("      if (s0 >= t) th = polishShell(d, double(h), th);", "      // ablation: no polish"),
        ("        q = globeGridPointIn(ph, a0, s0 >= t ? h : float(shellHeight(ph, double(h))));  // on the top: h",
         "        q = vec3(vec2(a0 - u_camBase) + 0.5, h);  // ablation: no grid point"),
    ],
}


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) >= 2 else 2
    out, names = argv[1], argv[2:] or list(VARIANTS)
    src = open(os.path.join(ROOT, "shaders", "globe.glsl")).read()
    for name in names:
        if name not in VARIANTS:
            print(f"globe_ablations.py: unknown variant '{name}' (valid: {', '.join(VARIANTS)})", file=sys.stderr)
            return 2
        text = src
        for old, new in VARIANTS[name]:
            if text.count(old) != 1:
                print(f"globe_ablations.py: {name}: its pattern is not in shaders/globe.glsl once; edit it here:\n{old}",
                      file=sys.stderr)
                return 1
            text = text.replace(old, new)
        os.makedirs(os.path.join(out, name), exist_ok=True)
        with open(os.path.join(out, name, "globe.glsl"), "w") as f:
            f.write(text)
        print(os.path.join(out, name, "globe.glsl"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
