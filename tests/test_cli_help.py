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
    assert "<list[" not in out  # a repeatable option reads "<path>...", not a Python type


def test_paragraphs_flow_to_the_terminal(run_cli):
    # the docstring's own line breaks fell mid-sentence at other widths
    code, out, _ = run_cli("drift", "--help", env={"COLUMNS": "200"})
    assert code == 0
    line = next(ln for ln in out.splitlines() if "With --zupt" in ln)
    assert len(line.strip()) > 150  # the source breaks it at about 95 characters


# --- the help in Russian: every text has its translation, and a Russian run shows only Russian

ALL_COMMANDS = [
    *(c for c in COMMANDS if c not in ("calibrate", "dev")),
    "calibrate",
    *(f"calibrate {s}" for s in ("accel", "gyro", "mag", "thermal")),
    "dev",
    "dev check",
]
RU_WORDS = ("Параметры", "Показать эту справку и выйти.", "Использование:")


def _help_texts():
    from imukit.cli import app

    app.register_commands([])
    # after a Russian run the English is kept beside the text (localise_help)
    texts = [
        getattr(holder, "_help_en", None) or getattr(holder, attr)
        for holder, attr in app._help_texts(app.app)
    ]
    return [t for t in texts if isinstance(t, str) and t]


def test_every_help_text_has_its_russian():
    from imukit.cli.help_ru import RU

    texts = _help_texts()
    assert len(set(texts)) > 140  # the walk reaches every command, option and argument
    missing = sorted({t for t in texts if t not in RU})
    assert not missing, "add the Russian to imukit/cli/help_ru.py:\n" + "\n".join(missing)


def test_the_table_holds_no_stale_english():
    # a changed English text leaves its old key behind: the table is kept to the texts in use
    from imukit.cli.help_ru import RU

    stale = sorted(set(RU) - set(_help_texts()))
    assert not stale, stale


def test_the_translation_keeps_options_files_and_examples():
    # what a student types stays as it is: options, file names, the example command lines
    from imukit.cli.help_ru import RU, metavar

    for en, ru in RU.items():
        for word in re.findall(r"--[\w-]+|\b[\w-]+\.(?:csv|json|png|toml|yaml|html)\b", en):
            assert word in ru or metavar(word, "ru") in ru, (word, ru)  # MOTION.csv: ДВИЖЕНИЕ.csv
        for example in re.findall(r"(?:Example|slides): (imukit [^\n]*)", en):
            assert example.rstrip(".") in ru, (example, ru)
        assert en.count("\n\n") == ru.count("\n\n"), ru  # paragraphs as the English has them
        assert re.search("[а-яё]", ru, re.I), ru


@pytest.mark.parametrize("command", ALL_COMMANDS)
def test_help_in_russian(run_cli, command):
    from imukit.cli.help_ru import RU

    code, out, err = run_cli(*command.split(), "--help", "--lang", "ru")
    assert code == 0, err
    for word in RU_WORDS:
        assert word in out, word
    flat = " ".join(out.split())  # rich breaks lines and draws boxes: compare the words
    english = [en for en in RU if len(en) > 30 and " ".join(en.split()[:6]) in flat]
    assert not english, english
    for word in ("Usage:", "Options", "Show this message", "[default:"):
        assert word not in out, word
    # typer's type labels too ("<float>" beside a Russian text), and no "<int range> [x>=1]"
    assert not re.search(r"<(float|int|str|path|file|directory)>|range>", out), out


def test_type_labels_in_english_again_and_segment_takes_n(run_cli):
    code, out, _ = run_cli("drift", "--help", "--lang", "ru")
    assert code == 0 and "<число>" in out and "<путь>" in out
    code, out, _ = run_cli("drift", "--help")
    assert code == 0 and "<float>" in out and "<path>" in out and "<число>" not in out
    # --segment shows N: "<int range> [x>=1]" took a third of an 80-column help
    assert re.search(r"--segment\s+N \[x>=1\]", out) and "int range" not in out


@pytest.mark.parametrize(
    ("command", "options"), [("demo", ("--save", "--save-dir")), ("lesson", ("--html",))]
)
def test_a_file_option_is_labelled_a_path(run_cli, command, options):
    # --save took a file name and was labelled <текст> (a text), beside a Latin FILE.png
    code, out, _ = run_cli(command, "--help", "--lang", "ru")
    assert code == 0 and "FILE" not in out
    for option in options:
        assert re.search(re.escape(option) + r"\s+<путь>", out), (option, out)


def test_english_again_after_russian(run_cli):
    code, out, _ = run_cli("calibrate", "mag", "--help", "--lang", "ru")
    assert code == 0 and "Магнитометр" in out
    code, out, _ = run_cli("calibrate", "mag", "--help")
    assert code == 0
    assert "Usage: imukit calibrate mag [OPTIONS]" in out
    assert "Magnetometer: hard iron" in out and "Show this message and exit." in out
    assert not re.search("[а-яё]", out, re.I), out
    code, out, _ = run_cli("--help")
    assert "Commands" in out and "Read a lesson in the terminal" in out


def test_a_russian_locale_gives_russian_help(run_cli):
    code, out, _ = run_cli("drift", "--help", env={"LANG": "ru_RU.UTF-8"})
    assert code == 0
    assert "Использование: imukit drift" in out and "Дважды проинтегрировать" in out
    code, out, _ = run_cli("drift", "--help", "--lang", "en", env={"LANG": "ru_RU.UTF-8"})
    assert "Double-integrate" in out and "Usage:" in out


@pytest.mark.parametrize(
    "args",
    [("--help", "--lang", "ru"), ("--lang", "ru", "-h"), ("calibrate", "--help", "--lang=ru")],
)
def test_lang_beside_help_where_no_command_takes_it(run_cli, args):
    # the root and the groups have no --lang of their own; with --help it still chooses the language
    code, out, err = run_cli(*args)
    assert code == 0, err
    assert "Команды" in out


@pytest.mark.parametrize("args", [("--help", "--lang", "ru"), ("--help",)], ids=["ru", "en"])
def test_help_imports_no_numpy_and_english_no_table(args):
    import os
    import subprocess
    import sys
    from pathlib import Path

    proc = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "imukit", *args],
        capture_output=True,
        text=True,
        timeout=60,
        env=dict(os.environ, COLUMNS="100", LANG="C.UTF-8"),
        cwd=Path(__file__).resolve().parents[1],
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    names = {ln.rsplit("|", 1)[1].strip() for ln in proc.stderr.splitlines() if "|" in ln}
    assert not {n for n in names if n.split(".")[0] in ("numpy", "matplotlib")}
    assert ("imukit.cli.help_ru" in names) == ("ru" in args)  # the table only for Russian


@pytest.mark.parametrize("lang", ["en", "ru"])
@pytest.mark.parametrize("command", ["record", "live"])
def test_the_source_syntax_keeps_its_brackets(run_cli, command, lang):
    # rich markup read "[@BAUD]" as a tag and dropped it: "serial:PORT | i2c:..."
    code, out, _ = run_cli(command, "--help", "--lang", lang)
    assert code == 0 and "serial:PORT[@BAUD]" in out
