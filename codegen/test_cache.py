"""Regeneration with nothing changed reuses the cached generation, byte for byte; a bad entry never
reaches the output."""
import json
from pathlib import Path

import pytest

from tririse.cli import main
from tririse.codegen import cache, generate
from tririse.core.paths import DEFAULT_PARAMS


@pytest.fixture
def cache_home(tmp_path, monkeypatch):
    monkeypatch.setenv("TRIRISE_CACHE", str(tmp_path / "cache"))
    return tmp_path / "cache"


@pytest.fixture
def stored(cache_home, generated, paper_vehicle):
    """The paper generation stored in an empty cache; returns its entry's path."""
    digest = cache.key(paper_vehicle.vector())
    cache.store(digest, generated)
    return cache.entry(digest)


def test_unchanged_regeneration_reuses_the_cache_and_is_identical(tmp_path, cache_home, capsys):
    a, b, c = tmp_path / "a", tmp_path / "b", tmp_path / "c"
    assert main(["generate", "--out", str(a)]) == 0
    assert "derived from" in capsys.readouterr().out
    assert main(["generate", "--out", str(b)]) == 0
    assert "unchanged: wrote the cached generation" in capsys.readouterr().out
    assert main(["generate", "--out", str(c), "--no-cache"]) == 0
    assert "derived from" in capsys.readouterr().out
    for name in ("tricopter.h", "tricopter.c", "CMakeLists.txt", "derivation.md"):
        assert (a / name).read_bytes() == (b / name).read_bytes() == (c / name).read_bytes()
    assert sorted(p.name.startswith("errata-") for p in cache_home.iterdir()) == [False, True]


def test_the_cache_lives_in_the_users_cache_directory(tmp_path, monkeypatch):
    monkeypatch.delenv("TRIRISE_CACHE", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache.cache_dir() == tmp_path / "xdg" / "tririse"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert cache.cache_dir() == tmp_path / "home" / ".cache" / "tririse"


def test_the_key_follows_parameters_and_sources(tmp_path, paper_vehicle):
    base = cache.key(paper_vehicle.vector())
    assert cache.key([*paper_vehicle.vector()[:-1], 0.02]) != base
    src = tmp_path / "derive"
    src.mkdir()
    (src / "extra.py").write_text("x = 1\n")
    with_extra = cache.key(paper_vehicle.vector(), sources=[*cache._sources(), src])
    (src / "extra.py").write_text("x = 2\n")
    assert len({base, with_extra, cache.key(paper_vehicle.vector(), sources=[*cache._sources(), src])}) == 3


def _edit_one_byte(data):
    data["files"]["tricopter.c"] = data["files"]["tricopter.c"].replace("p->m = TRI_C(0.5)", "p->m = TRI_C(0.6)")


def _escape(data):
    data["files"]["../x.c"] = data["files"].pop("tricopter.c")
    data["sha256"]["../x.c"] = data["sha256"].pop("tricopter.c")


@pytest.mark.parametrize("corrupt, reason", [
    (_edit_one_byte, "tricopter.c does not match its sha256"),
    (lambda d: d.update(files={}), "are not"),
    (lambda d: d.clear(), "unknown schema"),
    (_escape, "are not"),
    (lambda d: d.update(key="0" * 64), "another key"),
    (lambda d: d.update(stats=[["tri_x", "many", 1]]), "malformed statistics"),
])
def test_a_bad_entry_is_ignored_with_a_warning_and_regenerated(tmp_path, stored, corrupt, reason, capsys, generated):
    data = json.loads(stored.read_text())
    corrupt(data)
    stored.write_text(json.dumps(data))
    out = tmp_path / "out"
    assert main(["generate", "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert "ignoring the cache entry" in captured.err and reason in captured.err
    assert "derived from" in captured.out
    assert {p.name for p in out.iterdir()} == {*generated.files, ".tririse-manifest.json"}
    assert all((out / n).read_text() == t for n, t in generated.files.items())
    assert not (tmp_path / "x.c").exists()
    assert cache.load(stored.stem) is not None  # the entry was replaced by a good one


def test_an_entry_that_is_not_json_is_ignored(tmp_path, stored, capsys):
    stored.write_text("{not json")
    assert cache.load(stored.stem, warn=lambda m: print(m)) is None
    assert "ignoring the cache entry" in capsys.readouterr().out


def test_check_uses_the_cache(tmp_path, stored, capsys, monkeypatch):
    from tririse.codegen import generate

    out = tmp_path / "out"
    assert main(["generate", "--out", str(out)]) == 0
    monkeypatch.setattr(generate, "generate", lambda *a, **k: pytest.fail("check derived although cached"))
    assert main(["check", "--generated", str(out)]) == 0
    assert "up to date" in capsys.readouterr().out


def test_the_key_covers_every_package_whose_tables_are_rendered():
    """The airframe's tables (fields, relations, codes) and C fragments are rendered into generated/: a change
    there must miss the cache (it once did not, and `tririse generate` kept a stale rule on thrust_range)."""
    from tririse.airframes.tricopter import tables
    from tririse.core import layout

    # by file: a strict editable install links each file into a tree of its own (setup.py)
    covered = {f.resolve() for folder in cache._sources() for f in Path(str(folder)).rglob("*")}
    assert Path(layout.__file__).resolve() in covered and Path(tables.__file__).resolve() in covered
    assert Path(generate.__file__).resolve() in covered
    assert (Path(tables.__file__).parent / "templates" / "allocation.in.c").resolve() in covered


def test_a_new_vehicle_reuses_the_cached_errata_table_and_generates_the_same_text(tmp_path, cache_home,
                                                                                   monkeypatch, capsys):
    """The errata table depends on the sources alone: after one generation, another vehicle derives its
    model but does not check the paper again, and its files are those of a generation without cache."""
    from tririse.derive import errata

    heavy = tmp_path / "heavy.toml"
    heavy.write_text(DEFAULT_PARAMS.read_text().replace("m = 0.5 ", "m = 0.6 "))
    assert main(["generate", "--out", str(tmp_path / "paper")]) == 0
    assert main(["generate", "--no-cache", "--params", str(heavy), "--out", str(tmp_path / "fresh")]) == 0
    table = errata.table
    monkeypatch.setattr(errata, "table", lambda: pytest.fail("the errata table was checked again"))
    assert main(["generate", "--params", str(heavy), "--out", str(tmp_path / "cached")]) == 0
    for name in ("tricopter.h", "tricopter.c", "derivation.md"):
        assert (tmp_path / "fresh" / name).read_bytes() == (tmp_path / "cached" / name).read_bytes()
    entry = next(cache_home.glob("errata-*.json"))
    data = json.loads(entry.read_text())
    data["rows"][0]["status"] = "reproduced" if data["rows"][0]["status"] != "reproduced" else "differs"
    entry.write_text(json.dumps(data))
    monkeypatch.setattr(errata, "table", table)
    capsys.readouterr()
    assert cache.errata_rows(warn=print)() == errata.table()
    assert "ignoring the cache entry" in capsys.readouterr().out


def test_the_table_evaluated_beside_the_derivation_is_the_same_and_a_failure_raises_here():
    table = [{"eq": "1", "status": "reproduced"}]
    assert cache._evaluated_beside(lambda: table)() == table

    def failing():
        raise ValueError("a check that cannot be decided")

    with pytest.raises(ValueError, match="cannot be decided"):
        cache._evaluated_beside(failing)()


@pytest.mark.parametrize("kind", ["fifo", "folder"])
def test_a_fifo_or_folder_in_place_of_an_entry_is_reported_at_once_and_replaced(tmp_path, stored, capsys, kind):
    """A FIFO would block a plain open forever; the entry is refused at once by its kind, and replaced."""
    import os
    import time

    stored.unlink()
    os.mkfifo(stored) if kind == "fifo" else stored.mkdir()
    t0 = time.perf_counter()
    assert cache.load(stored.stem, warn=print) is None
    assert time.perf_counter() - t0 < 1.0
    assert "is a FIFO (named pipe), not a regular file" in capsys.readouterr().out if kind == "fifo" else \
        "is a folder, not a regular file" in capsys.readouterr().out
    assert main(["generate", "--out", str(tmp_path / "out")]) == 0
    assert stored.is_file() and cache.load(stored.stem) is not None
