"""The 3-D grasp pages and the demo report page in a real browser: headless Debian chromium over CDP.

Chromium comes from Debian's ``chromium`` package, installed by :func:`tests.chromium_support.ensure_chromium`
when missing and root (skipped with the reason otherwise). WebGL runs on SwiftShader: chromium 156 with ``--disable-gpu``
still falls back to software WebGL on its own, but logs that this fallback is deprecated and will be removed;
``--enable-unsafe-swiftshader`` (with ``--use-angle=swiftshader``) opts in explicitly and silences it. Screenshots are kept in ``$GRASPOPT_SCREENSHOTS`` when set.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from graspopt.cli import main
from graspopt.viz.scene import COLORS
from tests import chromium_support as cs

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[1]
# a visible part: the gripper's orange and the object's blue each cover at least this many pixels of 1200x800
# (the legend's colour swatches are 10 x 10 px, far below it)
MIN_PIXELS = 1500
READY = "document.body.dataset.graspoptReady === '1'"  # set by the page two frames after its last command
MIN_PIXELS_FRAME = 600  # in the index page's 760 x 460 frame (two legends' swatches give ~200 px)


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    exe = cs.ensure_chromium()
    if exe is None:
        pytest.skip(f"headless chromium unavailable: {cs.REASON}")
    p = cs.Page(exe, tmp_path_factory.mktemp("chromium-profile"))
    yield p
    p.close()


def _shots(tmp_path: Path) -> Path:
    d = Path(os.environ.get("GRASPOPT_SCREENSHOTS") or tmp_path)
    d.mkdir(parents=True, exist_ok=True)
    return d


@pytest.mark.parametrize("problem", ["stu_melon", "sushi_rice"])
def test_grasp_page_renders(page, tmp_path, problem):
    html = tmp_path / "grasp.html"
    assert main(["view", str(ROOT / "problems" / f"{problem}.toml"), "-o", str(html)]) == 0
    text = html.read_text()
    assert not re.search(r"<(script|link|img|iframe)\b[^>]*\b(src|href)=", text)  # nothing loaded from elsewhere
    page.open(html.as_uri(), ready=READY)
    assert page.errors() == []
    assert page.evaluate("document.querySelectorAll('#meshcat-pane canvas').length") == 1
    assert (
        "vacuum_kpa" in page.evaluate("document.getElementById('graspopt-legend').innerText") or problem != "stu_melon"
    )
    shot = page.screenshot(_shots(tmp_path) / f"grasp_{problem}.png")
    assert not cs.blank(shot)
    assert cs.colour_pixels(shot, COLORS["gripper"]) > MIN_PIXELS
    assert cs.colour_pixels(shot, COLORS["object"]) > MIN_PIXELS


def test_index_page_renders(page, tmp_path):
    out = tmp_path / "demo"
    assert main(["demo", "--out", str(out), "--only", "view"]) == 0
    index = out / "index.html"
    text = index.read_text()
    for name in ("grasp_stu_melon.html", "grasp_sushi_rice.html", "grasp_pet_sheet.html"):
        assert f'src="{name}"' in text
    page.open(index.as_uri(), settle=1.5)
    assert page.errors() == []
    n_frames = page.evaluate("document.querySelectorAll('iframe').length")
    assert n_frames == 4
    # file:// frames are cross-origin to their parent: what they drew is checked on the screenshot
    page.evaluate("document.querySelector('iframe').scrollIntoView()")
    page.pump(1.5)
    shot = page.screenshot(_shots(tmp_path) / "index.png")
    assert not cs.blank(shot)
    assert cs.colour_pixels(shot, COLORS["gripper"]) > MIN_PIXELS_FRAME
    assert cs.colour_pixels(shot, COLORS["object"]) > MIN_PIXELS_FRAME


@pytest.mark.slow
@pytest.mark.parametrize("problem", sorted(p.stem for p in (ROOT / "problems").glob("*.toml")))
def test_every_shipped_problem_renders(page, tmp_path, problem):
    """Every shipped STU and fluid-gripper problem (``make slow``: ~5-10 s a page under SwiftShader)."""
    html = tmp_path / "grasp.html"
    assert main(["view", str(ROOT / "problems" / f"{problem}.toml"), "-o", str(html)]) == 0
    page.open(html.as_uri(), ready=READY)
    assert page.errors() == []
    shot = page.screenshot(_shots(tmp_path) / f"grasp_{problem}.png")
    assert not cs.blank(shot)
    assert cs.colour_pixels(shot, COLORS["gripper"]) > MIN_PIXELS
    assert cs.colour_pixels(shot, COLORS["object"]) > MIN_PIXELS
