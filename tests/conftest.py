"""The tests mirror the packages of ``ressort`` (tests/<package>/...); tests/support/ holds
what they share. This file's folder is on ``sys.path`` (pytest's rootdir conftest), so a
test imports ``support.<module>``; the repository root is on it too (``pythonpath`` in
pyproject.toml), for the baselines of ``bench/``."""


import pytest  # noqa: E402


@pytest.fixture(autouse=True)
def _suite_durations_apart(tmp_path_factory, monkeypatch):
    """The durations a suite records (``ressort.cli.durations``) go to a file of the
    test session's, not to the user's cache, also for the processes a test starts."""
    monkeypatch.setenv("RESSORT_SUITE_DURATIONS",
                       str(tmp_path_factory.getbasetemp() / "suite-durations.json"))
