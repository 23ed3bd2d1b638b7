"""``unsprung cache``: where the road cache is, how large, and clearing it."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "cache",
        help="the on-disk cache of road grids and tyre surfaces: info or clear",
        description="Road grids and wheel-centre surfaces are cached under $UNSPRUNG_CACHE_DIR "
        "(default ~/.cache/unsprung), at most $UNSPRUNG_CACHE_MAX_MB (default 2000 MB: the least "
        "recently used entries go first); every entry is rebuilt on demand, so clearing only "
        "costs time on the next run.",
    )
    p.add_argument("action", choices=("info", "clear"), help="show the cache, or delete it")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from unsprung.road import cache

    if args.action == "clear":
        count, size = cache.clear()
        print(f"removed {count} entries ({size / 1e6:.1f} MB) from {cache.cache_dir()}")
        return 0
    found = cache.entries()
    size = sum(p.stat().st_size for p in found)
    print(
        f"{cache.cache_dir()}: {len(found)} entries, {size / 1e6:.1f} MB"
        f" (bound {cache.max_bytes() / 1e6:g} MB, ${cache.MAX_ENV_VAR}; least recently used"
        " entries go first)"
    )
    return 0
