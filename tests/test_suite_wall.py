"""The test suite's wall for ``bench --walls``: it times the README's test command, and only on a checkout."""

import sys

import pytest
from conftest import ROOT

from replication.checks.suite_wall import readme_test_command, suite_wall
from replication.errors import ReplicationError


def test_the_timed_command_is_the_readme_s_run_by_this_interpreter():
    assert readme_test_command(ROOT) == [sys.executable, "-m", "pytest", "-n", "2", "--dist", "worksteal"]


def test_a_folder_without_the_readme_and_its_tests_has_no_suite_to_time(tmp_path):
    with pytest.raises(ReplicationError, match="the wall needs a checkout"):
        readme_test_command(tmp_path)


@pytest.mark.parametrize(("status", "summary"), [(0, "3 passed in 0.01s"), (1, "1 failed, 2 passed in 0.01s")])
def test_a_run_of_every_test_is_timed_with_pytest_s_summary_line(tmp_path, status, summary):
    pytest_like = [sys.executable, "-c", f"print('collected 3 items\\n===== {summary} =====');exit({status})"]
    seconds, said = suite_wall(tmp_path, pytest_like)
    assert seconds > 0 and said == summary


def test_a_session_that_could_not_run_every_test_is_an_error_naming_what_it_said(tmp_path):
    message = "import sys; print('ERROR: unrecognized arguments: -n', file=sys.stderr); sys.exit(4)"
    usage_error = [sys.executable, "-c", message]  # pytest's status 4: a usage error
    with pytest.raises(ReplicationError, match="unrecognized arguments: -n"):
        suite_wall(tmp_path, usage_error)
