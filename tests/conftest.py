"""Shared fixtures: the real smoke DAG, built once per test session in a copy of the repository (``smoke_dag``)
together with its replay from nothing (``smoke_replay``, for the byte-for-byte comparison); its training runs
(``smoke_runs`` 2 variants x 2 seeds, ``runs`` seed 0 only); and the helpers that drive snakemake.

Both DAG builds start in the background when the first test starts and the tests that need neither run meanwhile.
Under pytest-xdist the workers share them: the first worker starts them under a file lock in the session's
common temporary folder, the others wait for the same folders.
"""

import os
import shutil
import subprocess
import sys
import tempfile
import time
import traceback
from collections.abc import Callable
from pathlib import Path

import pytest
from filelock import FileLock

# One torch (OpenMP) thread in every test process and in the DAG jobs they start: two xdist workers and the DAG's
# own -j2 already share the two cores, and more threads per process only oversubscribe them. Set before any test
# module imports torch. Training sets one thread itself (its bits depend on it), so no trained byte changes.
os.environ.setdefault("OMP_NUM_THREADS", "1")

# The numeric profile (replication.numeric_profile) is set by importing the package, before any test imports numpy
# or torch; a session it cannot reach in time stops here, naming the variable.
from replication import config, numeric_profile  # noqa: E402

numeric_profile.require()

ROOT = Path(__file__).resolve().parent.parent
SMOKE_CONFIGS = [str(ROOT / "config.yaml"), str(ROOT / "tests" / "smoke.yaml")]
SMOKE_RUN_VARIANTS = ("attention", "baseline")
SMOKE_RUN_SEEDS = (0, 1)


@pytest.fixture(scope="session")
def smoke_cfg():
    """The merged smoke configuration (config.yaml + tests/smoke.yaml)."""
    return config.load(SMOKE_CONFIGS)


DAG_BUILDS = ("smoke_dag", "smoke_replay")  # fixture names: the smoke DAG the tests read; a second one to compare with
DAG_COMMAND = ("-j2", "--configfile", "tests/smoke.yaml")


def _shared_folder(tmp_path_factory, worker_id: str) -> Path:
    """The session's temporary folder common to every xdist worker (each worker's own sits inside it)."""
    base = tmp_path_factory.getbasetemp()
    return base if worker_id == "master" else base.parent


def built_once(tmp_path_factory, worker_id: str, name: str, build: Callable[[Path], None]) -> Path:
    """The folder ``name`` that ``build(folder)`` makes, made once per test session for every xdist worker: the first
    worker to ask builds it under a file lock in the session's common temporary folder, the others wait for it and
    read the same folder. A failed build fails every test that asks for it, with the first failure's message."""
    shared = _shared_folder(tmp_path_factory, worker_id) / "built"
    shared.mkdir(exist_ok=True)
    folder, failure = shared / name, shared / f"{name}.failed"
    with FileLock(shared / f"{name}.lock"):
        if not failure.exists() and not folder.exists():
            try:
                build(folder)
            except BaseException as error:  # pytest.fail's Failed is not an Exception
                failure.write_text(f"{type(error).__name__}: {error}")
                raise
    if failure.exists():
        pytest.fail(f"the shared build {name} failed: {failure.read_text()}")
    return folder


# Tests that read a smoke DAG build wait minutes for it: they are slow, so the fast tier (-m "not slow") starts none.
DAG_FIXTURES = ("smoke_dag", "smoke_replay", "smoke_runs", "runs")
# ... and a fixture that trains for seconds (the critic bench's quick run fits both critics) marks its tests slow too.
TRAINING_FIXTURES = ("quick_bench",)


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(items):
    """Mark slow every test that needs a smoke DAG build or a training fixture, before ``-m`` selects: no such test
    can be left unmarked.

    And run the tests that need none first, while the DAG builds: in each half of the order (what pytest-xdist's
    worksteal hands each of two workers at the start) they come before those that wait for it, so neither worker
    waits while the other still has work that needs no DAG.
    """
    needs_dag = [any(name in item.fixturenames for name in DAG_FIXTURES) for item in items]
    for item, waits in zip(items, needs_dag, strict=True):
        if waits or any(name in item.fixturenames for name in TRAINING_FIXTURES):
            item.add_marker(pytest.mark.slow)
    free = [item for item, waits in zip(items, needs_dag, strict=True) if not waits]
    waiting = [item for item, waits in zip(items, needs_dag, strict=True) if waits]
    half_free, half_waiting = len(free) // 2, len(waiting) // 2
    items[:] = free[:half_free] + waiting[:half_waiting] + free[half_free:] + waiting[half_waiting:]


@pytest.fixture(scope="session", autouse=True)
def dag_builds(request, tmp_path_factory, worker_id):
    """{name: folder} of the smoke DAG builds the collected tests need, started in the background by whichever
    worker gets here first; a session that needs none (one test file, say) starts none."""
    shared = _shared_folder(tmp_path_factory, worker_id) / "dags"
    shared.mkdir(exist_ok=True)
    needed = [n for n in DAG_BUILDS if any(n in item.fixturenames for item in request.session.items)]
    if why_bytes_cannot_match() is None:  # the committed fingerprint stands in for a second build (smoke_replay)
        needed = [n for n in needed if n != "smoke_replay"]
    started = []
    with FileLock(shared / "start.lock"):
        for name in needed:
            if not (shared / name).exists():
                repo = copy_repo(shared / name)
                log = (shared / f"{name}.log").open("w")
                command = f'"{sys.executable}" -m snakemake {" ".join(DAG_COMMAND)}; echo $? > ../{name}.rc'
                build = subprocess.Popen(["bash", "-c", command], cwd=repo, env=_env(repo), stdout=log, stderr=log)
                started.append(build)
    yield {name: shared / name for name in needed}
    for build in started:  # another worker may still be waiting for it: let it finish
        build.wait()


def _finished(builds: dict[str, Path], name: str, timeout_s: float = 1200) -> Path:
    """The folder of a background DAG build once it has finished; a failed build fails the test with its log."""
    rc, log = builds[name].parent / f"{name}.rc", builds[name].parent / f"{name}.log"
    deadline = time.monotonic() + timeout_s
    while not (rc.exists() and rc.read_text().strip()):
        if time.monotonic() > deadline:
            pytest.fail(f"the {name} DAG build has not finished after {timeout_s:.0f} s; its log: {log}")
        time.sleep(0.2)
    if rc.read_text().strip() != "0":
        pytest.fail(f"the {name} DAG build (snakemake {' '.join(DAG_COMMAND)}) failed:\n{log.read_text()[-5000:]}")
    return builds[name]


@pytest.fixture(scope="session")
def smoke_dag(dag_builds):
    """A copy of the repository in which the smoke DAG has run from scratch. Shared: only read it, or run dry runs
    in it; a test that changes it works on a copy (``done_dag`` in test_dag_triggers)."""
    return _finished(dag_builds, "smoke_dag")


@pytest.fixture(scope="session")
def smoke_replay(dag_builds):
    """A second copy in which the smoke DAG ran from scratch on its own, for test_dag's byte-for-byte replay; built
    only where this machine is not expected to give the committed fingerprint, which otherwise checks more."""
    if "smoke_replay" not in dag_builds:
        pytest.skip(
            "this machine is expected to give the committed fingerprint: test_fingerprint compares the smoke DAG's "
            "bytes with the committed ones, which a second build from nothing here could only repeat"
        )
    return _finished(dag_builds, "smoke_replay")


def why_bytes_cannot_match() -> str | None:
    """Why this machine is not expected to give the committed bytes (``replication doctor``'s reason), or None."""
    from replication.checks import doctor

    mismatches = doctor.version_mismatches(doctor.pinned_versions(ROOT / "constraints.txt"))
    expected, why = doctor.expectation(doctor.cpu(), mismatches, ROOT)
    return None if expected else why


@pytest.fixture(scope="session")
def smoke_runs(smoke_dag, smoke_cfg):
    """Run directories of the smoke DAG's training runs, 2 variants x 2 seeds: ``{(variant, seed): run_dir}``.

    The DAG's ``train`` jobs made them with the merged smoke config; ``train.run`` on the same config and seed
    gives the same bytes (test_train), so they stand for directly trained runs. Read-only.
    """
    folder = smoke_dag / smoke_cfg["runs"] / config.config_hash(smoke_cfg)
    return {(v, s): folder / v / f"seed{s}" for v in SMOKE_RUN_VARIANTS for s in SMOKE_RUN_SEEDS}


@pytest.fixture(scope="session")
def runs(smoke_runs):
    """One smoke-trained seed-0 run per variant, ``{variant: run_dir}``, for the recording and figure tests."""
    return {v: smoke_runs[v, 0] for v in SMOKE_RUN_VARIANTS}


# What a copy leaves out where the repository is a release archive (no .git to ask): .gitignore's entries.
ARCHIVE_IGNORED = ("__pycache__", ".pytest_cache", ".ruff_cache", ".snakemake", "results", "build")


def repo_files() -> list[str]:
    """The repository's files as a fresh checkout has them: git's tracked and untracked-but-not-ignored ones, or,
    in a release archive without .git, every file outside .gitignore's folders."""
    if not (ROOT / ".git").exists():
        return sorted(
            str(p.relative_to(ROOT))
            for p in ROOT.rglob("*")
            if p.is_file()
            and not any(part in ARCHIVE_IGNORED or part.endswith(".egg-info") for part in p.relative_to(ROOT).parts)
        )
    return subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()


def copy_repo(dest: Path) -> Path:
    """The tracked and untracked-but-not-ignored files of the repository, as a fresh checkout would have them."""
    for name in repo_files():
        if (ROOT / name).is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, dest / name)
    return dest


def tree_bytes(root: Path) -> dict[str, bytes]:
    """Every file under root (subfolders included), by relative path, with its bytes."""
    return {str(p.relative_to(root)): p.read_bytes() for p in root.rglob("*") if p.is_file()}


def _env(repo: Path) -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(repo)}  # the copy's package, not the installed one


def snakemake(repo: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    """``snakemake *args`` in ``repo`` with that copy's package, as ``python -m snakemake`` runs it: its exit status,
    stdout and stderr; a failure fails the test unless ``check`` is false."""
    run = _snakemake_forked if hasattr(os, "fork") else _snakemake_process
    result = run(repo, list(args))
    if check and result.returncode != 0:
        pytest.fail(f"snakemake {' '.join(args)} failed:\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}")
    return result


def _snakemake_process(repo: Path, args: list[str]) -> subprocess.CompletedProcess:
    cmd = [sys.executable, "-m", "snakemake", *args]
    return subprocess.run(cmd, cwd=repo, capture_output=True, text=True, env=_env(repo))


def _snakemake_forked(repo: Path, args: list[str]) -> subprocess.CompletedProcess:
    """``snakemake.cli.main(args)`` in a child forked from this test process, which imports snakemake once: a fresh
    ``python -m snakemake`` spends about 1.5 of its 2.5 CPU seconds importing it, and the suite starts ~60. The child
    sees what a fresh process would: ``repo`` as its folder, environment and first import path, the copy's package
    imported anew (so a change made in the copy is the code that runs), and its own stdout and stderr files. What
    every invocation imports on its way (its profile's reader, the report module, smart_open with boto3) is imported
    here once too: another 0.25 CPU s a call."""
    import smart_open  # noqa: F401
    import snakemake.cli
    import snakemake.profiles  # noqa: F401
    import snakemake.report  # noqa: F401
    import snakemake.workflow

    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        pid = os.fork()
        if pid == 0:  # the child: never returns into pytest
            code = 1
            try:
                os.dup2(out.fileno(), 1)
                os.dup2(err.fileno(), 2)
                sys.stdout, sys.stderr = (open(fd, "w", closefd=False) for fd in (1, 2))  # noqa: SIM115
                os.chdir(repo)
                os.environ.update(_env(repo))
                for name in [m for m in sys.modules if m == "replication" or m.startswith("replication.")]:
                    del sys.modules[name]
                sys.path.insert(0, str(repo))
                sys.argv = [str(Path(snakemake.__file__).with_name("__main__.py")), *args]  # as `python -m` sets it
                snakemake.workflow.Workflow._rundir = str(repo)  # read from the folder at snakemake's import
                snakemake.cli.main(args)
            except SystemExit as stop:
                code = stop.code if isinstance(stop.code, int) else 0 if stop.code is None else 1
            except BaseException:
                traceback.print_exc()
            finally:
                sys.stdout.flush()
                sys.stderr.flush()
                os._exit(code)
        _, status = os.waitpid(pid, 0)
        out.seek(0)
        err.seek(0)
        return subprocess.CompletedProcess(
            ["snakemake", *args], os.waitstatus_to_exitcode(status), out.read().decode(), err.read().decode()
        )
