"""The stored studies (validation/stability.py, validation/speed_accuracy.py): written
where ``--out`` says, with sidecars that record the code that made them (``sources``, so a
change of that code makes them "outdated", validation.store.status)."""

import json

import numpy as np
import pytest

from validation import speed_accuracy, stability, store


def _stability_result():
    models = list(stability.MODELS)
    return {
        "cr": np.array([10.0, 1.0]),
        "f_nd": np.array([0.1, 0.125]),
        "trough_lost": np.array([0.0, 1.0]),
        "patches": np.array([1.0, 2.0]),
        "models": models,
        "error_dB": np.full((2, len(models)), 0.5),
        "status": np.zeros((2, len(models)), dtype=int),
        "error_type": [[""] * len(models)] * 2,
    }


def _speed_accuracy_result():
    metrics = speed_accuracy.COLUMNS[3:]
    res = {m: np.array([0.5, np.nan]) for m in metrics}
    res.update(
        case_index=np.array([0, 0]),
        model_index=np.array([0, 1]),
        setting_index=np.array([0, 0]),
        labels=["mattress: 20 samples/2a", "boussinesq: resolution 4"],
        errors=["", ""],
        cases=["fig6_cr10"],
        kinds=["cosine"],
        models=["mattress", "boussinesq"],
        references=["fem/fine"],
    )
    return res


@pytest.mark.parametrize(
    ("mod", "result", "own"),
    [
        (stability, _stability_result, "validation/stability.py"),
        (speed_accuracy, _speed_accuracy_result, "validation/speed_accuracy.py"),
    ],
)
def test_sidecar_records_the_code(mod, result, own, tmp_path, monkeypatch):
    """The sidecar of a stored study shall name as its sources the study's module, the
    comparison it runs (validation/compare.py) and the modules of the models it times or
    maps; the study shall read "ok" as written and "outdated" once those sources hash
    differently."""
    mod.store_results(result(), directory=tmp_path, wall_time_s=1.0)
    meta = json.loads((tmp_path / f"{mod.STEM}.json").read_text())
    patterns = meta["sources"]["patterns"]
    for path in (own, "validation/compare.py", "filters/mattress.py", "filters/boussinesq.py"):
        assert path in patterns, f"{mod.STEM}: {path} missing from the sources"
    assert store.status(mod.STEM, directory=tmp_path) == "ok"
    monkeypatch.setattr(store, "source_hash", lambda patterns: "0" * 64)
    assert store.status(mod.STEM, directory=tmp_path) == "outdated"


def test_stability_writes_to_out(tmp_path, monkeypatch):
    """``python -m validation.stability --out DIR`` shall write the map to DIR, a sound
    stored table, and leave the stored map untouched."""
    stored = store.REFERENCE_DIR / f"{stability.STEM}.json"
    before = stored.read_bytes()
    res = _stability_result()
    monkeypatch.setattr(stability, "run", lambda **kw: res)
    assert stability.main(["--out", str(tmp_path / "new")]) == 0
    assert (tmp_path / "new" / f"{stability.STEM}.csv").exists()
    assert store.check([stability.STEM], directory=tmp_path / "new") == []
    assert stored.read_bytes() == before
