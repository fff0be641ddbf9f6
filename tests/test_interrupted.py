"""Interrupted writes: a writer killed mid-file leaves nothing a rerun trusts, and a rerun
leaves no temporary file behind.

Oracle: the file system after the fact. A process writing through railride.io is killed
with SIGKILL (no clean-up code runs) while its temporary file is half written: the target
must still hold its previous content (or not exist), and the next write of that target must
produce the full file and delete the dead writer's temporary file, while a live writer's
temporary file is left alone. The same is then shown for a Snakemake job killed mid-write.
"""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from railride import io

#: Subprocess timeout: a guard against a hang only, never a time limit (the slowest run here
#: takes about a minute on a quiet machine and several under load; an hour is >= 10x that).
HANG_GUARD_S = 3600

WRITER = textwrap.dedent(
    """
    import sys, time
    from pathlib import Path
    from railride import io

    def fill(tmp):
        with open(tmp, "w") as handle:
            handle.write("half of the")
            handle.flush()
            print("writing", flush=True)
            time.sleep(60)
            handle.write(" table\\n")

    io.write_atomic(sys.argv[1], fill)
    """
)


def _kill_mid_write(target: Path) -> None:
    proc = subprocess.Popen(
        [sys.executable, "-c", WRITER, str(target)], stdout=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout.readline().strip() == "writing"
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
        proc.stdout.close()


def _temporaries(folder: Path) -> list[Path]:
    return sorted(p for p in folder.iterdir() if ".tmp" in p.name)


@pytest.mark.parametrize("previous", [None, "previous result\n"])
def test_killed_writer_leaves_the_target_alone_and_the_rerun_cleans_up(tmp_path, previous):
    target = tmp_path / "fig04.csv"
    if previous is not None:
        target.write_text(previous)
    _kill_mid_write(target)
    # nothing a rerun would trust: the old file whole, or no file at all
    assert (target.read_text() if target.exists() else None) == previous
    (tmp,) = _temporaries(tmp_path)  # the killed writer's half-written temporary file
    assert tmp.read_text() == "half of the" and tmp.name.startswith(".fig04.csv.")
    io.write_text("a,b\n1,2\n", target)  # the rerun
    assert target.read_text() == "a,b\n1,2\n"
    assert _temporaries(tmp_path) == []


def test_temporaries_of_live_or_foreign_writers_are_kept(tmp_path):
    target = tmp_path / "fig04.pdf"
    live = tmp_path / f".fig04.pdf.{io._host()}-{os.getpid()}.0123abcd.tmp"
    foreign = tmp_path / ".fig04.pdf.otherhost-1.0123abcd.tmp"
    other_target = tmp_path / f".fig05.pdf.{io._host()}-999999999.0123abcd.tmp"
    legacy_old = tmp_path / ".fig04.pdf.k2j3x9.tmp.pdf"  # the naming of earlier versions
    legacy_new = tmp_path / ".fig04.pdf.q8w7e6.tmp.pdf"
    for p in (live, foreign, other_target, legacy_old, legacy_new):
        p.write_bytes(b"")
    two_hours_ago = time.time() - 7200
    os.utime(legacy_old, (two_hours_ago, two_hours_ago))
    io.write_text("%PDF", target)
    left = {p.name for p in _temporaries(tmp_path)}
    assert left == {live.name, foreign.name, other_target.name, legacy_new.name}


SNAKEFILE = textwrap.dedent(
    """
    rule slow:
        output:
            "out/data.csv",
            "out/fig.pdf",
        shell:
            "{python} writer.py {{output}}"
    """
)

JOB = textwrap.dedent(
    """
    import sys, time
    from pathlib import Path
    from railride import io

    io.write_text("a,b\\n1,2\\n", sys.argv[1])  # the first output is complete

    def fill(tmp):
        with open(tmp, "w") as handle:
            handle.write("%PDF-half")
            handle.flush()
            Path("started").touch()
            if not Path("fast").exists():
                time.sleep(60)
            handle.write(" and the rest\\n")

    io.write_atomic(sys.argv[2], fill)
    """
)


def _snakemake(tree: Path, *args: str, **kw):
    cmd = [sys.executable, "-m", "snakemake", "--cores", "1", *args]
    return subprocess.Popen(
        cmd, cwd=tree, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw
    )


def test_snakemake_job_killed_mid_write(tmp_path):
    tree = tmp_path / "wf"
    tree.mkdir()
    (tree / "Snakefile").write_text(SNAKEFILE.format(python=sys.executable))
    (tree / "writer.py").write_text(JOB)
    proc = _snakemake(tree, start_new_session=True)
    try:
        deadline = time.time() + HANG_GUARD_S
        while not (tree / "started").exists():
            assert proc.poll() is None and time.time() < deadline, proc.stdout.read()
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # Snakemake and its job, no clean-up
        proc.wait(timeout=30)
        proc.stdout.close()
    out = tree / "out"
    assert not (out / "fig.pdf").exists()  # never a half-written figure
    assert len(_temporaries(out)) == 1
    (tree / "fast").touch()
    for lock in (tree / ".snakemake" / "locks").iterdir():  # what `snakemake --unlock` does
        lock.unlink()
    rerun = _snakemake(tree)  # data.csv is complete, but written by a killed job:
    log = rerun.communicate(timeout=HANG_GUARD_S)[0]
    assert rerun.returncode != 0 and "IncompleteFilesException" in log, log[-2000:]
    assert "out/data.csv" in log  # ... so Snakemake does not trust it
    rerun = _snakemake(tree, "--rerun-incomplete")
    log = rerun.communicate(timeout=HANG_GUARD_S)[0]
    assert rerun.returncode == 0, log[-2000:]
    assert "rule slow" in log  # the job ran again
    assert (out / "fig.pdf").read_text() == "%PDF-half and the rest\n"
    assert (out / "data.csv").read_text() == "a,b\n1,2\n"
    assert _temporaries(out) == []  # the killed job's temporary file is gone


def test_a_zombie_writer_counts_as_ended(tmp_path):
    """Oracle: the kernel's process state. A writer that has exited but was not reaped (its
    parent died with it, and the container's init does not reap) still answers kill(pid, 0);
    its temporary file must be removed all the same."""
    proc = subprocess.Popen([sys.executable, "-c", "pass"])  # never waited for: a zombie
    try:
        stat = Path(f"/proc/{proc.pid}/stat")
        if not stat.exists():
            pytest.skip("no /proc: process states cannot be read on this system")
        deadline = time.time() + 300  # hang guard only (exits in ~0.1 s)
        while stat.read_bytes().rsplit(b")", 1)[1].split()[0] != b"Z":
            assert time.time() < deadline
            time.sleep(0.02)
        os.kill(proc.pid, 0)  # the zombie still "exists" for kill(2)
        assert not io._alive(proc.pid)
        assert io._alive(os.getppid())  # a running process is alive (the test runner's parent)
        target = tmp_path / "fig04.csv"
        dead = tmp_path / f".fig04.csv.{io._host()}-{proc.pid}.0123abcd.tmp"
        dead.write_text("half")
        io.write_text("a\n", target)
        assert _temporaries(tmp_path) == []
    finally:
        proc.wait()


def test_write_atomic_syncs_before_the_rename(tmp_path, monkeypatch):
    """Oracle: the order of system calls. Power-cut safety needs the data on the device
    before the rename makes it visible, and the folder synced after it."""
    events = []
    real_fsync, real_replace = os.fsync, os.replace

    def fsync(fd):
        events.append(("fsync", os.readlink(f"/proc/self/fd/{fd}")))
        real_fsync(fd)

    def replace(src, dst):
        events.append(("replace", str(src)))
        real_replace(src, dst)

    monkeypatch.setattr(io.os, "fsync", fsync)
    monkeypatch.setattr(io.os, "replace", replace)
    target = tmp_path / "t.csv"
    io.write_text("x\n", target)
    kinds = [k for k, _ in events]
    assert kinds == ["fsync", "replace", "fsync"]
    assert events[0][1] == events[1][1]  # the temporary file itself was synced
    assert Path(events[2][1]) == tmp_path.resolve()


TERMINATED_WRITER = textwrap.dedent(
    """
    import sys, time
    from railride import io

    io.raise_on_sigterm()

    def fill(tmp):
        with open(tmp, "w") as handle:
            handle.write("half of the")
            handle.flush()
            print("writing", flush=True)
            time.sleep(600)

    try:
        io.write_atomic(sys.argv[1], fill)
    except io.Terminated:
        sys.exit(143)
    """
)


@pytest.mark.parametrize("sig, rc", [(signal.SIGTERM, 143), (signal.SIGINT, -signal.SIGINT)])
def test_sigterm_and_sigint_remove_the_temporary_file(tmp_path, sig, rc):
    # Oracle: the file system. A writer stopped by SIGTERM (after raise_on_sigterm, which the
    # CLI and the workflow scripts install) or SIGINT (KeyboardInterrupt; Python then ends by
    # the signal itself, rc -2)
    # runs write_atomic's clean-up: no target, no temporary file. Before, `railride simulate`
    # stopped by SIGTERM left a 0-byte hidden temporary file.
    target = tmp_path / "run.csv.gz"
    proc = subprocess.Popen(
        [sys.executable, "-c", TERMINATED_WRITER, str(target)],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    try:
        assert proc.stdout.readline().strip() == "writing"
        assert len(_temporaries(tmp_path)) == 1
    finally:
        proc.send_signal(sig)
        assert proc.wait(timeout=HANG_GUARD_S) == rc
        proc.stdout.close()
    assert not target.exists() and _temporaries(tmp_path) == []
