"""Every command that writes a figure says so in the same words (imukit.i18n.figure_saved)."""

from __future__ import annotations

import pytest

from imukit.i18n import figure_saved

# demo, plot, allan, calibrate, fuse, drift --zupt and altitude say it in
# tests/test_figures.py::test_every_save_takes_size_dpi_and_style, from the run that checks
# their --size and --dpi (one run of each command for both)
_COMMANDS = {
    "live": ("live", "--source", "sim", "--seconds", "1"),
}


def _args(command: str, tmp_path) -> list[str]:
    from imukit import datasets

    names = set(datasets.names())
    return [
        str(datasets.path(a)) if a in names else a.format(tmp=tmp_path) for a in _COMMANDS[command]
    ]


def test_the_wording_in_both_languages():
    assert figure_saved("a/b.png").render("en") == "figure saved to a/b.png"
    assert figure_saved("a/b.png").render("ru") == "рисунок сохранён в a/b.png"


@pytest.mark.slow
@pytest.mark.parametrize("lang", ["en", "ru"])
def test_demo_says_it_as_the_others_do(run_cli, tmp_path, lang):
    out_png = tmp_path / "g.png"
    code, out, err = run_cli("demo", "gyro", "--save", out_png, "--lang", lang)
    assert code == 0, err
    assert figure_saved(out_png).render(lang) in out.splitlines(), (out, err)
    assert "saved" not in err and "сохранено" not in err


@pytest.mark.slow
@pytest.mark.parametrize("command", list(_COMMANDS))
def test_every_figure_saving_command_words_it_the_same(command, run_cli, tmp_path):
    out_png = tmp_path / "f.png"
    lang = "ru" if len(command) % 2 else "en"  # both languages across the set
    code, out, err = run_cli(*_args(command, tmp_path), "--save", out_png, "--lang", lang)
    assert code == 0, err
    assert out_png.stat().st_size > 1000
    assert figure_saved(out_png).render(lang) in out.splitlines(), (out, err)


@pytest.mark.slow
def test_demo_all_says_it_for_each_figure(run_cli, tmp_path, monkeypatch):
    from imukit.plots import registry

    monkeypatch.setattr(registry, "DEMOS", registry.DEMOS[:2])
    code, out, err = run_cli("demo", "--all", "--save-dir", tmp_path, "--lang", "ru")
    assert code == 0, err
    for d in registry.DEMOS[:2]:
        assert figure_saved(tmp_path / f"{d.name}.png").render("ru") in out.splitlines()
