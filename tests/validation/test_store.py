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


def test_file_round_trip_checksum_and_status(tmp_path):
    """A data file of any format shall be stored with a sidecar naming it; it shall read
    back unchanged, a tampered file shall fail the check, changed parameters shall make it
    "stale" and a changed source hash "outdated"."""
    data = b"<VTKFile>not really</VTKFile>\n"
    path = store.write_file(
        "scene__kind.vtu",
        data,
        description="test",
        parameters={"a": 1.5},
        statistics={"n": 3},
        wall_time_s=0.1,
        directory=tmp_path,
        sources=["validation/store.py"],
        packages=["numpy"],
    )
    assert path == tmp_path / "scene__kind.vtu"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene__kind.json", "scene__kind.vtu"]
    got, meta = store.read_file("scene__kind", directory=tmp_path)
    assert got.read_bytes() == data and meta["file"] == "scene__kind.vtu"
    assert meta["statistics"] == {"n": 3} and "numpy" in meta["provenance"]["packages"]
    assert store.check(directory=tmp_path) == []
    assert store.status("scene__kind", directory=tmp_path, parameters={"a": 1.5}) == "ok"
    assert store.status("scene__kind", directory=tmp_path, parameters={"a": 2.0}) == "stale"
    js = tmp_path / "scene__kind.json"
    side = json.loads(js.read_text())
    side["sources"]["sha256"] = "0" * 64  # as if validation/store.py had changed since
    js.write_text(json.dumps(side))
    assert store.status("scene__kind", directory=tmp_path) == "outdated"
    path.write_bytes(data + b" ")
    assert store.status("scene__kind", directory=tmp_path) == "stale"
    assert "checksum" in store.check(directory=tmp_path)[0]
    with pytest.raises(store.ReferenceDataError, match="checksum"):
        store.read_file("scene__kind", directory=tmp_path)
    assert store.status("nothing", directory=tmp_path) == "missing"
    with pytest.raises(store.ReferenceDataError, match="python -m make.it"):
        store.read_file("nothing", directory=tmp_path, hint="python -m make.it")


def test_bad_names_are_refused(tmp_path):
    """A stem with a folder or a data file named like a sidecar shall be refused."""
    with pytest.raises(ValueError, match="plain file stem"):
        _write(tmp_path, case="sub/case")
    with pytest.raises(ValueError, match="suffix"):
        store.write_file(
            "x.json", b"{}", description="", parameters={}, wall_time_s=0, directory=tmp_path
        )


def test_read_table_reads_user_csv(tmp_path):
    """read_table shall read the user-facing CSV of filters._io.write_csv (10 digits)."""
    from filters._io import write_csv

    p = write_csv(tmp_path / "u.csv", ["x_m", "q_m"], [np.arange(3.0), [1e-6, 2e-6, 3e-6]], ["c"])
    cols = store.read_table(p)
    assert list(cols) == ["x_m", "q_m"]
    assert_array_equal(cols["q_m"], [1e-6, 2e-6, 3e-6])
