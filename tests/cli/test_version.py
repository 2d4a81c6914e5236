"""`fuzzynav --version` names the package version and the ray caster in use."""

from __future__ import annotations

from importlib.metadata import version

from click.testing import CliRunner

from fuzzynav.cli import main


def test_version_names_the_package_and_the_compiled_ray_caster() -> None:
    result = CliRunner().invoke(main, ["--version"])
    assert result.exit_code == 0
    assert result.output == f"fuzzynav {version('fuzzynav')}, ray caster: compiled (C)\n"


def test_version_comes_before_any_command_is_needed() -> None:
    result = CliRunner().invoke(main, ["--version", "scan"])  # scan alone would be a usage error
    assert result.exit_code == 0 and result.output.startswith("fuzzynav ")
