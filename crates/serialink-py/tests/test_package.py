"""The package around the extension: `python -m serialink`, the README's example, the stubs."""

import os
import pathlib
import re
import shutil
import subprocess
import sys

import pytest

import serialink as sl
from conftest import ROOT


def readme_python_example():
    text = (ROOT / "README.md").read_text()
    m = re.search(r"<!-- python-example -->\s*```python\n(.*?)```", text, re.S)
    assert m, "README.md has no block after <!-- python-example -->"
    return m.group(1)


def test_readme_example_runs(capsys):
    code = readme_python_example()
    assert len(code.strip().splitlines()) <= 12
    exec(compile(code, "README.md", "exec"), {})
    out = capsys.readouterr().out
    assert out.strip(), "the README example prints its result"


def cli_binary():
    """The workspace's CLI binary if it was built (CI builds it with `cargo test --workspace`)."""
    for profile in ("debug", "release"):
        p = ROOT / "target" / profile / "serialink"
        if p.is_file():
            return p
    return shutil.which("serialink")


def run_main(args, env_extra, cwd):
    env = dict(os.environ, **env_extra)
    return subprocess.run(
        [sys.executable, "-m", "serialink", *args], capture_output=True, text=True, env=env, cwd=cwd, timeout=600
    )


def test_main_without_cli_says_how_to_get_it(tmp_path):
    r = run_main(["--out", str(tmp_path / "demo")], {"SERIALINK_CLI": str(tmp_path / "nothing"), "PATH": ""}, tmp_path)
    assert r.returncode == 2
    assert "serialink" in r.stderr and "cargo install" in r.stderr
    assert not (tmp_path / "demo").exists()


def test_main_runs_the_cli_demo(tmp_path):
    cli = cli_binary()
    if cli is None:
        pytest.skip("no serialink CLI binary built (cargo build -p serialink)")
    out = tmp_path / "demo"
    r = run_main(["--out", str(out), "--quick", "--format", "svg"], {"SERIALINK_CLI": str(cli)}, tmp_path)
    assert r.returncode == 0, r.stderr
    assert (out / "report.md").is_file()


def test_stubs_name_every_public_method():
    stub = (pathlib.Path(sl.__file__).parent / "_serialink.pyi").read_text()
    public = [m for m in dir(sl.Robot) if not m.startswith("_")]
    missing = [m for m in public if f"def {m}(" not in stub]
    assert not missing, f"not in _serialink.pyi: {missing}"
    for m in public:
        assert getattr(sl.Robot, m).__doc__, f"Robot.{m} has no docstring"
