"""Every slider of every chapter, driven to its ends: nothing breaks and every view still draws.

For each chapter: Run All, then each slider of the widget outputs in turn (ipywidgets
sliders: IntSlider, FloatSlider, FloatLogSlider, SelectionSlider, the players' scrubbers)
gets a quick burst of Home and End presses ending on End, as a student flicking it would.
The page sends the kernel the first value of a burst at once and the latest when the kernel
is free, so the kernel sees each slider's minimum (or starts from it) and its maximum. A
slider stays at its maximum while the others move, so the labs also meet combinations of
extremes, and the kernel meets changes faster than it answers them.

Sliders shown only in another mode of a lab (hidden, or disabled, until a menu picks that
mode) are reached by picking each option of the lab's menus in turn; sliders in a closed
accordion section by opening it. A slider that none of this reaches fails the test.

Once the kernel has handled everything: no cell and no widget callback may have raised, no
widget may fail to display, every 3D view, interactive figure and plot image must still
draw, and every message a lab showed meanwhile must be a sentence (a refused value or
combination explained), not a traceback. Pictures of every view after the sweep go to
pytest's tmp dir (paths printed with -s).
"""

from __future__ import annotations

import re

import pytest

import harness
from harness import VISIBLE_PANEL

CHAPTERS = sorted(path.stem for path in harness.REPO_CHAPTERS.glob("[0-9][0-9]_*.ipynb"))

OUTPUTS = f"{VISIBLE_PANEL} .jp-OutputArea-output"
#: The widget views that draw: pythreejs renderers, ipympl figures, plot images.
PICTURES = f"{OUTPUTS} :is(.jupyter-threejs, .jupyter-matplotlib-canvas-div, .widget-image)"
HANDLES = f"{OUTPUTS} .widget-slider .noUi-handle"
#: Quick alternations, ending on End.
STORM = ("Home", "End") * 2
#: A view still draws when it keeps this many non-background pixels, or this share of what
#: it drew before the sweep, whichever is less (a slider may shrink what a view shows).
DRAWN_PIXELS, DRAWN_SHARE = 1500, 0.2
#: What a traceback or a bare exception name in a message line looks like.
NOT_A_SENTENCE = re.compile(r"Traceback|File \"|line \d+, in |^\W*\w*(Error|Exception)\W*$")
#: Refusals the sweep must meet (a lab's message line shows them): the combinations of
#: extremes that the core refuses, each explained in a sentence.
REFUSALS = {
    "03_motion_control": ["`accel_fraction` + `decel_fraction` must be <= 1",
                          "`distances` must be non-decreasing"],
    "13_lsystems": ["more than the 3D view's 150,000; lower `steps`"],
}

#: Every slider handle of the notebook: where it is, what it is called, whether it can move.
_HANDLES = """outputsSel => {
    const seen = {}, found = [];
    Array.from(document.querySelectorAll(outputsSel)).forEach((out, o) => {
        for (const handle of out.querySelectorAll('.widget-slider .noUi-handle')) {
            const slider = handle.closest('.widget-slider');
            const label = slider.querySelector('.widget-label');
            const own = Array.from(slider.classList).filter(c => c.startsWith('anima-')).join('.');
            let name = own || (label ? label.textContent.trim() : 'slider');
            const n = Array.from(slider.querySelectorAll('.noUi-handle')).indexOf(handle);
            let key = `${o}:${name}:${n}`;
            seen[key] = (seen[key] || 0) + 1;
            if (seen[key] > 1) { key += `#${seen[key]}`; name += ` #${seen[key]}`; }
            found.push({
                key, name: `${name} (output ${o})`, output: o, at: found.length,
                min: slider.querySelector('.noUi-target').noUiSlider.options.range.min,
                max: slider.querySelector('.noUi-target').noUiSlider.options.range.max,
                disabled: slider.querySelector('.noUi-target').hasAttribute('disabled'),
                visible: handle.checkVisibility(),
                folded: !handle.checkVisibility() && window.__animaOpener(handle) !== null,
            });
        }
    });
    return found;
}"""

#: Where a handle stands on its slider (nouislider's own record: the ``aria-valuemax`` of a
#: handle can lag behind a range the kernel changed).
_POSITION = """h => {
    const api = h.closest('.noUi-target').noUiSlider;
    const n = Array.from(h.closest('.noUi-target').querySelectorAll('.noUi-handle')).indexOf(h);
    return {position: [].concat(api.getPositions())[n], range: api.options.range,
            value: h.getAttribute('aria-valuenow'), focused: document.activeElement === h};
}"""
_AT_END = f"h => ({_POSITION})(h).position >= 100"

#: ``window.__animaOpener(el)``: the tab or accordion header to click to show ``el``, the
#: outermost first; null when nothing hides it or what hides it is no tab or section.
_OPENER = """() => {
    window.__animaOpener = el => {
        const chain = [];
        for (let e = el; e && !e.classList.contains('jp-OutputArea-output'); e = e.parentElement) {
            chain.unshift(e);
        }
        for (const e of chain) {
            if (e.checkVisibility()) { continue; }
            const parent = e.parentElement;
            if (parent && parent.classList.contains('widget-tab-contents')) {
                const pages = Array.from(parent.children).filter(c => c.classList.contains('lm-Widget'));
                const tabs = parent.closest('.widget-tab').querySelectorAll(':scope > .lm-TabBar .lm-TabBar-tab');
                return tabs[pages.indexOf(e)] || null;
            }
            if (e.classList.contains('jupyter-widget-Collapse-contents')) {
                return parent.querySelector('.jupyter-widget-Collapse-header');
            }
            return null;  // hidden by its lab (a mode that does not use it)
        }
        return null;
    };
}"""

#: Record every text any lab's message line shows from now on (window.__animaMessages).
_WATCH_MESSAGES = """panelSel => {
    const panel = document.querySelector(panelSel);
    const seen = window.__animaMessages = new Set();
    const record = () => {
        for (const line of panel.querySelectorAll('.anima-message')) {
            const text = line.textContent.trim();
            if (!text) { continue; }
            let lab = line.parentElement;
            while (lab && !Array.from(lab.classList).some(c => c.startsWith('anima-'))) {
                lab = lab.parentElement;
            }
            const name = lab ? Array.from(lab.classList).filter(c => c.startsWith('anima-')).join('.') : '?';
            seen.add(`${name}: ${text}`);
        }
    };
    record();
    new MutationObserver(record).observe(panel, {subtree: true, childList: true, characterData: true});
}"""


def _handles(page) -> list[dict]:
    harness.wait_for_paint(page)
    return page.evaluate(_HANDLES, OUTPUTS)


def _reveal(page, element, what: str) -> None:
    """Open the tabs and accordion sections that hide ``element`` (a locator)."""
    for _ in range(4):  # a section inside a tab inside ...
        if element.is_visible():
            return
        opener = element.evaluate_handle("el => window.__animaOpener(el)").as_element()
        assert opener is not None, f"{what} is hidden, and not by a tab or an accordion section"
        opener.click()
        harness.wait_for_paint(page)
    element.wait_for(state="visible", timeout=10_000)


def _drive(page, info: dict) -> None:
    """Flick one slider (Home/End bursts, ending on End) until it shows its maximum; the
    kernel gets the values in its own time (the test waits for it at the end)."""
    handle = page.locator(HANDLES).nth(info["at"])
    _reveal(page, handle, info["name"])
    handle.scroll_into_view_if_needed()
    harness.kernel_traffic(page).doing = f"moving {info['name']}"
    handle.focus()
    for key in STORM:
        page.keyboard.press(key)
    # A key press moves the handle before press() returns. If it is not at its end, either
    # the kernel's answer to an earlier change moved it since (a new clip resets its
    # scrubber), or the kernel has widened the slider's range since it was made: Home and
    # End go to the ends of the range the slider was made with (nouislider 15 in
    # ipywidgets 8), so there a drag past the end of the track is what reaches the end.
    for attempt in range(4):
        if handle.evaluate(_AT_END):
            return
        harness.wait_for_kernel_answers(page, timeout=90)
        if attempt == 0:
            handle.focus()
            page.keyboard.press("End")
        else:
            _drag_past_end(page, handle)
    raise AssertionError(f"{info['name']} does not stay at its maximum: {handle.evaluate(_POSITION)}")


def _drag_past_end(page, handle) -> None:
    """Drag a slider handle beyond the right end of its track (a student's mouse)."""
    track = handle.evaluate_handle("h => h.closest('.noUi-target')").as_element().bounding_box()
    box = handle.bounding_box()
    y = box["y"] + box["height"] / 2
    page.mouse.move(box["x"] + box["width"] / 2, y)
    page.mouse.down()
    page.mouse.move(track["x"] + track["width"] + 40, y, steps=4)
    page.mouse.up()


def _pictures(page, still: bool) -> list:
    pictures = page.locator(PICTURES)
    return [harness.image_of(pictures.nth(i), still) for i in range(pictures.count())]


@pytest.mark.parametrize("name", CHAPTERS)
def test_every_slider_at_its_ends(page, name, tmp_path):
    harness.open_chapter(page, name, timeout=150)
    before = [harness.count_drawn_pixels(image) for image in _pictures(page, still=False)]
    page.evaluate(_WATCH_MESSAGES, VISIBLE_PANEL)
    page.evaluate(_OPENER)
    every = {info["key"]: info for info in _handles(page)}
    driven: set[str] = set()

    def drive_what_shows(output: int | None = None) -> None:
        for info in _handles(page):
            every.setdefault(info["key"], info)
            if info["key"] in driven or (output is not None and info["output"] != output):
                continue
            if info["disabled"] or not (info["visible"] or info["folded"]):
                continue  # another mode of its lab shows it
            assert info["max"] > info["min"], f"{info['name']} has no range: [{info['min']}, {info['max']}]"
            _drive(page, info)
            driven.add(info["key"])

    def settle(quiet: bool = True) -> None:
        harness.kernel_traffic(page).doing = "waiting for the kernel"
        if quiet:
            harness.wait_for_kernel_settled(page, timeout=90)
        else:
            harness.wait_for_kernel_answers(page, timeout=90)

    drive_what_shows()
    # Then each option of the menus of the labs with sliders left; the second pass waits
    # for the kernel to go quiet before it looks, should a mode's sliders have shown late.
    for quiet in (False, True):
        left = sorted({info["output"] for key, info in every.items() if key not in driven})
        for output in left:
            menus = page.locator(OUTPUTS).nth(output).locator(".widget-dropdown select")
            for m in range(menus.count()):
                menu = menus.nth(m)
                first = menu.input_value()
                for value in menu.evaluate("s => Array.from(s.options).map(o => o.value)"):
                    if all(k in driven for k, info in every.items() if info["output"] == output):
                        break
                    _reveal(page, menu, f"menu {m} of output {output}")
                    menu.select_option(value=value)
                    settle(quiet)  # the kernel has shown the mode's controls
                    drive_what_shows(output)
                _reveal(page, menu, f"menu {m} of output {output}")
                menu.select_option(value=first)
    settle()
    messages = page.evaluate("() => Array.from(window.__animaMessages)")
    print(f"{name}: drove {len(driven)} of {len(every)} slider handles to both ends; "
          f"{len(before)} views; messages shown:", *messages, sep="\n  ")

    harness.assert_no_kernel_errors(page)
    harness.assert_no_error_outputs(page)
    missed = sorted(info["name"] for key, info in every.items() if key not in driven)
    assert not missed, f"sliders that no menu option or accordion section made movable: {missed}"
    bad = [text for text in messages if NOT_A_SENTENCE.search(text)]
    assert not bad, f"message lines showed exceptions, not sentences: {bad}"
    for refusal in REFUSALS.get(name, []):
        assert any(refusal in text for text in messages), \
            f"no message line explained the refusal {refusal!r}; shown: {messages}"

    after = _pictures(page, still=False)  # the kernel has gone quiet: nothing is on its way
    for i, image in enumerate(after):
        harness.save_image(image, tmp_path / f"{name}_view{i}.png")
    assert len(after) == len(before), f"views before the sweep: {len(before)}, after: {len(after)}"
    blank = [f"view {i}: {drawn} drawn pixels (before: {b})"
             for i, (b, drawn) in enumerate(zip(before, map(harness.count_drawn_pixels, after)))
             if drawn < min(DRAWN_PIXELS, DRAWN_SHARE * b)]
    assert not blank, "views that no longer draw after the sweep:\n" + "\n".join(blank)
    harness.assert_clean_console(page)
