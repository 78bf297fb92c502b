"""Regeneration with nothing changed reuses the cached generation, byte for byte."""
from tririse.cli import main
from tririse.codegen import cache


def test_unchanged_regeneration_reuses_the_cache_and_is_identical(tmp_path, monkeypatch, capsys, paper_vehicle):
    monkeypatch.setattr(cache, "CACHE_DIR", tmp_path / "cache")
    a, b, c = tmp_path / "a", tmp_path / "b", tmp_path / "c"
    assert main(["generate", "--out", str(a)]) == 0
    assert "deriving and generating" in capsys.readouterr().out
    assert main(["generate", "--out", str(b)]) == 0
    assert "unchanged: wrote the cached generation" in capsys.readouterr().out
    assert main(["generate", "--out", str(c), "--no-cache"]) == 0
    assert "deriving and generating" in capsys.readouterr().out
    for name in ("tricopter.h", "tricopter.c", "CMakeLists.txt", "derivation.md"):
        assert (a / name).read_bytes() == (b / name).read_bytes() == (c / name).read_bytes()


def test_the_key_follows_parameters_and_sources(tmp_path, monkeypatch, paper_vehicle):
    base = cache.key(paper_vehicle.vector())
    assert cache.key([*paper_vehicle.vector()[:-1], 0.02]) != base
    src = tmp_path / "derive"
    src.mkdir()
    (src / "extra.py").write_text("x = 1\n")
    monkeypatch.setattr(cache, "SOURCES", (*cache.SOURCES, src))
    with_extra = cache.key(paper_vehicle.vector())
    (src / "extra.py").write_text("x = 2\n")
    assert len({base, with_extra, cache.key(paper_vehicle.vector())}) == 3
