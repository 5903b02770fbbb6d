"""The committed fingerprint: the smoke DAG rebuilt here gives the committed bytes, file for file, under the numeric
profile; and the profile itself is in effect, recorded, and refuses what would break it."""

import json
import os
import platform
import subprocess
import sys

import pytest
from conftest import ROOT, why_bytes_cannot_match

from replication import numeric_profile
from replication.checks import doctor, fingerprint

PROFILE = numeric_profile.in_effect()["name"]
COMMITTED = fingerprint.path_for(PROFILE, doctor.cpu()["vendor"], ROOT)


@pytest.mark.slow
def test_the_smoke_dag_gives_the_committed_bytes(smoke_dag):
    reason = why_bytes_cannot_match()
    if reason:
        pytest.skip(reason)
    lines = fingerprint.differences(fingerprint.read(COMMITTED), fingerprint.hashes(smoke_dag / "results" / "smoke"))
    assert not lines, (
        f"the smoke DAG's outputs differ from {COMMITTED.relative_to(ROOT)} on this machine "
        f"({doctor.cpu()['model']}):\n" + "\n".join(lines)
    )


def test_the_fingerprint_names_every_file_that_differs_is_missing_or_new():
    expected = {"./a.csv": "1", "./b.csv": "2", "./c.csv": "3"}
    actual = {"./a.csv": "1", "./b.csv": "9", "./d.csv": "4"}
    assert fingerprint.differences(expected, actual) == ["differs: ./b.csv", "missing: ./c.csv", "new:     ./d.csv"]
    assert fingerprint.differences(expected, expected) == []


def test_the_fingerprint_leaves_out_what_differs_between_identical_runs(tmp_path):
    results = tmp_path / "results"
    for name in ("figures/claims.csv", "runs/h/seed0/provenance.json", "recordings/a.rrd", "logs/x.log"):
        (results / name).parent.mkdir(parents=True, exist_ok=True)
        (results / name).write_text(name)
    assert list(fingerprint.hashes(results)) == ["./figures/claims.csv"]
    (tmp_path / "fp.sha256").write_text(fingerprint.to_text(fingerprint.hashes(results), "made here"))
    assert fingerprint.read(tmp_path / "fp.sha256") == fingerprint.hashes(results)


def test_the_profile_is_in_effect_in_the_tests_and_pinned_before_numpy_loads():
    assert numeric_profile.problems() == []
    assert os.environ.get(numeric_profile.PROFILE_VARIABLE, numeric_profile.DEFAULT) == PROFILE
    for variable, value in numeric_profile.PROFILES[PROFILE].items():
        assert os.environ[variable] == value
    assert "ONEDNN_MAX_CPU_ISA" not in numeric_profile.PROFILES["avx2"], "oneDNN is not on this project's path"


def _python(code: str, **env: str) -> subprocess.CompletedProcess:
    clean = {k: v for k, v in os.environ.items() if k not in numeric_profile.PROFILES["avx2"]}
    clean.pop(numeric_profile.PROFILE_VARIABLE, None)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env={**clean, **env})


@pytest.mark.slow
def test_a_job_sees_the_profile_before_numpy_and_torch_load():
    code = (
        "import replication, numpy, torch, json, os;"
        "from numpy._core._multiarray_umath import __cpu_dispatch__ as d;"
        "print(json.dumps([os.environ['MKL_CBWR'], torch.backends.cpu.get_cpu_capability()]))"
    )
    result = _python(code)
    assert result.returncode == 0, result.stderr
    mkl, capability = json.loads(result.stdout)
    assert mkl == "AVX2"
    if platform.machine() in doctor.X86_64 and doctor.cpu()["features"]["AVX2"]:
        assert capability == "AVX2", "ATen takes its AVX2 kernels, on an AVX-512 CPU too"


@pytest.mark.slow
def test_every_run_of_the_smoke_dag_records_its_numeric_profile(smoke_dag):
    records = [json.loads(p.read_text()) for p in (smoke_dag / "results" / "smoke").rglob("provenance.json")]
    assert len(records) == 5  # 2 critics x 2 seeds, and the imitation reference
    assert all(r["numeric_profile"] == numeric_profile.in_effect() for r in records)


@pytest.mark.parametrize(
    ("env", "message"),
    [
        ({"REPLICATION_NUMERIC_PROFILE": "fast"}, "REPLICATION_NUMERIC_PROFILE: got 'fast', expected one of"),
        ({"MKL_CBWR": "AUTO"}, "MKL_CBWR: the environment sets 'AUTO', numeric profile 'avx2' pins 'AVX2'"),
    ],
)
def test_a_command_without_the_profile_stops_naming_the_variable(env, message):
    result = _python("import sys; from replication.cli import main; sys.exit(main(['fingerprint', 'none']))", **env)
    assert result.returncode == 2
    assert message in result.stderr and len(result.stderr.strip().splitlines()) == 1


def test_a_library_loaded_before_the_profile_is_named():
    result = _python("import numpy, sys; from replication.cli import main; sys.exit(main(['fingerprint', 'none']))")
    assert result.returncode == 2
    assert "NPY_DISABLE_CPU_FEATURES: numpy was imported before the numeric profile could set it" in result.stderr


def test_the_native_opt_out_is_marked_exploratory():
    result = _python(
        "import json, replication; print(json.dumps(replication.numeric_profile.in_effect()))",
        REPLICATION_NUMERIC_PROFILE="native",
    )
    assert json.loads(result.stdout) == {"name": "native", "variables": {}, "exploratory": True}


@pytest.mark.slow
def test_doctor_reports_where_the_profile_is_not_in_effect():
    result = _python("import sys; from replication.cli import main; sys.exit(main(['doctor']))", MKL_CBWR="AUTO")
    assert result.returncode == 0
    assert "committed bytes expected here: no: the numeric profile is not in effect: MKL_CBWR" in result.stdout


def test_doctor_says_whether_this_machine_should_give_the_committed_bytes():
    text, expected = doctor.report(ROOT)
    assert "profile:   avx2" in text or PROFILE != "avx2"
    assert f"committed bytes expected here: {'yes' if expected else 'no'}" in text
    assert expected == (why_bytes_cannot_match() is None)


def test_a_fingerprint_is_expected_on_its_vendor_s_cpus_and_on_no_other_vendor_s():
    made = fingerprint.vendors(PROFILE, ROOT)
    assert made, f"no fingerprint of profile {PROFILE!r} committed"
    machine = {"arch": "x86_64", "model": "a CPU", "features": dict.fromkeys(doctor.SHOWN_FEATURES, True)}
    for vendor in made:
        assert vendor in doctor.made_on(fingerprint.path_for(PROFILE, vendor, ROOT)), "the file names its maker"
        assert doctor.expectation({**machine, "vendor": vendor}, [], ROOT)[0]
    expected, why = doctor.expectation({**machine, "vendor": "HygonGenuine"}, [], ROOT)
    assert not expected
    assert f"made on a HygonGenuine CPU is committed ({PROFILE}.HygonGenuine.sha256; made on: {', '.join(made)})" in why
