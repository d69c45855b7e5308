"""`kinetosis world`: writes a PNG (plan view, and excitation spectra), fails cleanly on an unknown route."""

from kinetosis.training.cli import main

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def test_world_writes_the_plan_view(tmp_path, capsys):
    out = tmp_path / "loop.png"
    assert main(["world", "urban_loop", "--color", "speed_limit", "--out", str(out)]) == 0
    assert out.read_bytes().startswith(PNG_SIGNATURE)
    assert str(out) in capsys.readouterr().out


def test_world_excitation_figure_on_the_bridge_route(tmp_path):
    plan, full = tmp_path / "plan.png", tmp_path / "full.png"
    assert main(["world", "bjornafjorden", "--out", str(plan)]) == 0
    assert main(["world", "bjornafjorden", "--excitation", "--out", str(full)]) == 0
    assert full.read_bytes().startswith(PNG_SIGNATURE)
    assert full.stat().st_size > plan.stat().st_size  # the extra spectra panels are there


def test_unknown_route_is_a_clear_error_and_leaves_no_file(tmp_path, capsys):
    out = tmp_path / "x.png"
    assert main(["world", "atlantis", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "atlantis" in err and "bjornafjorden" in err
    assert not out.exists() and not list(tmp_path.iterdir())
