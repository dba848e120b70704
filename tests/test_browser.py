"""A person's view of every numbered notebook: JupyterLab (default settings, so the default
``windowingMode: "contentVisibility"``) in Debian's headless Chromium at 1400×1000 opens the
notebook, runs all cells, and then

- no error output and no "Error displaying widget" anywhere on the page;
- every explorer's figure is crisp (image natural width >= its displayed width) and fits the
  window with its controls;
- every animation's image has a non-zero size on screen, and ppbook's player plays;
- in every explorer, one slider is moved with the keyboard (:data:`PRESSES`) and the figure must
  change each time; the time from each key press to the new image is printed (flagged over the
  250 ms target, :data:`BROWSER_LATENCY_TARGET_S`), and its median must stay under
  :data:`BROWSER_LATENCY_LIMIT_S`;
- screenshots (each explorer after its presses, and the page) go to the pytest tmp folder
  (``PPBOOK_UPDATE_SCREENSHOT=1`` also refreshes ``docs/workbook_jupyterlab.png``, the README's
  screenshot).

A notebook with exercises is opened as its released student copy (solutions replaced by a stub,
``ppbook exercises --release``), the copy a student opens, followed by the teacher's check: each
solution cell of the teacher's copy and its grading cell again. After Run All every grading cell
of the student copy must say "not done yet" and every one of the teacher's check "passed". So
one Run All runs every cell of both copies (no cell but its grading cell uses a solution:
tests/test_notebooks.py checks it, and runs the copies with nbclient where Chromium is missing).

Each worker that runs browser tests has one JupyterLab server and one browser; the notebooks
are split in two xdist groups (:data:`BROWSER_GROUPS`), so two workers share them (``PPBOOK_FAST=1``). Needs Debian's
``chromium`` (never ``playwright install``). Outside CI the test is skipped when Chromium is
missing; in CI (``CI`` set) a missing Chromium is a failure, not a skip.
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import statistics
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((REPO / "notebooks").glob("[0-9][0-9]_*.ipynb"))
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
VIEWPORT = {"width": 1400, "height": 1000}
SLIDER_LATENCY_LIMIT_S = 5.0  # a broken callback never answers; a slow machine still does
README_SHOT = REPO / "docs" / "workbook_jupyterlab.png"
#: JupyterLab's start (its imports alone took 70 s on the 2 loaded cores); it stops waiting
#: at once when the server process ends
LAB_START_LIMIT_S = 300.0

#: key press -> new image in Chromium: the workbook's target for the median of each explorer's
#: PRESSES (issue 15), printed and flagged; on a loaded 2-core machine (this test shares it with
#: the notebook tests) a callback of 20 ms CPU was seen to take 277 ms, so the test asserts
#: BROWSER_LATENCY_LIMIT_S, the delay at which a student sees the explorer as broken
BROWSER_LATENCY_TARGET_S = 0.25
BROWSER_LATENCY_LIMIT_S = 1.5
#: the keys pressed on each explorer's first slider: two steps to values not seen yet (the
#: explorer computes them), then back over values it has shown (it draws them again)
PRESSES = ("ArrowRight", "ArrowRight", "ArrowLeft", "ArrowLeft", "ArrowRight")
#: xdist groups the notebooks are dealt into, in turn (one JupyterLab server per worker)
BROWSER_GROUPS = 2
#: marks the cells of the teacher's check appended to a student copy (:func:`_with_teachers_check`)
TEACHERS_CHECK = "# teacher's check (appended by tests/test_browser.py)"
pytestmark = pytest.mark.browser


def _chromium_or_skip():
    if Path(CHROMIUM).exists():
        return CHROMIUM
    if os.environ.get("CI"):
        pytest.fail("CI must install Debian's chromium for the browser test (apt-get install chromium)")
    pytest.skip("Debian's chromium is not installed (apt-get install chromium); "
                "the browser test needs it (never `playwright install`)")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _with_teachers_check(copy, teachers):
    """Append to the student ``copy`` (in place) each solution cell of the ``teachers`` notebook
    with the grading cell that follows it, each first line :data:`TEACHERS_CHECK`."""
    from ppbook.exercises.release import BEGIN

    nb, cells = json.loads(copy.read_text()), json.loads(teachers.read_text())["cells"]
    check, graded = [], True
    for k, cell in enumerate(cells):
        source = "".join(cell["source"])
        if cell["cell_type"] == "code" and (BEGIN in source or (
                "exercises.check(" in source and not graded)):
            graded = BEGIN not in source
            check.append({"cell_type": "code", "execution_count": None, "id": f"teacher-{k}",
                          "metadata": {}, "outputs": [], "source": f"{TEACHERS_CHECK}\n{source}"})
    nb["cells"].append({"cell_type": "markdown", "id": "teachers-check", "metadata": {},
                        "source": "## Teacher's check: the solutions, graded"})
    nb["cells"] += check
    copy.write_text(json.dumps(nb, indent=1, ensure_ascii=False))


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """One JupyterLab server on loopback serving a scratch copy of notebooks/; yields URL maker."""
    _chromium_or_skip()
    tmp = tmp_path_factory.mktemp("lab")
    work = tmp / "work"
    shutil.copytree(REPO / "notebooks", work)  # Run All must never write into the repo
    from ppbook.exercises.release import release_notebook

    for path in work.glob("[0-9][0-9]_*.ipynb"):
        if "exercises.check(" in path.read_text():
            _with_teachers_check(release_notebook(path, work), REPO / "notebooks" / path.name)
    settings = tmp / "settings" / "@jupyterlab" / "apputils-extension"
    settings.mkdir(parents=True)
    (settings / "notification.jupyterlab-settings").write_text(
        json.dumps({"fetchNews": "false", "checkForUpdates": False}))
    port, token = _free_port(), "ppbook-browser-test"
    env = dict(os.environ, JUPYTER_RUNTIME_DIR=str(tmp / "runtime"),
               JUPYTERLAB_SETTINGS_DIR=str(tmp / "settings"),
               JUPYTERLAB_WORKSPACES_DIR=str(tmp / "workspaces"), MPLBACKEND="",
               PPBOOK_FAST="1")
    cmd = [sys.executable, "-m", "jupyterlab", "--no-browser", "--allow-root", f"--port={port}",
           "--ip=127.0.0.1", f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={work}",
           f"--LabApp.workspaces_dir={tmp / 'workspaces'}", "--ServerApp.open_browser=False"]
    log = (tmp / "lab.log").open("w")
    proc = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT)
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + LAB_START_LIMIT_S
        while True:
            try:
                urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=1)
                break
            except OSError:
                if proc.poll() is not None or time.monotonic() > deadline:
                    pytest.fail(f"JupyterLab did not start: {(tmp / 'lab.log').read_text()[-2000:]}")
                time.sleep(0.5)
        yield {"base": base, "token": token}
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
        log.close()


@pytest.fixture(scope="module")
def browser(lab):
    from playwright.sync_api import sync_playwright

    args = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            "--disable-dev-shm-usage"]
    with sync_playwright() as p:
        chromium = p.chromium.launch(executable_path=_chromium_or_skip(), args=args)
        yield chromium
        chromium.close()


@pytest.fixture(scope="module")
def shots(tmp_path_factory):
    return tmp_path_factory.mktemp("screenshots")


_ALL_RAN = """() => {
  const cells = [...document.querySelectorAll('.jp-Notebook .jp-CodeCell')];
  return cells.length > 0 && cells.every(c => /\\[\\d+\\]/.test(
      (c.querySelector('.jp-InputPrompt') || {}).textContent || ''));
}"""

_ERRORS = """() => {
  const out = [];
  for (const e of document.querySelectorAll(
      ".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr'], "
      + ".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.error']")) {
    const t = e.textContent;
    if (t.includes('Traceback') || t.includes('Error')) out.push(t.slice(0, 400));
  }
  for (const e of document.querySelectorAll('.jp-OutputArea-output')) {
    if (e.textContent.includes('Error displaying widget')) out.push('Error displaying widget');
  }
  return out;
}"""

# every explorer: an output holding a slider and a widget image; its images' sizes
_EXPLORERS = """() => [...document.querySelectorAll('.jp-OutputArea-output')]
  .filter(o => o.querySelector('.widget-slider') && o.querySelector('img.widget-image'))
  .map((o, i) => { o.dataset.ppbookExplorer = i;
    const box = o.querySelector('.widget-vbox').getBoundingClientRect();
    return {index: i, height: Math.round(box.height),
            images: [...o.querySelectorAll('img.widget-image')].map(img => {
              const r = img.getBoundingClientRect();
              return {natural: img.naturalWidth, shown: r.width, shownHeight: r.height}; })}; })"""

#: each grading cell (a code cell calling ``exercises.check(``): its source and its output's text
_GRADED = """() => [...document.querySelectorAll('.jp-Notebook .jp-CodeCell')]
  .map(c => ({source: (c.querySelector('.jp-InputArea-editor') || {}).textContent || '',
              output: (c.querySelector('.jp-OutputArea') || {}).textContent || ''}))
  .filter(c => c.source.includes('exercises.check('))"""

#: every static output image (not an explorer's, not an animation's): natural and shown width [px]
_STATIC_IMAGES = """() => [...document.querySelectorAll('.jp-OutputArea-output img')]
  .filter(img => !img.closest('.ppbook-animation') && !img.classList.contains('widget-image'))
  .map(img => ({natural: img.naturalWidth, shown: img.getBoundingClientRect().width,
                alt: (img.closest('.jp-Cell') || {}).innerText?.slice(0, 60)}))"""
_ANIMATIONS = """() => [...document.querySelectorAll('.ppbook-animation img, img[id^=_anim_img]')]
  .map(img => { const r = img.getBoundingClientRect();
                return {width: r.width, height: r.height, natural: img.naturalWidth}; })"""

#: on explorer ``i``'s slider handle: focus it, watch the explorer's images for a new ``src``
#: (``window.__ppbookChanged`` = its time); returns the handle's top [px] and the time [ms]
_WATCH = """(handle, i) => {
  handle.focus();
  const o = document.querySelector(`[data-ppbook-explorer="${i}"]`);
  window.__ppbookChanged = null;
  const imgs = [...o.querySelectorAll('img.widget-image')];
  const before = imgs.map(img => img.src);
  const watch = new MutationObserver(() => {
    const now = [...o.querySelectorAll('img.widget-image')].map(img => img.src);
    if (now.length !== before.length || now.some((s, k) => s !== before[k])) {
      window.__ppbookChanged = performance.now(); watch.disconnect(); }
  });
  watch.observe(o, {attributes: true, subtree: true, childList: true, attributeFilter: ['src']});
  return {top: handle.getBoundingClientRect().top, t0: performance.now()};
}"""

#: once explorer ``i``'s new images are decoded and laid out (two animation frames later):
#: the time the image changed [ms] and the handle's top [px]
_SETTLED = """async (handle, i) => {
  const o = document.querySelector(`[data-ppbook-explorer="${i}"]`);
  await Promise.all([...o.querySelectorAll('img.widget-image')]
                    .map(img => img.decode().catch(() => null)));
  await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
  return {changed: window.__ppbookChanged, top: handle.getBoundingClientRect().top};
}"""


def _open_url(lab, path):
    """The notebook in a workspace of its own, reset (no tabs restored from an earlier one)."""
    return f"{lab['base']}/lab/workspaces/{path.stem}/tree/{path.name}?reset&token={lab['token']}"


def _shut_down_kernels(lab):
    """Shut down every kernel of the server (one notebook at a time: the 2 cores stay free)."""
    auth = {"Authorization": f"token {lab['token']}"}
    request = urllib.request.Request(f"{lab['base']}/api/sessions", headers=auth)
    for session in json.loads(urllib.request.urlopen(request, timeout=10).read()):
        urllib.request.urlopen(urllib.request.Request(
            f"{lab['base']}/api/sessions/{session['id']}", method="DELETE", headers=auth),
            timeout=30)


_SCROLL_TO_TOP = """(e) => {
  const outer = e.closest('.jp-WindowedPanel-outer') || e.closest('.jp-Notebook');
  const off = e.getBoundingClientRect().top - outer.getBoundingClientRect().top - 8;
  outer.scrollTop += off;
  return Math.abs(off);
}"""

#: resolves after two animation frames: the layout of what changed before the call is done
_TWO_FRAMES = "() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))"

#: most scroll steps of :func:`_scroll_to_top` (it stops once the target stays at the top)
SCROLL_STEPS = 8


def _scroll_to_top(page, locator):
    """Scroll the notebook so ``locator`` is at the top, again until it stays there: cells
    scrolled past get their real heights (content-visibility estimates them) and move the
    target. After each step the page is given two animation frames and 100 ms to lay out."""
    for _ in range(SCROLL_STEPS):
        if locator.evaluate(_SCROLL_TO_TOP) < 1.0:
            return
        page.evaluate(_TWO_FRAMES)
        page.wait_for_timeout(100)


def _run_all(page, url):
    page.goto(url)
    page.wait_for_selector(".jp-Notebook")
    page.wait_for_selector(".jp-Toolbar-kernelName:has-text('Python')")
    page.wait_for_selector(".jp-Notebook-ExecutionIndicator[data-status='idle']")
    page.click(".lm-MenuBar-itemLabel:text-is('Run')")
    page.click("li.lm-Menu-item:has-text('Run All Cells')")
    page.wait_for_function(_ALL_RAN, timeout=600_000, polling=100)
    page.wait_for_selector(".jp-Notebook-ExecutionIndicator[data-status='idle']", timeout=120_000)


def _move_slider(page, index, key="ArrowRight"):
    """Press ``key`` on the explorer's first slider (scrolled into view by the caller, as a
    student has it: controls and figure in view); return seconds until its image changed."""
    out = page.locator(f"[data-ppbook-explorer='{index}']")
    handle = out.locator(".widget-slider .noUi-handle, .widget-slider .slider-handle").first
    before = handle.evaluate(_WATCH, index)
    page.keyboard.press(key)
    page.wait_for_function("() => window.__ppbookChanged !== null",
                           timeout=int(1000 * SLIDER_LATENCY_LIMIT_S) + 1000, polling="raf")
    after = handle.evaluate(_SETTLED, index)  # the new figure decoded and laid out
    moved = after["top"] - before["top"]
    assert abs(moved) < 1.0, f"the page jumped {moved:.0f} px when the figure was redrawn"
    return (after["changed"] - before["t0"]) / 1000.0


@pytest.mark.parametrize("path", [
    pytest.param(p, marks=pytest.mark.xdist_group(f"browser{k % BROWSER_GROUPS}"), id=p.stem)
    for k, p in enumerate(NOTEBOOKS)])
def test_notebook_in_jupyterlab(path, lab, browser, shots):
    page = browser.new_page(viewport=VIEWPORT)
    page.set_default_timeout(120_000)
    try:
        start = time.perf_counter()
        _run_all(page, _open_url(lab, path))
        ran = time.perf_counter() - start
        errors = page.evaluate(_ERRORS)
        assert not errors, f"{path.name}: error output after Run All: {errors[:2]}"
        if "exercises.check(" in path.read_text():
            graded = page.evaluate(_GRADED)
            student = [c["output"] for c in graded if TEACHERS_CHECK not in c["source"]]
            teacher = [c["output"] for c in graded if TEACHERS_CHECK in c["source"]]
            assert student and all("not done" in text for text in student), (
                f"{path.name}: the student copy's grading cells must say 'not done yet': "
                f"{[text[:80] for text in student]}")
            assert len(teacher) == len(student) and all(": passed" in t for t in teacher), (
                f"{path.name}: the teacher's solutions must pass: {[t[:80] for t in teacher]}")

        explorers = page.evaluate(_EXPLORERS)
        for explorer in explorers:
            for image in explorer["images"]:
                assert image["shown"] > 0, f"{path.name}: an explorer figure is not shown: {image}"
                assert image["natural"] >= image["shown"] - 0.5, (
                    f"{path.name}: explorer figure enlarged (blurry): {image}")
                assert image["shownHeight"] <= VIEWPORT["height"] - 300, (
                    f"{path.name}: explorer figure too tall for the window: {image}")
        animations = page.evaluate(_ANIMATIONS)
        for anim in animations:
            assert anim["width"] > 0 and anim["height"] > 0, (
                f"{path.name}: an animation is blank on screen: {anim}")
        if animations:
            first = page.locator(".ppbook-animation, .animation").first
            _scroll_to_top(page, first)
            page.screenshot(path=str(shots / f"{path.stem}_animation.png"))
            player = page.locator(".ppbook-animation").first
            if player.count():  # it plays: the frame and its time move on
                shown = player.locator("img").get_attribute("src")
                player.locator("button[data-act=play]").click()
                page.wait_for_function(
                    "(s) => document.querySelector('.ppbook-animation img').src !== s",
                    arg=shown, timeout=10_000)
                player.locator("button[data-act=play]").click()  # pause

        latencies = []
        for explorer in explorers:
            # once: the presses that follow must not move the page (asserted at each)
            _scroll_to_top(page, page.locator(f"[data-ppbook-explorer='{explorer['index']}']"))
            latencies.append([_move_slider(page, explorer["index"], key) for key in PRESSES])
            page.locator(f"[data-ppbook-explorer='{explorer['index']}']").screenshot(
                path=str(shots / f"{path.stem}_explorer{explorer['index']}.png"))
            if explorer["index"] == 0:
                page.screenshot(path=str(shots / f"{path.stem}_explorer.png"))
                if path.stem.startswith("00") and os.environ.get("PPBOOK_UPDATE_SCREENSHOT"):
                    page.screenshot(path=str(README_SHOT))
        assert not page.evaluate(_ERRORS), f"{path.name}: error output after moving sliders"
        page.screenshot(path=str(shots / f"{path.stem}_end.png"))
        print(f"\n{path.name}: Run All {ran:.1f} s; {len(explorers)} explorers; key press -> new "
              f"image [ms], keys {'/'.join(k.removeprefix('Arrow') for k in PRESSES)} (the first two "
              f"reach values not seen yet); screenshots in {shots}")
        for k, t in enumerate(latencies):
            flag = ("  over the target" if statistics.median(t) >= BROWSER_LATENCY_TARGET_S
                    else "")
            print(f"  explorer #{k}: median {1000 * statistics.median(t):4.0f} ms  (presses "
                  + " / ".join(f"{1000 * x:.0f}" for x in t) + ")" + flag)
        shrunk = [im for im in page.evaluate(_STATIC_IMAGES)
                  if im["natural"] > 0 and im["shown"] > 0 and im["shown"] < 0.8 * im["natural"]]
        assert not shrunk, (f"{path.name}: figures wider than the output area are shrunk below "
                            f"80 % (their text is then too small to read): {shrunk[:3]}")
        if explorers or "widgets" in path.read_text():
            assert explorers, f"{path.name}: uses ppbook.widgets but no explorer was found on the page"
        slow = {k: statistics.median(t) for k, t in enumerate(latencies)
                if statistics.median(t) >= BROWSER_LATENCY_LIMIT_S}
        assert not slow, (f"{path.name}: key press -> new image over "
                          f"{1000 * BROWSER_LATENCY_LIMIT_S:.0f} ms (median of {len(PRESSES)} "
                          "presses): " + ", ".join(f"explorer #{k}: {1000 * t:.0f} ms"
                                                   for k, t in slow.items()))
    finally:
        page.close()
        _shut_down_kernels(lab)
