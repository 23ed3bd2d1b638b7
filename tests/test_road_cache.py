"""The on-disk road cache: hits, content addressing, corrupt entries, unwritable directory."""

import numpy as np
import pytest

from unsprung.road import build, cache, load_road, parse_spec

SPEC = {
    "name": "cached",
    "description": "cache test",
    "length_m": 10.0,
    "width_m": 2.0,
    "seed": 4,
    "lead_in_m": 2.0,
    "taper_m": 1.0,
    "run_out_m": 2.0,
    "surface": {"roughness": {"A_m3": 5e-6, "n": 2.0}},
}


@pytest.fixture()
def cache_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("UNSPRUNG_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path / "cache" / "roads"


def _spec(**changes):
    return parse_spec({**SPEC, **changes}, "cached")


def _no_generation(monkeypatch):
    def fail(*args, **kwargs):
        raise AssertionError("the generator ran although the grid is cached")

    monkeypatch.setattr(build, "generate_heights", fail)


def test_second_load_is_served_from_the_cache(cache_dir, monkeypatch):
    first = build.build_road(_spec())
    assert not first.from_cache
    entry = cache.path_of(first.key)
    assert entry.is_file() and entry.parent == cache_dir
    _no_generation(monkeypatch)
    second = build.build_road(_spec())
    assert second.from_cache and second.key == first.key
    assert np.array_equal(second.z, first.z)


def test_key_follows_the_content(cache_dir):
    a = build.build_road(_spec())
    b = build.build_road(_spec(seed=5))
    c = build.build_road(_spec(description="another description"))  # not part of the grid
    assert a.key != b.key and a.key == c.key and c.from_cache


@pytest.mark.parametrize("damage", ["truncate", "garbage", "flip"])
def test_corrupt_entry_is_regenerated(cache_dir, damage):
    road = build.build_road(_spec())
    entry = cache.path_of(road.key)
    raw = entry.read_bytes()
    if damage == "truncate":
        entry.write_bytes(raw[: len(raw) // 2])
    elif damage == "garbage":
        entry.write_bytes(b"not a zip file at all")
    else:  # one flipped byte inside the array data: caught by the stored SHA-256
        i = len(raw) // 2
        entry.write_bytes(raw[:i] + bytes([raw[i] ^ 0xFF]) + raw[i + 1 :])
    again = build.build_road(_spec())
    assert not again.from_cache
    assert np.array_equal(again.z, road.z)
    assert build.build_road(_spec()).from_cache  # rewritten whole


def test_envelope_is_cached_too(cache_dir, monkeypatch):
    road = build.build_road(_spec())
    env = road.envelope(0.3)
    key = cache.digest("envelope", road.key, "0.3", "0")
    assert cache.path_of(key).is_file()
    from unsprung.road import surface

    def fail(*args, **kwargs):
        raise AssertionError("envelope recomputed although cached")

    monkeypatch.setattr(surface, "sphere_envelope", fail)
    fresh = build.build_road(_spec())
    assert np.array_equal(fresh.envelope(0.3), env)


def test_unwritable_cache_is_skipped(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("a file where the cache directory should be")
    monkeypatch.setenv("UNSPRUNG_CACHE_DIR", str(blocker))
    road = build.build_road(_spec())
    assert not road.from_cache and road.z.shape == (101, 801)
    assert road.envelope(0.3).shape == road.z.shape


def test_bundled_road_uses_the_cache(cache_dir, monkeypatch):
    first = load_road("qc_bump")
    _no_generation(monkeypatch)
    assert load_road("qc_bump").from_cache and first.key


def test_cache_command_reports_and_clears_only_its_entries(cache_dir, capsys):
    from unsprung.cli import main

    load_road("qc_bump")  # writes at least one entry
    assert main(["cache", "info"]) == 0
    out = capsys.readouterr().out
    count = int(out.split(": ")[1].split()[0])
    assert count >= 1 and str(cache.cache_dir()) in out
    keep = cache.cache_dir() / "notes.txt"  # not an entry: left alone
    keep.write_text("mine")
    assert main(["cache", "clear"]) == 0
    assert f"removed {count} entries" in capsys.readouterr().out
    assert cache.entries() == [] and keep.read_text() == "mine"


def test_the_cache_keeps_within_its_bound_dropping_the_least_recently_used(cache_dir, monkeypatch):
    # five 0.8 MB entries under a 3 MB bound: after each write the least recently used go
    # until the rest fit, the one just written always stays, and one read keeps an old
    # entry over a newer one nobody read (its use, not its age, counts)
    import os

    monkeypatch.setenv("UNSPRUNG_CACHE_MAX_MB", "3")
    arrays = {f"k{i}": np.full(100_000, float(i)) for i in range(5)}  # 0.8 MB each
    for i, (key, a) in enumerate(list(arrays.items())[:3]):
        assert cache.store(key, a)
        os.utime(cache.path_of(key), (1000.0 + i, 1000.0 + i))  # distinct ages, oldest k0
    assert cache.load("k0", (100_000,)) is not None  # k0 used now: k1 is the oldest
    assert cache.store("k3", arrays["k3"])
    left = {p.stem for p in cache.entries()}
    assert left == {"k0", "k2", "k3"}
    assert sum(p.stat().st_size for p in cache.entries()) <= 3e6
    monkeypatch.setenv("UNSPRUNG_CACHE_MAX_MB", "0.5")  # below one entry: only the new one
    assert cache.store("k4", arrays["k4"])
    assert {p.stem for p in cache.entries()} == {"k4"}


@pytest.mark.parametrize("value", ["0", "-1", "lots", "inf"])
def test_a_bad_cache_bound_is_one_line_naming_the_variable(cache_dir, monkeypatch, value):
    from unsprung.errors import InputError

    monkeypatch.setenv("UNSPRUNG_CACHE_MAX_MB", value)
    with pytest.raises(InputError, match="UNSPRUNG_CACHE_MAX_MB"):
        cache.max_bytes()
