"""The ``imukit`` command: one typer app, one module per command group.

Each module in COMMAND_MODULES has ``register(app)``; modules import only typer
and the standard library at the top, so ``imukit --help`` stays fast, and
``imukit CMD`` imports only the module of CMD. Library imports (numpy,
matplotlib) happen inside the commands.
"""

from __future__ import annotations

import importlib
import inspect
import os
import sys

import typer

from imukit.cli.faststart import FastStartGroup

# module -> the commands it registers; `imukit CMD` imports only CMD's module (start-up
# time), `imukit --help` imports them all, in this order.
COMMAND_MODULES = {
    "imukit.cli.lesson": ("lesson", "demo"),
    "imukit.cli.data": ("simulate", "info", "plot", "sensors", "datasets"),
    "imukit.cli.noise": ("allan", "drift", "altitude"),
    "imukit.cli.calibrate": ("calibrate", "apply"),
    "imukit.cli.fuse": ("fuse",),
    "imukit.cli.devices": ("devices", "record", "import"),
    "imukit.cli.live": ("live",),
    "imukit.cli.exercises": (
        *("init", "exercises", "check", "next", "watch"),
        *("hint", "reset", "solution", "grade", "dev"),
    ),
}
_registered: set[str] = set()

app = typer.Typer(
    name="imukit",
    cls=FastStartGroup,
    help=(
        "A course kit for MEMS inertial sensors: lessons, exercises, a simulator, "
        "calibration, noise analysis and orientation fusion.\n\n"
        "Example: imukit lesson 1"
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode="rich",
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value: bool) -> None:
    if value:
        from imukit import __version__

        typer.echo(f"imukit {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """A course kit for MEMS inertial sensors. Example: imukit lesson 1"""


def register_commands(argv: list[str] | None = None) -> None:
    """Register the module of the command in ``argv``, or every module when it names none."""
    first = next((a for a in (argv or []) if not a.startswith("-")), None)
    wanted = [m for m, names in COMMAND_MODULES.items() if first in names] or list(COMMAND_MODULES)
    if len(wanted) == 1 and _registered and _registered != {wanted[0]}:
        wanted = list(COMMAND_MODULES)  # keep --help order stable once several are in
    new = [name for name in wanted if name not in _registered]
    for name in new:
        importlib.import_module(name).register(app)
        _registered.add(name)
    if new:
        _tidy_help(app)


def _reflow(text: str) -> str:
    """Docstring paragraphs as flowing text: typer's rich mode keeps the source's line breaks,
    which then fall mid-sentence at another terminal width. Lists and indented lines stay."""
    out = []
    for para in inspect.cleandoc(text).split("\n\n"):
        lines = para.split("\n")
        if any(ln.startswith((" ", "-", "*", "•", "\b")) for ln in lines):
            out.append(para)
        else:
            out.append(" ".join(ln.strip() for ln in lines))
    return "\n\n".join(out)


def _flag_type(option, ctx):
    # typer shows "<bool>" after a flag, which takes no value ("--zupt", not "--zupt true")
    return None if option.is_flag else _type_label(_option_type(option, ctx))


def _argument_type(argument, ctx):
    return _type_label(_arg_type(argument, ctx))


def _type_label(label):
    from imukit.cli import help_ru  # only when a help is shown

    return help_ru.type_label(label)


_option_type = typer.core.TyperOption.display_type_rich
_arg_type = typer.core.TyperArgument.display_type_rich
typer.core.TyperOption.display_type_rich = _flag_type
typer.core.TyperArgument.display_type_rich = _argument_type


def _tidy_help(typer_app: typer.Typer) -> None:
    """Reflow every command's help (``_reflow``)."""
    for info in typer_app.registered_commands:  # (the root's help is the app's own help=)
        doc = info.help or inspect.getdoc(info.callback)
        if doc:
            info.help = _reflow(doc)
    for group in typer_app.registered_groups:
        _tidy_help(group.typer_instance)


def _help_texts(typer_app: typer.Typer):
    """Every help text of the app as (holder, attribute): the app's own (a group's), each
    command's, each parameter's (the root's --version too)."""
    yield typer_app.info, "help"
    callbacks = [typer_app.registered_callback, *typer_app.registered_commands]
    for info in filter(None, callbacks):
        if info is not typer_app.registered_callback:
            yield info, "help"
        for p in inspect.signature(info.callback).parameters.values():
            if getattr(p.default, "help", None):
                yield p.default, "help"
    for group in typer_app.registered_groups:
        yield from _help_texts(group.typer_instance)


def localise_help(lang: str) -> None:
    """Show --help in ``lang``: every help text of the registered commands from the table in
    ``cli/help_ru.py`` (the English is kept, so a later run in English gets it back)."""
    from imukit.i18n import tr

    if tr("en", "ru", lang) == getattr(app, "_help_lang", "en"):
        return  # already in that language (an English run never imports the table)
    from imukit.cli import help_ru

    for holder, attr in _help_texts(app):
        en = getattr(holder, "_help_en", None)
        if en is None:
            en = getattr(holder, attr)
            if not isinstance(en, str) or not en:
                continue  # none, or typer's placeholder for "not given"
            holder._help_en = en
        setattr(holder, attr, tr(en, help_ru.RU.get(en, en), lang))
    help_ru.panels(lang)
    app._help_lang = tr("en", "ru", lang)


GROUPS = ("calibrate", "dev")  # the commands that hold subcommands (tests check the list)


def _lang_placed(args: list[str]) -> list[str]:
    """``--lang ru`` where a command takes it: every command has --lang (a group's, such as
    calibrate's, on its subcommands), the root and the groups have none. Given before the
    command (``imukit --lang ru info f.csv``, ``imukit calibrate --lang ru accel f.csv``) it
    moves to the end, where it reaches the command whatever its depth; given to the root or a
    group alone (``imukit --lang ru``, ``imukit calibrate --lang ru``) it leaves the words,
    which then show that help (its language is read from the words: localise_help)."""
    out, lang, in_group = [], [], False
    i = 0
    while i < len(args):
        a = args[i]
        if a == "--lang" and i + 1 < len(args) and not args[i + 1].startswith("-"):
            lang, i = args[i : i + 2], i + 2
            continue
        if a.startswith("--lang="):
            lang, i = [a], i + 1
            continue
        if a == "--":
            return args
        out.append(a)
        i += 1
        if a.startswith("-"):
            continue
        if a in GROUPS and not in_group:
            in_group = True
            continue
        return [*out, *args[i:], *lang] if lang else args  # the command is reached
    return out  # the root or a group alone: its help


def _help_without_lang(args: list[str]) -> list[str]:
    """``imukit --help --lang ru``, ``imukit calibrate -h --lang ru``: the help's language is
    read from the words (localise_help), so --lang leaves them; the root and the groups
    (calibrate, dev) take no --lang of their own and would refuse it."""
    if not {"--help", "-h"} & set(args):
        return args
    out, skip = [], False
    for a in args:
        if skip or a.startswith("--lang="):
            skip = False
        elif a == "--lang":
            skip = True
        else:
            out.append(a)
    return out


def _os_message(exc: OSError):
    """A missing file, a folder where a file was expected, no permission: one line each."""
    from imukit.i18n import Text

    name = exc.filename or ""
    if isinstance(exc, FileNotFoundError):
        return Text("{f}: no such file or folder", "{f}: нет такого файла или папки", f=name)
    if isinstance(exc, PermissionError):
        return Text("{f}: permission denied", "{f}: нет прав доступа", f=name)
    if isinstance(exc, NotADirectoryError):
        return Text(
            "{f}: a part of this path is a file, not a folder",
            "{f}: часть этого пути — файл, а не папка",
            f=name,
        )
    if isinstance(exc, IsADirectoryError):
        return Text(
            "{f}: this is a folder; give a file name", "{f}: это папка; укажите имя файла", f=name
        )
    return Text(f"{name}: {exc.strerror}" if name and exc.strerror else str(exc))


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the app; turn imukit's errors into one line and exit code 1.

    The message is printed in the run's language (the command's --lang, else the locale).
    """
    from imukit.cli import common, usage
    from imukit.errors import ImukitError
    from imukit.i18n import Text

    args = list(sys.argv[1:] if argv is None else argv)
    common.start_run()
    given_lang = usage.lang_in(args)  # before the words are moved: for the help and an error
    if (bad := usage.bad_lang(args)) is not None:
        _fail(common.unknown_lang(bad))
    if usage.lang_without_value(args):  # the root and the groups would say "no option --lang"
        _fail(Text("--lang needs a value: en or ru", "--lang: укажите язык, en или ru"), code=2)
    help_lang = given_lang or common.run_lang()
    args = _help_without_lang(_lang_placed(args))
    commands = [c for names in COMMAND_MODULES.values() for c in names]
    if (unknown := usage.unknown_command(args, commands)) is not None:
        _fail(unknown, code=2, lang=given_lang)
    try:
        register_commands(args)
        localise_help(help_lang)
        # not standalone: click's usage errors come here, to be one line in the reader's language
        code = app(args=args, prog_name="imukit", standalone_mode=False)
    except usage.click_exceptions().NoArgsIsHelpError as exc:
        # typer has printed the help already (a rich console); plain click has it as the message
        if exc.format_message().strip():
            sys.stdout.write(exc.format_message() + "\n")
        raise SystemExit(exc.exit_code) from None
    except usage.click_exceptions().ClickException as exc:
        path = usage.command_path(typer.main.get_command(app), args)
        _fail(usage.message(exc, path), code=exc.exit_code, lang=given_lang)
    except typer.Abort:  # a prompt answered with Ctrl-D or Ctrl-C
        _fail(Text("interrupted", "прервано"), code=130)
    except ImukitError as exc:
        # --lang may be unparsed yet (an option's callback refused its value): read it from argv
        _fail(common.about_input(exc.text, args), lang=common.parsed_lang() or given_lang)
    except KeyboardInterrupt:
        _fail(Text("interrupted", "прервано"), code=130)
    except OSError as exc:
        _fail(_os_message(exc))
    except Exception as exc:  # a bug: still one line, the traceback only on request
        if os.environ.get("IMUKIT_DEBUG"):
            raise
        _fail(
            Text(
                "internal error: {what} (set IMUKIT_DEBUG=1 for the traceback, and please report it)",
                "внутренняя ошибка: {what} (задайте IMUKIT_DEBUG=1, чтобы увидеть трассировку, и сообщите о ней)",
                what=f"{exc.__class__.__name__}: {exc}",
            )
        )
    else:  # as click's standalone mode did: always exit, with typer.Exit's code if any
        if code == 130:  # typer turned a Ctrl-C (or grade's SIGTERM) into this code, silently
            _fail(Text("interrupted", "прервано"), code=130)
        raise SystemExit(code if isinstance(code, int) else 0)


def _fail(message, code: int = 1, lang: str | None = None) -> None:
    from imukit.cli.common import run_lang
    from imukit.i18n import Text

    line = Text("imukit: error: {m}", "imukit: ошибка: {m}", m=message).render(lang or run_lang())
    sys.stderr.write(line + "\n")
    sys.stderr.flush()
    raise SystemExit(code)
