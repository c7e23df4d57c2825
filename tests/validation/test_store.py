"""Reference-data storage (validation/store.py): atomic files, checksums, resume."""

import json
import shutil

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
    # a case__model__level file stem maps onto the generator's three options, and the
    # command generates into the folder read (not into the stored one)
    with pytest.raises(store.ReferenceDataError) as exc:
        store.read("fig5_load_amplitude__fem__coarse", directory=tmp_path)
    assert (
        "reference generate --case fig5_load_amplitude --model fem --level coarse "
        f"--directory {tmp_path}'" in str(exc.value)
    )


def test_generate_command_names_the_folder_unless_it_is_the_stored_one(tmp_path):
    """The regeneration command shall name ``--directory`` exactly when the folder is not
    the stored one (the generator's default), quoted for the shell."""
    stem = "dipped_25kN__boussinesq__fine"
    base = "contact-filters reference generate --case dipped_25kN --model boussinesq --level fine"
    assert store.generate_command(stem) == base
    assert store.generate_command(stem, store.REFERENCE_DIR / ".") == base
    odd = tmp_path / "with space"
    assert store.generate_command(stem, odd) == f"{base} --directory '{odd}'"


def test_checkpoint_resumes_and_survives_a_torn_line(tmp_path):
    """Recorded points shall survive a restart, and a torn last line shall be ignored; a
    row appended after a torn fragment (another writer) shall be kept whole."""
    fp = store.fingerprint({"x": 1})
    cp = store.Checkpoint("c", fp, directory=tmp_path)
    cp.record("p0", {"F_N": 1.0})
    cp.record("p1", {"F_N": 2.0})
    with cp.path.open("a") as fh:
        fh.write('{"key": "p2", "val')  # killed mid-write
    again = store.Checkpoint("c", fp, directory=tmp_path)
    assert "p0" in again and "p1" in again and "p2" not in again
    assert again["p1"] == {"F_N": 2.0} and again.torn == 1
    again.record("p3", {"F_N": 3.0})  # a writer after the torn fragment
    third = store.Checkpoint("c", fp, directory=tmp_path)
    assert third["p3"] == {"F_N": 3.0} and "p2" not in third and third.torn == 1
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
    assert store.status("scene__kind", directory=tmp_path) == "stale"  # an edited sidecar
    side["meta_sha256"] = store.meta_checksum(side)  # as if written so by the store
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


# --- sidecar checksum -------------------------------------------------------------------
def _edit_sidecar(path, old, new):
    text = path.read_text()
    assert text.count(old) == 1, old
    path.write_text(text.replace(old, new))


def test_a_changed_digit_in_a_sidecar_is_caught(tmp_path):
    """A changed digit of the resolution or of the load in a stored sidecar (the data file
    untouched) shall fail the check, the read and the status, naming meta_sha256; the
    stored files of the project as they are shall pass."""
    stem = "fig6_cr10__fem__fine"
    for edit in (
        ('"resolution": 8.0', '"resolution": 8.5'),
        ('"load_N": 26397.05', '"load_N": 26397.06'),
    ):
        for suffix in (".csv", ".json"):
            shutil.copy(store.REFERENCE_DIR / f"{stem}{suffix}", tmp_path)
        assert store.check(directory=tmp_path) == []
        _edit_sidecar(tmp_path / f"{stem}.json", *edit)
        problems = store.check(directory=tmp_path)
        assert len(problems) == 1 and "meta_sha256" in problems[0], problems
        with pytest.raises(store.ReferenceDataError, match="edited after it was written"):
            store.read(stem, directory=tmp_path)
        assert store.status(stem, directory=tmp_path) == "stale"


def test_check_of_a_missing_directory_is_a_problem(tmp_path):
    """Checking a directory that does not exist shall report it, not 0 sound files."""
    problems = store.check(directory=tmp_path / "nonexistent")
    assert problems == [f"{tmp_path / 'nonexistent'}: no such directory (nothing to check)"]


def test_migration_adds_the_sidecar_checksum_once(tmp_path):
    """A schema-1 sidecar (no meta_sha256) shall fail the check with the migration named;
    migrate_sidecars shall seal it without touching the data file or any other field
    (provenance kept), once; a data file that fails its checksum shall not be sealed."""
    _write(tmp_path)
    js, csv = tmp_path / "demo_case.json", tmp_path / "demo_case.csv"
    old = json.loads(js.read_text())
    old.pop("meta_sha256")
    old["schema"] = 1
    js.write_text(json.dumps(old, indent=1, sort_keys=True) + "\n")
    data = csv.read_bytes()
    problems = store.check(directory=tmp_path)
    assert len(problems) == 1 and "migrate_sidecars" in problems[0]
    assert store.migrate_sidecars(tmp_path) == [js]
    new = json.loads(js.read_text())
    assert csv.read_bytes() == data and store.check(directory=tmp_path) == []
    assert new["schema"] == 2 and "without recomputing" in new["migrated"]
    assert {k: v for k, v in new.items() if k not in ("schema", "migrated", "meta_sha256")} == {
        k: v for k, v in old.items() if k != "schema"
    }
    assert store.migrate_sidecars(tmp_path) == []  # a second run changes nothing
    js.write_text(json.dumps(old))
    csv.write_bytes(data + b"1\n")
    with pytest.raises(store.ReferenceDataError, match="not migrated"):
        store.migrate_sidecars(tmp_path)
    assert "migrated" not in json.loads(js.read_text())


# --- checkpoint verification and code version ----------------------------------------------
CODE = {"modules": ["m"], "files": {"filters/x.py": "1" * 64, "fem/y.py": "2" * 64}, "sha256": "a"}


def test_an_edited_checkpoint_row_is_refused(tmp_path):
    """A checkpoint row edited so that it still parses shall be refused, naming the file,
    the line and the key."""
    fp = store.fingerprint({"x": 1})
    cp = store.Checkpoint("c", fp, directory=tmp_path, code=CODE)
    cp.record("p0", {"q_m": 1.25e-6})
    cp.record("p1", {"q_m": 2.5e-6})
    cp.path.write_text(cp.path.read_text().replace("2.5e-06", "2.6e-06"))
    with pytest.raises(
        store.CheckpointError, match=r"c\.[0-9a-f]{12}\.jsonl, line 3: the row of key 'p1'"
    ):
        store.Checkpoint("c", fp, directory=tmp_path, code=CODE)


def test_a_checkpoint_of_other_code_is_refused_or_set_aside(tmp_path):
    """Opening a checkpoint made by other code shall raise, naming the changed files;
    with restart the old file shall be kept aside and the new one start empty. A file
    without a header (made before checkpoints recorded their code) shall be refused."""
    fp = store.fingerprint({"x": 1})
    cp = store.Checkpoint("c", fp, directory=tmp_path, code=CODE)
    cp.record("p0", {"q_m": 1.0})
    changed = {**CODE, "files": {**CODE["files"], "fem/y.py": "3" * 64}}
    with pytest.raises(store.CheckpointError, match=r"changed since then: fem/y\.py\."):
        store.Checkpoint("c", fp, directory=tmp_path, code=changed)
    fresh = store.Checkpoint("c", fp, directory=tmp_path, code=changed, restart=True)
    assert len(fresh) == 0 and fresh.superseded.exists() and not fresh.path.exists()
    assert "p0" in fresh.superseded.read_text()
    cp.path.write_text('{"key": "p0", "value": {"q_m": 1.0}}\n')  # the old format
    with pytest.raises(store.CheckpointError, match="no header recording the code version"):
        store.Checkpoint("c", fp, directory=tmp_path, code=CODE)


def test_a_running_generation_holds_its_checkpoint(tmp_path):
    """A second holder of a checkpoint's lock shall be refused while the first runs."""
    cp = store.Checkpoint("c", store.fingerprint({}), directory=tmp_path)
    with cp.lock():
        other = store.Checkpoint("c", store.fingerprint({}), directory=tmp_path)
        with pytest.raises(store.CheckpointError, match="another generation of c is running"):
            with other.lock():
                pass
    with other.lock():  # released
        pass


def test_import_closure_follows_imports_and_stops_at_the_repository():
    """The closure of the finite elements and the cases shall hold the modules they load
    (at module level, inside functions, relative), their packages' __init__, and nothing
    of reports/ or of another model."""
    files = store.import_closure(["fem", "validation.cases"])
    for f in (
        "fem/__init__.py",
        "fem/contact.py",
        "meshes/block.py",
        "meshes/__init__.py",
        "filters/models.py",
        "validation/cases.py",
        "validation/store.py",
        "validation/__init__.py",
    ):
        assert f in files, f
    assert not [f for f in files if f.startswith(("reports/", "tests/"))], files
    assert "filters/boussinesq.py" not in files and "filters/mattress.py" not in files
    with pytest.raises(ValueError, match="not a source file"):
        store.import_closure(["numpy"])


def test_stored_data_do_not_make_the_code_dirty(tmp_path, monkeypatch):
    """The recorded revision shall say -dirty when a tracked code file differs from HEAD,
    and not when only stored data (validation/reference) do: a generation of several
    files writes them one after the other, and every file after the first was recorded
    as made by dirty code."""
    import subprocess

    def git(*args):
        subprocess.run(["git", *args], cwd=tmp_path, check=True, capture_output=True)

    (tmp_path / "validation" / "reference").mkdir(parents=True)
    (tmp_path / "code.py").write_text("x = 1\n")
    (tmp_path / "validation" / "reference" / "a.csv").write_text("1\n")
    git("init", "-q")
    git("add", ".")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "base")
    monkeypatch.setattr(store, "_ROOT", tmp_path)
    head = store._git("rev-parse", "HEAD")
    (tmp_path / "validation" / "reference" / "a.csv").write_text("2\n")
    assert store._git_revision() == head
    (tmp_path / "code.py").write_text("x = 2\n")
    assert store._git_revision() == head + "-dirty"
