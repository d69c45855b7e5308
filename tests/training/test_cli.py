"""The console script: --version and --help work, every subcommand has help."""

import subprocess
import sys

import pytest
from kinetosis.training.cli import build_parser, main, package_version


def test_version_flag_prints_the_package_version(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"kinetosis {package_version()}"


def test_console_script_help_runs():
    result = subprocess.run(
        [sys.executable, "-m", "kinetosis.training.cli", "--help"],
        capture_output=True, text=True, check=True,
    )
    assert "usage: kinetosis" in result.stdout


def test_every_subcommand_has_help(capsys):
    parser = build_parser()
    subparsers = [a for a in parser._actions if a.dest == "command"]
    for name in subparsers[0].choices if subparsers else ():
        with pytest.raises(SystemExit) as info:
            main([name, "--help"])
        assert info.value.code == 0
        assert f"kinetosis {name}" in capsys.readouterr().out
