from tririse.cli import main
from tririse.core.paths import DEFAULT_PARAMS, PAPER_SCENARIO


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
    changed = [(x, y) for x, y in zip(lines_a, lines_b, strict=True) if x != y]
    assert [y for _, y in changed if "Input hash" not in y] == ["  p->m = TRI_C(0.75);"]


def test_main_job_generates_verifies_and_reproduces_the_paper(tmp_path, capsys):
    out, results = tmp_path / "generated", tmp_path / "results"
    assert main(["all", "--generated", str(out), "-n", "20", "--results", str(results)]) == 0
    assert (out / "tricopter.c").exists()
    assert {"metrics.json", "attitude_errors.png", "timeseries.csv"} <= {p.name for p in results.iterdir()}
    text = capsys.readouterr().out
    assert "summary: derive -> generate -> check -> verify -> simulate" in text and "passed in" in text
    assert "paper's claims" in text and "hold" in text


def test_simulate_writes_metrics_csv_and_figures(tmp_path, generated_dir, capsys):
    scenario = tmp_path / "short.toml"
    scenario.write_text(PAPER_SCENARIO.read_text().replace("duration_s = 100.0", "duration_s = 6.0")
                        .replace('"../airframes/tricopter/paper.toml"', f'"{DEFAULT_PARAMS}"'))
    out = tmp_path / "sim"
    assert main(["simulate", str(scenario), "--out", str(out), "--generated", str(generated_dir), "--strict"]) == 0
    names = {p.name for p in out.iterdir()} - {".tririse-manifest.json"}
    assert names == {"metrics.json", "timeseries.csv", "attitude_errors.png", "position_errors.png",
                     "control_inputs.png", "trajectory_3d.png"}
    assert all((out / n).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for n in names if n.endswith(".png"))
    rows = (out / "timeseries.csv").read_text().splitlines()
    assert len(rows) == 1 + 600 and rows[0].startswith("t_s,x_m,x_d_m")


def test_bad_scenario_fails_with_the_field_named(tmp_path, capsys):
    scenario = tmp_path / "bad.toml"
    scenario.write_text(PAPER_SCENARIO.read_text().replace('law = "rise"', 'law = "lqr"'))
    assert main(["simulate", str(scenario), "--out", str(tmp_path / "o")]) == 2
    assert "[gains]: field 'law' must be one of rise, pd" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_compare_of_a_flight_shorter_than_5_s_says_n_a(tmp_path, generated_dir, capsys):
    """The after-5-s figures of a 2 s flight are None: the table says n/a instead of failing on them."""
    scenario = tmp_path / "short.toml"
    scenario.write_text(PAPER_SCENARIO.read_text().replace("duration_s = 100.0", "duration_s = 2.0")
                        .replace('"../airframes/tricopter/paper.toml"', f'"{DEFAULT_PARAMS}"'))
    assert main(["compare", str(scenario), "--out", str(tmp_path / "c"), "--generated", str(generated_dir)]) == 0
    rows = [line for line in capsys.readouterr().out.splitlines() if line.startswith(("| RISE", "| PD", "| PAPER"))]
    assert len(rows) == 3 and all(row.count("n/a") == 7 for row in rows), rows
    assert "| RISE | n/a" in (tmp_path / "c" / "comparison.md").read_text()
