"""Each action's --help lists its own exit statuses; --no-color goes before or after it."""

from __future__ import annotations

import pytest

from ressort.cli.main import build_parser, main


def _help(capsys, action: str) -> str:
    with pytest.raises(SystemExit):
        main([action, "--help"])
    return capsys.readouterr().out.split("exit status:")[1]


def test_check_help_lists_only_the_statuses_check_exits_with(capsys):
    statuses = _help(capsys, "check")
    assert "every file fine" in statuses
    assert "NOOK" not in statuses and "124" not in statuses and "143" not in statuses


def test_run_help_lists_the_statuses_of_a_run(capsys):
    statuses = _help(capsys, "run")
    assert "NOOK" in statuses and "124" in statuses and "every file fine" not in statuses


def test_upgrade_and_plot_help_list_their_own(capsys):
    upgrade = _help(capsys, "upgrade")
    assert "--check" in upgrade and "NOOK" not in upgrade and "124" not in upgrade
    drawing = _help(capsys, "plot")
    assert "picture" in drawing and "NOOK" not in drawing and "124" not in drawing


@pytest.mark.parametrize("argv", [["--no-color", "check", "x.comm"],
                                  ["check", "x.comm", "--no-color"],
                                  ["run", "--no-color", "x.comm"],
                                  ["bless", "x.comm", "--no-color"],
                                  ["upgrade", "x.comm", "--no-color"],
                                  ["plot", "x.h5", "--no-color"]])
def test_no_color_is_accepted_before_and_after_the_action(argv):
    assert build_parser().parse_args(argv).no_color is True


def test_no_color_defaults_to_colour_allowed():
    assert build_parser().parse_args(["check", "x.comm"]).no_color is False
