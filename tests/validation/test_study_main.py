"""The command line of the studies run as ``python -m validation.<study>``
(validation/_main.py): ``--help`` and a bad argument do no work, ``--out`` is obeyed."""

import importlib

import pytest

#: module -> the functions that compute or write (none may run on --help)
STUDIES = {
    "validation.stability": ("run", "store_results"),
    "validation.speed_accuracy": ("run", "store_results"),
    "validation.claims": ("table",),
    "validation.fig9_interaction": ("compute", "store", "corrugation_study", "store_study"),
    "validation.fig2_random": ("compute", "store", "compute_fem_bands", "sensitivity"),
    "validation.fields": ("generate",),
}


def _forbid(monkeypatch, mod, names):
    def refuse(*args, **kwargs):
        raise AssertionError(f"{mod.__name__} computed or wrote on --help / a bad argument")

    for name in names:
        monkeypatch.setattr(mod, name, refuse)


@pytest.mark.parametrize("module", sorted(STUDIES))
def test_help_prints_usage_and_does_nothing(module, monkeypatch, capsys):
    """``python -m <study> --help`` shall print the usage and exit 0 without computing
    or writing anything (it used to run the study and overwrite the stored data)."""
    mod = importlib.import_module(module)
    _forbid(monkeypatch, mod, STUDIES[module])
    with pytest.raises(SystemExit) as exc:
        mod.main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert f"python -m {module}" in out
    if module != "validation.claims":  # the only study that writes nothing
        assert "--out" in out


@pytest.mark.parametrize("module", sorted(STUDIES))
def test_unknown_argument_is_refused(module, monkeypatch, capsys):
    """An argument the study does not know shall be refused (exit status 2, naming it)
    before any work."""
    mod = importlib.import_module(module)
    _forbid(monkeypatch, mod, STUDIES[module])
    with pytest.raises(SystemExit) as exc:
        mod.main(["--no-such-option"])
    assert exc.value.code == 2
    assert "--no-such-option" in capsys.readouterr().err


def test_out_file_is_refused(tmp_path, monkeypatch, capsys):
    """``--out`` naming a file shall be refused (exit status 2) before any work."""
    from validation import stability

    _forbid(monkeypatch, stability, STUDIES["validation.stability"])
    f = tmp_path / "file"
    f.write_text("")
    with pytest.raises(SystemExit) as exc:
        stability.main(["--out", str(f)])
    assert exc.value.code == 2
    assert "not a folder" in capsys.readouterr().err
