from tririse.cli import main
from tririse.paths import DEFAULT_PARAMS


def test_bad_parameter_file_fails_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "generated"
    out.mkdir()
    (out / "tricopter.c").write_text("committed")
    bad = tmp_path / "bad.toml"
    bad.write_text(DEFAULT_PARAMS.read_text().replace("m = 0.5", "m = -0.5"))
    assert main(["generate", "--params", str(bad), "--out", str(out)]) == 2
    assert "field 'm' must be positive" in capsys.readouterr().err
    assert [p.name for p in out.iterdir()] == ["tricopter.c"] and (out / "tricopter.c").read_text() == "committed"


def test_generate_then_check_round_trip(tmp_path, capsys):
    out = tmp_path / "generated"
    assert main(["generate", "--out", str(out)]) == 0
    assert main(["check", "--generated", str(out)]) == 0
    (out / "tricopter.h").write_text("edited")
    assert main(["check", "--generated", str(out)]) == 1
    assert "tririse generate" in capsys.readouterr().out


def test_other_parameters_change_only_the_defaults(tmp_path):
    heavy = tmp_path / "heavy.toml"
    heavy.write_text(DEFAULT_PARAMS.read_text().replace("m = 0.5", "m = 0.75"))
    a, b = tmp_path / "a", tmp_path / "b"
    assert main(["generate", "--out", str(a)]) == 0
    assert main(["generate", "--params", str(heavy), "--out", str(b)]) == 0
    lines_a, lines_b = (a / "tricopter.c").read_text().splitlines(), (b / "tricopter.c").read_text().splitlines()
    changed = [(x, y) for x, y in zip(lines_a, lines_b) if x != y]
    assert [y for _, y in changed if "Input hash" not in y] == ["  p->m = TRI_C(0.75);"]


def test_main_job_generates_into_the_folder_it_verifies(tmp_path, capsys):
    out = tmp_path / "generated"
    assert main(["all", "--generated", str(out), "-n", "20"]) == 0
    assert (out / "tricopter.c").exists()
    assert "summary: derive -> generate -> verify passed" in capsys.readouterr().out
