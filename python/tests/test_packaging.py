"""The pip route (setup.py) builds in a folder of its own, not in the ./build
that scripts/setup.sh configures and the README's commands use."""
import pathlib
import runpy

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def setup_globals(monkeypatch, **environment):
    setuptools = pytest.importorskip("setuptools")
    calls = []
    monkeypatch.setattr(setuptools, "setup", lambda **kw: calls.append(kw))
    monkeypatch.delenv("AXZB_BUILD_DIR", raising=False)
    for name, value in environment.items():
        monkeypatch.setenv(name, value)
    namespace = runpy.run_path(str(ROOT / "setup.py"), run_name="setup")
    assert len(calls) == 1
    return namespace, calls[0]


def test_pip_builds_in_its_own_folder(monkeypatch):
    namespace, options = setup_globals(monkeypatch)
    build = namespace["BUILD"]
    assert build == (ROOT / "build-pip").resolve()
    assert (ROOT / "build").resolve() not in (build, *build.parents)
    # setuptools' own files go there too, not into ./build.
    assert options["options"]["build"]["build_base"].startswith(str(build))


def test_axzb_build_dir_chooses_another(monkeypatch, tmp_path):
    namespace, _ = setup_globals(monkeypatch, AXZB_BUILD_DIR=str(tmp_path))
    assert namespace["BUILD"] == tmp_path.resolve()
