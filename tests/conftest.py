"""The tests mirror the packages of ``ressort`` (tests/<package>/...); tests/support/ holds
what they share. This file's folder is on ``sys.path`` (pytest's rootdir conftest), so a
test imports ``support.<module>``; the repository root is on it too (``pythonpath`` in
pyproject.toml), for the baselines of ``bench/``."""
