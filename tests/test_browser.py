"""A person's view: JupyterLab in headless Chromium opens notebook 00, runs all cells, moves a
slider and sees the figure change, with no error output on the page.

Needs Debian's ``chromium`` (never ``playwright install``). Outside CI the test is skipped when
Chromium is missing; in CI (``CI`` set) a missing Chromium is a failure, not a skip.
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
NOTEBOOK = REPO / "notebooks" / "00_overview.ipynb"
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"

pytestmark = pytest.mark.browser


def _chromium_or_skip():
    if Path(CHROMIUM).exists():
        return CHROMIUM
    if os.environ.get("CI"):
        pytest.fail("CI must install Debian's chromium for the browser test (apt-get install chromium)")
    pytest.skip("Debian's chromium is not installed (apt-get install chromium)")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def lab(tmp_path):
    """A JupyterLab server on loopback serving a scratch copy of notebook 00."""
    work = tmp_path / "work"
    work.mkdir()
    shutil.copy(NOTEBOOK, work / NOTEBOOK.name)  # Run All must never write into the repo
    settings = tmp_path / "settings" / "@jupyterlab" / "apputils-extension"
    settings.mkdir(parents=True)
    (settings / "notification.jupyterlab-settings").write_text(
        json.dumps({"fetchNews": "false", "checkForUpdates": False}))
    port, token = _free_port(), "ppbook-browser-test"
    env = dict(os.environ, JUPYTER_RUNTIME_DIR=str(tmp_path / "runtime"),
               JUPYTERLAB_SETTINGS_DIR=str(tmp_path / "settings"),
               JUPYTERLAB_WORKSPACES_DIR=str(tmp_path / "workspaces"), MPLBACKEND="",
               PPBOOK_FAST="1")
    cmd = [sys.executable, "-m", "jupyterlab", "--no-browser", "--allow-root", f"--port={port}",
           "--ip=127.0.0.1", f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={work}",
           f"--LabApp.workspaces_dir={tmp_path / 'workspaces'}", "--ServerApp.open_browser=False"]
    log = (tmp_path / "lab.log").open("w")
    proc = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT)
    base = f"http://127.0.0.1:{port}"
    try:
        for _ in range(120):
            try:
                urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=1)
                break
            except OSError:
                time.sleep(0.5)
        else:
            pytest.fail(f"JupyterLab did not start: {(tmp_path / 'lab.log').read_text()[-2000:]}")
        yield f"{base}/lab/tree/{NOTEBOOK.name}?token={token}"
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
        log.close()


def _figure_sources(page):
    return page.eval_on_selector_all(".jp-OutputArea-output img", "els => els.map(e => e.src)")


def test_run_all_then_move_a_slider_changes_the_figure(lab, tmp_path):
    executable = _chromium_or_skip()
    from playwright.sync_api import sync_playwright

    args = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            "--disable-dev-shm-usage"]
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=executable, args=args)
        page = browser.new_page(viewport={"width": 1400, "height": 1000})
        page.set_default_timeout(120_000)
        page.goto(lab)
        page.wait_for_selector(".jp-Notebook")
        page.wait_for_selector(".jp-Toolbar-kernelName:has-text('Python')")
        page.wait_for_selector(".jp-Notebook-ExecutionIndicator[data-status='idle']")
        page.click("text=Run")
        page.click("li.lm-Menu-item:has-text('Run All Cells')")
        slider = page.wait_for_selector(".widget-slider .noUi-handle, .widget-slider .slider-handle",
                                        timeout=240_000)
        page.wait_for_function("() => document.querySelectorAll('.jp-OutputArea-output img.widget-image').length > 0",
                               timeout=240_000)
        page.wait_for_selector(".jp-Notebook-ExecutionIndicator[data-status='idle']", timeout=300_000)
        before = page.eval_on_selector_all(".jp-OutputArea-output img.widget-image", "els => els.map(e => e.src)")
        slider.scroll_into_view_if_needed()
        slider.focus()
        for _ in range(4):
            page.keyboard.press("ArrowRight")
        page.wait_for_function(
            "(before) => { const now = [...document.querySelectorAll('.jp-OutputArea-output img.widget-image')].map(e => e.src);"
            " return now.length > 0 && now.some((s, i) => s !== before[i]); }",
            arg=before, timeout=120_000)
        page.screenshot(path=str(tmp_path / "after_slider.png"))
        errors = page.eval_on_selector_all(
            ".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']",
            "els => els.map(e => e.innerText).filter(t => t.includes('Traceback') || t.includes('Error'))")
        assert not errors, errors[:2]
        assert not page.query_selector_all(".jp-RenderedText[data-mime-type='application/vnd.jupyter.error']")
        browser.close()
