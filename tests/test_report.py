"""The Snakemake report, opened in a real browser: its front page, every category and
subcategory, every figure with its caption, and a console without errors.

The browser is Debian's Chromium (``apt-get install chromium``), driven by Playwright's Python
API with ``executable_path`` (no browser download). Where Chromium is absent the test is
skipped with the reason, unless ``PLUGFLOW_BROWSER_TEST=required`` (CI sets it; .ci/run
installs Chromium): then its absence is a failure.
"""

import hashlib
import os
import shutil
from pathlib import Path

import pytest
from conftest import snakemake_run

#: on the worker that runs the recovery tests, whose finished pipeline it shares
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("pipeline")]
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
REQUIRED = os.environ.get("PLUGFLOW_BROWSER_TEST") == "required"
#: the report's front page (workflow/report/workflow.rst)
FRONT = "plugflow: dense granular Poiseuille flow"
#: the categories the test pipeline's figures go to (workflow/rules/*.smk, report(category=...);
#: its config fits no closure, so "Closures" is absent)
CATEGORIES = {"Hydrodynamics", "MD", "Summary"}


def _browser():
    missing = []
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        missing.append("the playwright package (pip install -e '.[test]')")
    if not Path(CHROMIUM).exists():
        missing.append("Chromium (apt-get install chromium)")
    if missing:
        msg = "the report's browser test needs " + " and ".join(missing)
        if REQUIRED:
            pytest.fail(msg + " (PLUGFLOW_BROWSER_TEST=required)")
        pytest.skip(msg)


@pytest.fixture(scope="module")
def report(finished_pipeline):
    _browser()
    d = finished_pipeline
    p = snakemake_run(d, "--report", "report.html")
    assert p.returncode == 0, p.stderr[-3000:]
    return d / "report.html"


def _menu(page):
    """The names of the left panel's entries (categories, or a category's subcategories)."""
    return page.evaluate(
        "() => Array.from(document.querySelectorAll('li > a > span')).map(s => s.textContent)")


def test_every_figure_of_the_report_shows_with_its_caption(report):
    from playwright.sync_api import sync_playwright

    errors, seen = [], {}
    url = report.as_uri()
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        page = browser.new_page(viewport={"width": 1400, "height": 1000})
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: errors.append(str(e)))

        def open_(*path):
            page.goto(url)
            page.get_by_text(FRONT).first.wait_for()
            for name in path:
                page.get_by_role("link", name=name, exact=True).click()

        open_()
        menu = _menu(page)
        assert menu[:3] == ["Workflow", "Statistics", "About"], menu
        cats = menu[3:]
        assert CATEGORIES <= set(cats), cats
        places = []
        for cat in cats:
            open_(cat)
            subs = _menu(page)
            places += [(cat, s) for s in subs] if subs else [(cat,)]
        for place in places:
            open_(*place)
            names = [n.strip() for n in page.locator("tbody tr").all_inner_texts()]
            assert names, f"{' / '.join(place)} lists no file"
            for i, name in enumerate(names):
                row = page.locator("tbody tr").nth(i)
                row.locator("a[iconname=eye]").click()
                seen[name] = _shown(page, name)
                row.locator("a[iconname=information-circle]").click()
                body = page.inner_text("body")
                assert "DESCRIPTION" in body, name
                caption = body.split("DESCRIPTION", 1)[1].split("SIZE", 1)[0].strip()
                # a rendered caption: words, its template filled in
                assert len(caption) > 40 and "{{" not in caption and "snakemake." not in caption, \
                    (name, caption)
                # back to the list by the breadcrumb's last entry
                page.locator("nav a").get_by_text(place[-1], exact=True).click()
        browser.close()
    assert not errors, errors
    # each file shows its own content (a stale figure from the row before would repeat)
    assert len(set(seen.values())) == len(seen), seen
    assert any(n.endswith(".png") for n in seen) and any(n.endswith(".html") for n in seen)


def _shown(page, name: str) -> str:
    """The shown figure (PNG, decoded) or page (HTML, with a table) of ``name``: its hash."""
    base = name.rsplit("/", 1)[-1]
    if name.endswith(".html"):
        frame = page.locator(f"iframe[src*='filename={base}']")
        frame.wait_for()
        inner = page.frame_locator(f"iframe[src*='filename={base}']")
        assert inner.locator("table").count() > 0, name
        return hashlib.sha256(frame.get_attribute("src").encode()).hexdigest()
    img = page.locator(f"img[src*='filename={base}']")
    img.wait_for()
    w, h = img.evaluate("e => [e.naturalWidth, e.naturalHeight]")
    assert w > 100 and h > 100, (name, w, h)  # decoded, not a broken-image icon
    return hashlib.sha256(img.get_attribute("src").encode()).hexdigest()
