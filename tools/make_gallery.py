#!/usr/bin/env python
"""Copy the README gallery out of an `evvt reproduce all` folder.

    evvt reproduce all --out out
    python tools/make_gallery.py out docs/gallery

Writes docs/gallery/frame.png (the middle frame of out/animation.mp4), fig6.png
(sim-study, Fig. 6), table6.png and oil.png (bench study): every image is made by the
project's own commands.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path


def main(src="out", dst="docs/gallery") -> int:
    import imageio.v2 as iio

    src, dst = Path(src), Path(dst)
    dst.mkdir(parents=True, exist_ok=True)
    video = src / "animation.mp4"
    reader = iio.get_reader(video)
    n = reader.count_frames()
    frame = reader.get_data(n // 2)
    reader.close()
    tmp = dst / "frame.png.tmp.png"
    iio.imwrite(tmp, frame)
    tmp.replace(dst / "frame.png")
    for rel in ("sim-study/fig6.png", "bench/table6.png", "bench/oil.png"):
        s = src / rel
        t = dst / s.name
        shutil.copyfile(s, t.with_suffix(".tmp"))
        t.with_suffix(".tmp").replace(t)
    print(f"wrote {dst}: frame.png (frame {n // 2} of {n}), fig6.png, table6.png, oil.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
