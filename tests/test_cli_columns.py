"""The CLI's help formatter reads the terminal width without importing shutil; the text must not change."""

from __future__ import annotations

import argparse
import shutil

import pytest

from graspopt.cli import _columns, build_parser


@pytest.mark.parametrize("columns", [None, "37", "200", "abc", "0", "-5"])
def test_columns_are_shutils_terminal_width(monkeypatch, columns):
    if columns is None:
        monkeypatch.delenv("COLUMNS", raising=False)
    else:
        monkeypatch.setenv("COLUMNS", columns)
    assert _columns() == shutil.get_terminal_size().columns


@pytest.mark.parametrize("columns", ["40", "120"])
def test_help_text_is_argparses_own(monkeypatch, columns):
    """The whole parser's help with graspopt's formatter equals the same parser's with argparse's stock one."""
    monkeypatch.setenv("COLUMNS", columns)
    parser = build_parser()
    ours = parser.format_help()
    parser.formatter_class = argparse.HelpFormatter
    assert ours == parser.format_help()
    assert max(len(line) for line in ours.splitlines()) <= int(columns)
