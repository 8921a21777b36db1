"""The documentation site: its reference pages agree with the code, it builds strictly, and three of
its pages render in headless Chromium."""

from __future__ import annotations

import argparse
import importlib.util
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SPEC = importlib.util.spec_from_file_location("make_docs_reference", REPO / "scripts/make_docs_reference.py")
reference = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(reference)

SHOTS = {"index": "gesture-gym", "teach/lesson-plan": "The 45-minute lesson",
         "reference/commands": "Commands and flags"}
WIDTH, HEIGHT = 1280, 900
INDIGO = (0x40, 0x51, 0xB5)  # Material's "indigo" primary: the header bar


@pytest.mark.parametrize("page", sorted(reference.PAGES))
def test_the_reference_page_is_the_codes(page: str) -> None:
    path = reference.PAGES[page]
    written = path.read_text(encoding="utf-8") if path.exists() else ""
    assert written == reference.pages()[page], (
        f"{path.relative_to(REPO)} differs from what the code says (a flag, a key or a help text "
        f"changed): run `{reference.COMMAND}` and commit the page")


def test_the_commands_page_follows_the_parser(monkeypatch: pytest.MonkeyPatch) -> None:
    import gesture_gym.cli as cli

    built = cli.build_parser

    def with_a_new_flag() -> argparse.ArgumentParser:
        parser = built()
        sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        sub.choices["demo"].add_argument("--brand-new", metavar="N", help="a flag | with a bar, %(default)s",
                                         default=7)
        return parser

    monkeypatch.setattr(cli, "build_parser", with_a_new_flag)
    page = reference.commands_page()
    assert "| `--brand-new` | `N` | a flag \\| with a bar, 7 |" in page
    demo = page.split("\n## demo\n", 1)[1].split("\n## ", 1)[0]
    assert "--brand-new" in demo and page.count("--brand-new") == 1
    for flag in ("--agent-delay", "--until-competent", "--grid", "--allow-partial"):
        assert f"`{flag}`" in page, flag


def test_every_flag_of_every_command_is_on_the_page() -> None:
    from gesture_gym.cli import build_parser

    page = reference.PAGES["commands"].read_text(encoding="utf-8")
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, parser in sub.choices.items():
        section = page.split(f"\n## {name}\n", 1)[1].split("\n## ", 1)[0]
        for action in parser._actions:
            for flag in action.option_strings:
                if flag not in ("-h", "--help") and action.help != argparse.SUPPRESS:
                    assert f"`{flag}`" in section, (name, flag)


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The site, built by `mkdocs build --strict` from the checkout into a temporary folder."""
    if importlib.util.find_spec("mkdocs") is None or importlib.util.find_spec("material") is None:
        pytest.skip('mkdocs-material is not installed: `.venv/bin/pip install -e ".[docs]"` '
                    "(the README's test command installs it)")
    out = tmp_path_factory.mktemp("site")
    done = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(out)],
                          cwd=REPO, capture_output=True, text=True, timeout=300, check=False,
                          env={**os.environ, "NO_MKDOCS_2_WARNING": "1"})
    assert done.returncode == 0, done.stderr[-3000:]
    return out


def test_the_site_builds_strictly_with_every_page(site: Path) -> None:
    pages = {p.relative_to(REPO / "docs").with_suffix(".html").as_posix()
             for p in (REPO / "docs").rglob("*.md")}
    built = {p.relative_to(site).as_posix() for p in site.rglob("*.html")}
    assert pages <= built, sorted(pages - built)
    assert (site / "screens" / "versus.png").is_file()  # the pictures are carried along


def _chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if path := shutil.which(name):
            return path
    pytest.skip("no headless Chromium on this machine: `apt-get install -y chromium` (.ci/run does)")


@pytest.mark.parametrize("page", sorted(SHOTS))
def test_a_built_page_renders_in_chromium(site: Path, page: str, tmp_path: Path) -> None:
    import pygame

    chromium = _chromium()
    url = (site / f"{page}.html").as_uri()
    base = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
            f"--window-size={WIDTH},{HEIGHT}", f"--user-data-dir={tmp_path / 'profile'}"]
    dom = subprocess.run([*base, "--dump-dom", url], capture_output=True, text=True, timeout=120, check=False)
    assert dom.returncode == 0, dom.stderr[-2000:]
    assert f">{SHOTS[page]}<" in dom.stdout.replace('<a class="headerlink"', "<")  # the page's own title
    assert 'class="md-nav__link' in dom.stdout  # Material's navigation was laid out
    shot = tmp_path / "shot.png"
    done = subprocess.run([*base, f"--screenshot={shot}", url], capture_output=True, text=True,
                          timeout=120, check=False)
    assert done.returncode == 0 and shot.is_file(), done.stderr[-2000:]
    img = pygame.image.load(str(shot))
    assert img.get_size() == (WIDTH, HEIGHT)
    header = [img.get_at((x, 10))[:3] for x in range(300, WIDTH - 300, 40)]
    assert all(sum(abs(a - b) for a, b in zip(c, INDIGO, strict=True)) < 30 for c in header), header
    body = [img.get_at((x, y))[:3] for x in range(300, 980, 4) for y in range(100, HEIGHT, 6)]
    dark = sum(1 for c in body if max(c) < 120)
    white = sum(1 for c in body if min(c) > 240)
    assert white > len(body) // 3, "the page's body is not on white: the theme's styles did not load"
    assert dark > len(body) // 200, "no text was drawn in the page's body"


def test_the_readme_links_resolve_and_its_test_command_is_cis() -> None:
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    links = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", readme)
    local = [link for link in links if "://" not in link]
    assert local, "the README links into docs/"
    missing = [link for link in local if not (REPO / link).exists()]
    assert not missing, f"README links to files that do not exist: {missing}"
    test_command = next(line for line in readme.splitlines() if "python -m pytest -q" in line)
    ci = (REPO / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    steps = [line for line in ci if line.startswith((".venv", "python3", "bash", "NO_MKDOCS"))]
    assert steps == [test_command], (  # CI runs the README's test command and nothing beside it
        f"README's test command and .ci/run disagree: make them one command ({steps})")
    assert test_command in (REPO / "docs" / "install.md").read_text(encoding="utf-8")


def test_the_keys_card_prints_on_one_sheet(site: Path, tmp_path: Path) -> None:
    pdf = tmp_path / "keys.pdf"
    done = subprocess.run([_chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--no-pdf-header-footer",
                           f"--user-data-dir={tmp_path / 'profile'}", f"--print-to-pdf={pdf}",
                           (site / "reference" / "keys.html").as_uri()],
                          capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 0 and pdf.is_file(), done.stderr[-2000:]
    pages = len(re.findall(rb"/Type\s*/Page(?!s)", pdf.read_bytes()))
    assert pages == 1, f"the keys card prints on {pages} sheets (docs/stylesheets/print.css)"


def test_the_readme_table_has_every_command() -> None:
    from gesture_gym.cli import build_parser

    readme = (REPO / "README.md").read_text(encoding="utf-8")
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    missing = [name for name in sub.choices if f"| `gesture-gym {name}" not in readme]
    assert not missing, f"README's commands table has no row for: {missing}"
