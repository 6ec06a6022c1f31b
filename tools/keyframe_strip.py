#!/usr/bin/env python3
"""A strip of keyframes from a folder of recorded frames (ganglion-hexapod learn/walk --frames DIR).

    tools/keyframe_strip.py FRAMES_DIR OUT.png [--first N] [--count K] [--step S] [--fps F] [--title TEXT]

Takes K frames, S frames apart, from frame N on (frame_000000.png, ... at F frames per simulated second, 30 by
default), and writes them side by side with their simulated time under each. Needs numpy and matplotlib
(Debian: python3-numpy, python3-matplotlib).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("frames")
    parser.add_argument("out")
    parser.add_argument("--first", type=int, default=0)
    parser.add_argument("--count", type=int, default=6)
    parser.add_argument("--step", type=int, default=4)
    parser.add_argument("--fps", type=float, default=30.0)
    parser.add_argument("--title", default="")
    args = parser.parse_args(argv)
    if args.count < 1 or args.step < 1 or args.first < 0 or args.fps <= 0:
        parser.error("--count and --step must be >= 1, --first >= 0, --fps > 0")
    paths = [os.path.join(args.frames, "frame_%06d.png" % (args.first + k * args.step)) for k in range(args.count)]
    missing = [p for p in paths if not os.path.isfile(p)]
    if missing:
        print("keyframe_strip: no frame %s (the folder has %d frames)" %
              (missing[0], len([f for f in os.listdir(args.frames) if f.startswith("frame_")])), file=sys.stderr)
        return 1
    fig, axes = plt.subplots(1, args.count, figsize=(2.6 * args.count, 2.4), squeeze=False)
    for ax, path, k in zip(axes[0], paths, range(args.count)):
        ax.imshow(mpimg.imread(path))
        ax.set_axis_off()
        ax.set_title("t = %.2f s" % ((args.first + k * args.step) / args.fps), fontsize=9)
    if args.title:
        fig.suptitle(args.title, fontsize=10)
    fig.tight_layout()
    fig.savefig(args.out, dpi=100, bbox_inches="tight")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
