"""Render a comparison's report.html in headless Chromium as a reader's 1400 px window shows it.

    python scripts/report_screenshot.py results/report.html --out shots/

Writes ``page.png`` (the whole page, blank bottom trimmed) and ``tile_01.png`` … (the page
cut into screens of ``--screen`` px), and prints the page's height and the tiles. Needs a
Chromium (Debian's ``chromium`` package: ``/usr/bin/chromium``; or ``$CHROMIUM``); it is
started headless, sandbox and network off, with a fresh profile.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

#: Chromium's flags for a quiet offline start (no sync, no update checks, no GPU).
FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
)


def chromium() -> str:
    """The Chromium to use: ``$CHROMIUM``, else the first found on the PATH."""
    names = [os.environ.get("CHROMIUM", ""), "chromium", "chromium-browser", "google-chrome"]
    for name in names:
        if name and (path := shutil.which(name)):
            return path
    raise SystemExit(
        "report_screenshot: error: no Chromium found (apt-get install chromium, or set CHROMIUM)"
    )


def screenshot(page: Path, out: Path, width: int, height: int) -> Path:
    """A screenshot of ``page`` in a window ``width`` × ``height`` px."""
    shot = out / "page.png"
    with tempfile.TemporaryDirectory() as profile:
        cmd = [chromium(), *FLAGS, f"--user-data-dir={profile}", f"--window-size={width},{height}",
               f"--screenshot={shot}", page.resolve().as_uri()]  # fmt: skip
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    if done.returncode != 0 or not shot.exists():
        raise SystemExit(f"report_screenshot: error: chromium failed: {done.stderr[-500:]}")
    return shot


def trim_and_tile(shot: Path, screen: int) -> list[Path]:
    """Trim the blank rows under the page, then cut it into screens of ``screen`` px."""
    import numpy as np
    from PIL import Image

    image = Image.open(shot).convert("RGB")
    pixels = np.asarray(image)
    inked = np.flatnonzero((pixels < 250).any(axis=(1, 2)))
    bottom = int(inked[-1]) + 20 if inked.size else image.height
    image = image.crop((0, 0, image.width, min(bottom, image.height)))
    image.save(shot)
    tiles = []
    for k, top in enumerate(range(0, image.height, screen), 1):
        tile = shot.with_name(f"tile_{k:02d}.png")
        image.crop((0, top, image.width, min(top + screen, image.height))).save(tile)
        tiles.append(tile)
    return tiles


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("report", type=Path, help="report.html of unsprung compare")
    ap.add_argument("--out", type=Path, default=Path("shots"), help="where the PNGs go")
    ap.add_argument("--width", type=int, default=1400, help="window width, px (default 1400)")
    ap.add_argument("--height", type=int, default=40000,
                    help="window height, px: taller than the page (default 40000)")  # fmt: skip
    ap.add_argument("--screen", type=int, default=900, help="tile height, px (default 900)")
    args = ap.parse_args(argv)
    if not args.report.is_file():
        raise SystemExit(f"report_screenshot: error: {args.report}: no such file")
    args.out.mkdir(parents=True, exist_ok=True)
    shot = screenshot(args.report, args.out, args.width, args.height)
    tiles = trim_and_tile(shot, args.screen)
    from PIL import Image

    height = Image.open(shot).height
    if height >= args.height - 20:
        print(f"warning: the page fills the {args.height} px window: pass a larger --height")
    print(f"{args.report}: {args.width} × {height} px, {len(tiles)} screens of {args.screen} px")
    print(f"wrote {shot} and {tiles[0].name} … {tiles[-1].name} in {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
