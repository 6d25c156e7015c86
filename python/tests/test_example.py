"""The example a person runs (examples/python_calibrate.py) runs and draws."""
import hashlib
import importlib.util
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "python_calibrate.py"
TRACKED_PICTURE = ROOT / "docs" / "python_example.png"


def run_example(*args, cwd):
    # In another folder: PYTHONPATH's entries made absolute.
    path = os.pathsep.join(os.path.abspath(p) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p)
    return subprocess.run([sys.executable, str(EXAMPLE), *map(str, args)], capture_output=True, text=True,
                          timeout=120, cwd=cwd, env=dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=path))


def fingerprint(path):
    # Content and time: a rewrite with the same bytes counts as a write too.
    return (hashlib.sha256(path.read_bytes()).hexdigest(), path.stat().st_mtime_ns) if path.exists() else None


def test_example_draws_its_picture(tmp_path):
    out = tmp_path / "example.png"
    p = run_example(out, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert out.stat().st_size > 10000
    assert "method='ml'" in p.stdout


def test_example_without_an_argument_writes_in_the_current_folder(tmp_path):
    # A first run must not overwrite the README's tracked picture.
    before = fingerprint(TRACKED_PICTURE)
    p = run_example(cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "python_example.png").stat().st_size > 10000
    assert fingerprint(TRACKED_PICTURE) == before


def test_every_panel_has_one_unit_on_a_labelled_axis():
    spec = importlib.util.spec_from_file_location("python_calibrate", EXAMPLE)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    import axzb
    sim = axzb.simulate(case=4, stations=15, seed=2, noise="gaussian")
    results = {m: axzb.calibrate(sim.A, sim.B, method=m, noise=sim.noise) for m in example.METHODS}
    clean = axzb.simulate(case=1, stations=15, seed=2)
    bound = axzb.cramer_rao_bound(clean.A, clean.B, sim.X_true, sim.Z_true, sim.noise)
    fig = example.draw(sim, results, bound)
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert len(labels) == 4
    for label in labels:
        units = [unit for unit in ("(deg)", "(mm)") if unit in label]
        assert len(units) == 1, "panel y axis %r: one unit, named" % label
    # The errors: one panel in degrees, one in millimetres.
    assert sorted(labels[2:]) == ["rotation (deg)", "translation (mm)"]
