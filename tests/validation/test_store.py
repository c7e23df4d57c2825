"""Reference-data storage (validation/store.py): atomic files, checksums, resume."""

import json

import numpy as np
import pytest
from numpy.testing import assert_array_equal

from validation import store


def _write(tmp_path, case="demo_case"):
    cols = {"amplitude_m": np.linspace(0, 5e-5, 4), "F_N": np.array([1.0, 2.5, 3.25, 1e5])}
    store.write(
        case, cols, description="test", parameters={"a": 1}, wall_time_s=0.5, directory=tmp_path
    )
    return cols


def test_round_trip_is_exact(tmp_path):
    """Stored columns shall read back bit-for-bit with the provenance keys present."""
    cols = _write(tmp_path)
    back, meta = store.read("demo_case", directory=tmp_path)
    for k in cols:
        assert_array_equal(back[k], cols[k], err_msg=k)
    for key in store.REQUIRED_KEYS:
        assert key in meta, key
    assert "git_revision" in meta["provenance"] and "packages" in meta["provenance"]
    assert store.check(directory=tmp_path) == []


def test_check_detects_tampering(tmp_path):
    """A CSV altered after writing shall fail the checksum check."""
    _write(tmp_path)
    p = tmp_path / "demo_case.csv"
    p.write_text(p.read_text().replace("2.5", "2.6"))
    problems = store.check(directory=tmp_path)
    assert len(problems) == 1 and "checksum" in problems[0]
    with pytest.raises(store.ReferenceDataError, match="checksum"):
        store.read("demo_case", directory=tmp_path)


def test_check_detects_schema_mismatch(tmp_path):
    """Columns that differ from the expected schema shall be reported."""
    _write(tmp_path)
    problems = store.check(directory=tmp_path, schemas={"demo_case": ["amplitude_m", "F_kN"]})
    assert problems and "schema" in problems[0]


def test_missing_case_names_the_command(tmp_path):
    """Reading a case that was never generated shall say how to generate it."""
    with pytest.raises(store.ReferenceDataError, match="reference generate --case nope"):
        store.read("nope", directory=tmp_path)
    # a case__model__level file stem maps onto the generator's three options
    with pytest.raises(
        store.ReferenceDataError,
        match="reference generate --case fig5_load_amplitude --model fem --level coarse'",
    ):
        store.read("fig5_load_amplitude__fem__coarse", directory=tmp_path)


def test_checkpoint_resumes_and_survives_a_torn_line(tmp_path):
    """Recorded points shall survive a restart, and a torn last line shall be ignored."""
    fp = store.fingerprint({"x": 1})
    cp = store.Checkpoint("c", fp, directory=tmp_path)
    cp.record("p0", {"F_N": 1.0})
    cp.record("p1", {"F_N": 2.0})
    with cp.path.open("a") as fh:
        fh.write('{"key": "p2", "val')  # killed mid-write
    again = store.Checkpoint("c", fp, directory=tmp_path)
    assert "p0" in again and "p1" in again and "p2" not in again
    assert again["p1"] == {"F_N": 2.0}
    other = store.Checkpoint("c", store.fingerprint({"x": 2}), directory=tmp_path)
    assert len(other) == 0
    again.discard()
    assert not again.path.exists()


def test_no_temporary_files_left(tmp_path):
    """A completed write shall leave exactly the CSV and its sidecar."""
    _write(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["demo_case.csv", "demo_case.json"]
    json.loads((tmp_path / "demo_case.json").read_text())
