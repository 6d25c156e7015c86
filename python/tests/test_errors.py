"""Bad input raises ValueError with the library's one-line message: every
reject of the CLI (docs/formats.md, "Errors") through Python, never a crash."""
import copy
import json
import math

import numpy as np
import pytest

import axzb
from conftest import pairs_of, write_json


@pytest.fixture(scope="module")
def doc():
    return axzb.simulate(case=4, stations=6, seed=7).to_dict()


def _bad(doc, edit):
    d = copy.deepcopy(doc)
    edit(d)
    return d


def _set(path, value):
    def edit(d):
        target = d
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value
    return edit


def _scaled_rotation(d):
    d["pairs"][2]["A"] = (np.diag([1.1, 1.1, 1.1, 1.0]) @ np.array(d["pairs"][2]["A"])).tolist()


def _pure_translations(d):
    for p in d["pairs"]:
        for k in ("A", "B"):
            m = np.array(p[k])
            m[:3, :3] = np.eye(3)
            p[k] = m.tolist()


# (what, edit of the document, method, a fragment of the message)
CASES = [
    ("non-rigid matrix", _scaled_rotation, "ml", "pairs[2].A"),
    ("NaN", _set(("pairs", 1, "B", 0, 3), math.nan), "ml", "pairs[1].B"),
    ("bottom row", _set(("pairs", 3, "A", 3, 0), 0.5), "ml", "pairs[3].A"),
    ("too few pairs", lambda d: d.update(pairs=d["pairs"][:2]), "ml", "pairs"),
    ("too few for kronecker", lambda d: d.update(pairs=d["pairs"][:2]), "kronecker", "pairs"),
    ("negative noise", _set(("noise", "A", "translation"), -1.0), "ml", "noise.A.translation"),
    ("noise not a number", _set(("noise", "B", "rotation_deg"), "big"), "ml", "noise.B.rotation_deg"),
    ("noise not an object", _set(("noise",), [1, 2]), "ml", "noise"),
    ("pure translations", _pure_translations, "ml", ""),
    ("unknown method", lambda d: None, "nope", "unknown method 'nope'"),
]


@pytest.mark.parametrize("what,edit,method,fragment", CASES, ids=[c[0] for c in CASES])
def test_the_cli_and_python_reject_alike(cli, tmp_path, doc, what, edit, method, fragment):
    bad = _bad(doc, edit)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))  # NaN is written as NaN: the CLI rejects malformed JSON
    code, out, err = cli("calibrate", path, "--method", method)
    assert code != 0 and out == ""
    A, B = pairs_of(bad)
    with pytest.raises(ValueError) as e:
        axzb.calibrate(A, B, method=method, noise=bad.get("noise"))
    message = str(e.value)
    assert fragment in message
    assert "\n" not in message
    if what != "NaN":  # the CLI sees the NaN as malformed JSON, Python as a number
        assert err.strip().endswith(message), (err, message)


@pytest.mark.parametrize("A,B,fragment", [
    (np.zeros((3, 4, 3)), np.zeros((3, 4, 4)), "A: must be an (n, 4, 4) array, got shape (3, 4, 3)"),
    (np.zeros((4, 4)), np.zeros((4, 4)), "A: must be an (n, 4, 4) array, got shape (4, 4)"),
    ([[[1, 2], [3]]], np.zeros((1, 4, 4)), "A: must be an (n, 4, 4) array"),
    ("text", np.zeros((1, 4, 4)), "A: must be an (n, 4, 4)"),
    (np.tile(np.eye(4), (5, 1, 1)), np.tile(np.eye(4), (4, 1, 1)), "A has 5 matrices, B has 4"),
])
def test_wrong_shapes(A, B, fragment):
    with pytest.raises(ValueError) as e:
        axzb.calibrate(A, B)
    assert fragment in str(e.value)


def test_other_bad_arguments(doc):
    A, B = pairs_of(doc)
    with pytest.raises(ValueError, match="noise"):
        axzb.calibrate(A, B, noise={"A": {"rotation_deg": math.inf, "translation": 1}})
    with pytest.raises(ValueError, match="noise"):
        axzb.calibrate(A, B, noise={"A": object()})
    with pytest.raises(ValueError):
        axzb.calibrate(A, B, repeat=0)
    with pytest.raises(ValueError):
        axzb.calibrate(A, B, method="mpso", mpso_particles=0)
    with pytest.raises(TypeError):
        axzb.calibrate(A)
    with pytest.raises(ValueError, match="unknown robot"):
        axzb.simulate(robot="kuka")
    with pytest.raises(ValueError):
        axzb.simulate(case=7)
    with pytest.raises(ValueError, match="unknown noise distribution"):
        axzb.simulate(noise="cauchy")
    with pytest.raises(ValueError, match="outliers"):
        axzb.simulate(outliers=1.5)
