"""Reports are written as one set, their destinations are checked before the work, I/O errors
name their file, and Ctrl-C during the report stage is never lost (issue 20, items 5, 10, 12)."""
from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import weakref
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from iaofc import _io  # noqa: E402
from iaofc.cli import main  # noqa: E402
from iaofc.sim import barn, barn_report  # noqa: E402

# A quick protocol: APF steering to the goal on one world, one run.
FILES = ("report.md", "per_world.csv", "runs.csv", "per_world.png", "montage.png")
QUICK = ["barn", "--controller", "apf", "--guidance", "goal", "--worlds", "18", "--runs", "1", "--no-progress"]


@pytest.fixture(autouse=True)
def _no_figures_before():
    plt.close("all")  # a figure another test left open is not this test's to account for
    yield


def _old_report(out):
    out.mkdir()
    for name in FILES:
        (out / name).write_text(f"old {name}\n")


def _no_temporaries(parent):
    return [p.name for p in parent.iterdir() if p.name.startswith(".")] == []


# ------------------------------------------------------------------ item 5: one set

def test_a_new_report_replaces_the_old_one_whole(tmp_path, capsys):
    out = tmp_path / "rep"
    _old_report(out)
    assert main([*QUICK, "--out", str(out)]) == 0
    names = {p.name for p in out.iterdir()}
    assert names == set(FILES)
    assert all(not (out / n).read_text(errors="replace").startswith("old ") for n in names)
    assert _no_temporaries(tmp_path)


def test_an_interrupted_report_leaves_the_earlier_one_as_it_was(tmp_path, monkeypatch, capsys):
    out = tmp_path / "rep"
    _old_report(out)

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(barn_report, "plot_montage", interrupted)  # after the data files are written
    assert main([*QUICK, "--out", str(out)]) == 130
    assert {p.name: p.read_text() for p in out.iterdir()} == {n: f"old {n}\n" for n in FILES}
    assert _no_temporaries(tmp_path)
    assert plt.get_fignums() == []  # the interrupted report closed its figures


def test_report_set_refuses_a_folder_of_other_files(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(ValueError, match="notes.txt"):
        _io.ReportSet(tmp_path, ["report.md"])
    assert (tmp_path / "notes.txt").read_text() == "mine"


def test_report_set_refuses_the_current_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError, match="current folder"):
        _io.ReportSet(".", ["report.md"])


def test_report_set_publishes_only_when_the_block_ends(tmp_path):
    out = tmp_path / "r"
    with _io.ReportSet(out, ["a.txt", "b.txt"]) as tmp:
        (tmp / "a.txt").write_text("new")
        assert not out.exists()  # nothing visible before the set is complete
    assert (out / "a.txt").read_text() == "new"
    with pytest.raises(RuntimeError):
        with _io.ReportSet(out, ["a.txt", "b.txt"]) as tmp:
            (tmp / "b.txt").write_text("half")
            raise RuntimeError
    assert sorted(p.name for p in out.iterdir()) == ["a.txt"]
    assert _no_temporaries(tmp_path)


def test_reproduce_replaces_its_earlier_report(tmp_path, monkeypatch):
    from iaofc.reproduce import runner

    out = tmp_path / "res"
    out.mkdir()
    (out / "report.md").write_text("old index")
    for part in ("static", "benchmarks"):
        (out / part).mkdir()
        (out / part / "old.csv").write_text("old")
    monkeypatch.setattr(runner, "run_part", lambda name, sub, *a: (sub.mkdir(parents=True),
                                                                   (sub / "x.txt").write_text(name)))
    path = runner.reproduce("benchmarks", out, progress=False)
    text = path.read_text()
    assert path == out / "report.md" and "old index" not in text
    # the re-run part is replaced whole; a part not re-run is carried over, and indexed
    assert sorted(p.name for p in (out / "benchmarks").iterdir()) == ["x.txt"]
    assert (out / "static" / "old.csv").read_text() == "old"
    assert "benchmarks/x.txt" in text and "static/old.csv" in text and "From an earlier run" in text
    assert _no_temporaries(tmp_path)


def test_an_interrupted_reproduce_keeps_its_finished_parts_and_closes_its_figures(tmp_path, monkeypatch):
    from iaofc.reproduce import runner

    def run_part(name, sub, *a):
        sub.mkdir(parents=True)
        (sub / "x.txt").write_text(name)
        plt.figure()  # a part interrupted while its figures are open
        if name == "dynamic":
            raise KeyboardInterrupt

    monkeypatch.setattr(runner, "run_part", run_part)
    out = tmp_path / "res"
    with pytest.raises(KeyboardInterrupt):
        runner.reproduce("all", out, progress=False)
    assert plt.get_fignums() == []
    assert (out / "static" / "x.txt").read_text() == "static"
    assert "Interrupted by the user during `dynamic`" in (out / "report.md").read_text()
    assert _no_temporaries(tmp_path)


# ------------------------------------------------------------------ item 10: checked first

@pytest.fixture()
def no_protocol(monkeypatch):
    """Fail the test if the protocol (or a tuning run) starts."""
    def boom(*a, **k):
        raise AssertionError("the work started before the output path was checked")

    monkeypatch.setattr(barn, "evaluate", boom)
    import iaofc.tuning as tuning
    monkeypatch.setattr(tuning, "tune", boom)
    from iaofc.reproduce import runner
    monkeypatch.setattr(runner, "run_part", boom)


@pytest.mark.parametrize("make, argv_of, needle", [
    ("file", lambda p: [*QUICK, "--out", str(p)], "exists and is not a folder"),
    ("file", lambda p: [*QUICK, "--out", str(p / "sub")], "is a file, not a folder"),
    ("file", lambda p: ["reproduce", "static", "--no-progress", "--out", str(p)], "exists and is not a folder"),
    ("file", lambda p: ["reproduce", "static", "--no-progress", "--out", str(p / "sub")], "is a file"),
    ("file", lambda p: ["run", "--map", "static-simple", "--plot", str(p / "a.png")], "is a file"),
    ("file", lambda p: ["run", "--map", "static-simple", "--json", str(p / "a.json")], "is a file"),
    ("file", lambda p: ["tune", "--map", "static-simple", "--no-progress", "--checkpoint", str(p / "c.npz")],
     "is a file"),
    ("readonly", lambda p: [*QUICK, "--out", str(p / "rep")], "cannot write --out"),
])
def test_output_paths_are_checked_before_the_work(tmp_path, capsys, no_protocol, make, argv_of, needle):
    target = tmp_path / "target"
    if make == "file":
        target.write_text("x")
    else:
        if os.geteuid() == 0:
            pytest.skip("root writes into read-only folders")
        target.mkdir()
        target.chmod(0o555)
    try:
        assert main(argv_of(target)) == 2
    finally:
        if target.is_dir():
            target.chmod(0o755)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("iaofc: error:"), err
    assert needle in err[0] and str(target) in err[0]


def test_an_io_error_names_its_file(tmp_path, monkeypatch, capsys):
    def unreadable(*a, **k):
        raise OSError(5, "Input/output error", str(tmp_path / "world_7.world"))

    monkeypatch.setattr(barn, "evaluate", unreadable)
    assert main([*QUICK, "--out", str(tmp_path / "rep")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"iaofc: error: {tmp_path / 'world_7.world'}: Input/output error"


def test_an_unreadable_world_under_root_names_its_file(tmp_path, monkeypatch, capsys):
    # A read that fails with EIO (a bad disk, a network folder gone) raised a bare
    # "OSError: [Errno 5]" with no file name, from barn.world and from `iaofc barn --root`.
    import errno
    import tarfile

    d = tmp_path / "worlds" / "BARN"
    (d / "path_files").mkdir(parents=True)
    archive = Path(barn.__file__).resolve().parents[2] / "data" / "barn" / "barn-worlds.tar.xz"
    with tarfile.open(archive, "r:xz") as tar:
        for name, dest in (("world_18.world", d), ("path_18.npy", d / "path_files")):
            (dest / name).write_bytes(tar.extractfile(f"barn/{name}").read())

    def eio(fd, n):
        raise OSError(errno.EIO, os.strerror(errno.EIO))

    monkeypatch.setattr(os, "read", eio)
    where = d / "world_18.world"
    with pytest.raises(ValueError, match=rf"^{re.escape(str(where))}: cannot read: {os.strerror(errno.EIO)}$"):
        barn.world(18, root=tmp_path)
    assert main([*QUICK, "--root", str(tmp_path), "--out", str(tmp_path / "rep")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"iaofc: error: {where}: cannot read: {os.strerror(errno.EIO)}"]
    assert not (tmp_path / "rep").exists()


def test_tune_checkpoint_is_checked_before_the_episodes(tmp_path):
    import iaofc

    (tmp_path / "a.npz").write_text("x")
    calls = []
    with pytest.raises(ValueError, match=r"checkpoint .*a\.npz/x\.npz: .*is a file"):
        iaofc.tune("table1", ["static-simple"], pop_size=4, max_iter=1, progress=False,
                   checkpoint=tmp_path / "a.npz" / "x.npz", callback=calls.append)
    assert calls == []


def test_random_bytes_as_a_checkpoint_say_so(tmp_path):
    import iaofc

    ck = tmp_path / "ck.npz"
    ck.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(ValueError) as e:
        iaofc.tune("table1", ["static-simple"], pop_size=4, max_iter=1, progress=False, checkpoint=ck)
    msg = str(e.value)
    assert str(ck) in msg and "not a .npz archive" in msg and "pickle" not in msg


# ------------------------------------------------------------------ item 12: Ctrl-C in the report

def _sigint_swallowed_in_a_weakref_callback(*a, **k):
    """What matplotlib's clean-up can do: SIGINT arrives while Python runs a weakref callback,
    whose KeyboardInterrupt Python prints and drops."""
    class Obj:
        pass

    o = Obj()
    ref = weakref.ref(o, lambda r: signal.raise_signal(signal.SIGINT))
    del o
    assert ref() is None
    return plt.figure()


@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")  # the swallowed one
def test_ctrl_c_swallowed_in_the_report_stage_still_interrupts(tmp_path, monkeypatch, capsys):
    out = tmp_path / "rep"
    _old_report(out)
    monkeypatch.setattr(barn_report, "plot_per_world", _sigint_swallowed_in_a_weakref_callback)
    assert main([*QUICK, "--out", str(out)]) == 130
    assert (out / "report.md").read_text() == "old report.md\n"
    assert plt.get_fignums() == []


@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
def test_ctrl_c_in_write_report_propagates_in_process(tmp_path, monkeypatch):
    res = barn.evaluate(barn.controller("apf"), [18], runs=1, guidance="goal", progress=False)
    monkeypatch.setattr(barn_report, "plot_per_world", _sigint_swallowed_in_a_weakref_callback)
    with pytest.raises(KeyboardInterrupt):
        barn_report.write_report(res, barn.controller("apf"), tmp_path / "rep")
    assert not (tmp_path / "rep").exists() and plt.get_fignums() == []
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # handler restored


def test_ctrl_c_during_the_cli_report_exits_130(tmp_path):
    """A real SIGINT to a real `iaofc barn` while it writes the report."""
    code = ("import os, signal, sys\n"
            "from iaofc.sim import barn_report\n"
            "orig = barn_report.plot_per_world\n"
            "def slow(r):\n"
            "    os.kill(os.getpid(), signal.SIGINT)\n"
            "    return orig(r)\n"
            "barn_report.plot_per_world = slow\n"
            "from iaofc.cli import main\n"
            f"sys.exit(main({[*QUICK, '--out', str(tmp_path / 'rep')]!r}))\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path), MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 130, r.stderr
    assert "Traceback" not in r.stderr and not (tmp_path / "rep").exists()


def test_a_link_to_the_report_folder_is_written_through(tmp_path):
    real = tmp_path / "real"
    real.mkdir()
    (real / "a.txt").write_text("old")
    link = tmp_path / "link"
    link.symlink_to(real)
    with _io.ReportSet(link, ["a.txt"]) as tmp:
        (tmp / "a.txt").write_text("new")
    assert link.is_symlink() and (real / "a.txt").read_text() == "new"
    assert _no_temporaries(tmp_path)
