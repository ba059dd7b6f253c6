"""Every command's --help reads as written: rich turns ``:name:`` into an emoji (``i2c:BUS:CHIP``
became ``i2c🚌CHIP``), so no help text may contain one."""

from __future__ import annotations

import re

import pytest

from imukit.cli.app import COMMAND_MODULES

# the emoji blocks rich's replacement draws from
EMOJI = re.compile("[\U0001f000-\U0001faff\u2600-\u27bf\u2b50\u2b55]")
COMMANDS = sorted({c for names in COMMAND_MODULES.values() for c in names})


@pytest.mark.parametrize("command", COMMANDS)
def test_help_has_no_emoji(run_cli, command):
    code, out, err = run_cli(*command.split(), "--help")
    assert code == 0, err
    assert not EMOJI.search(out), EMOJI.findall(out)


def test_the_check_finds_what_rich_draws():
    from io import StringIO

    from rich.console import Console

    buf = StringIO()
    Console(file=buf, width=80).print("i2c:BUS:CHIP")
    assert EMOJI.search(buf.getvalue())


@pytest.mark.parametrize("command", COMMANDS)
def test_flags_show_no_value(run_cli, command):
    # a flag takes no value: "--zupt <bool>" read as if it wanted "--zupt true", which fails
    code, out, _ = run_cli(*command.split(), "--help")
    assert code == 0 and "<bool>" not in out


def test_paragraphs_flow_to_the_terminal(run_cli):
    # the docstring's own line breaks fell mid-sentence at other widths
    code, out, _ = run_cli("drift", "--help", env={"COLUMNS": "200"})
    assert code == 0
    line = next(ln for ln in out.splitlines() if "With --zupt" in ln)
    assert len(line.strip()) > 150  # the source breaks it at about 95 characters
