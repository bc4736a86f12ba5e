"""The gallery's incremental builds, its page, its watch mode and the page in a browser."""

from __future__ import annotations

import html
import json
import os
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

import texlib as tl
from texlib import cli, gallery, gallery_keys
from texlib.gallery import build_gallery, gallery_dir, watch_gallery
from texlib.gallery_keys import MANIFEST
from texlib.gallery_page import rst_inline, script_text
from texlib.io import read_image

SIZE = 32
# two fields (one with a docstring in reStructuredText, below) and a material
NAMES = ("01_pure_noise", "12_marble", "19_material_marble")
RST_DOC = '''"""Marble, reworded

Bands bent by :func:`~texlib.perlin` noise, see ``tl.sin`` and :class:`texlib.Field`;
*emphasis*, **strong** and `interpreted` text.
"""
'''


@pytest.fixture
def src(tmp_path):
    """A folder with copies of three panel scripts (one of them with a reST docstring)."""
    folder = tmp_path / "src"
    folder.mkdir()
    for name in NAMES:
        shutil.copy(gallery_dir() / f"{name}.py", folder)
    marble = folder / "12_marble.py"
    marble.write_text(RST_DOC + script_text(marble.read_text()).code + "\n")
    return folder


def _build(src, out, lines=None, **options):
    options.setdefault("size", SIZE)
    return build_gallery(
        out, source_dir=src, progress=lines.append if lines is not None else None, **options
    )


def _mtimes(folder):
    return {p.name: p.stat().st_mtime_ns for p in folder.iterdir()}


def _later(script):
    """Move ``script``'s modification time 1 s on (an edit within the clock's resolution)."""
    stat = script.stat()
    os.utime(script, ns=(stat.st_atime_ns, stat.st_mtime_ns + 10**9))


def _rendered(done):
    return {p.name for p in done if p.rendered}


def _edit(script, old, new):
    text = script.read_text()
    assert old in text
    script.write_text(text.replace(old, new))


# --------------------------------------------------------------------------- incremental builds


def test_second_build_skips_every_panel_and_writes_nothing(src, tmp_path):
    out = tmp_path / "out"
    lines = []
    first = _build(src, out, lines)
    assert _rendered(first) == set(NAMES)
    files = {p.name for p in out.iterdir()}
    assert files == {
        MANIFEST,
        "index.html",
        "contact_sheet.png",
        *(f"{n}.png" for n in NAMES),
        "19_material_marble_tiled.png",
    }
    before = _mtimes(out)
    lines.clear()
    second = _build(src, out, lines)
    assert _rendered(second) == set()
    assert _mtimes(out) == before  # not one file written again
    assert sum("unchanged, skipped" in line for line in lines) == len(NAMES)
    assert not any("building" in line for line in lines)  # no kernel built or loaded
    # the skipped panels keep the times of the build that rendered them
    assert [p.seconds for p in second] == pytest.approx([p.seconds for p in first], abs=1e-6)
    assert all(p.build_seconds >= 0 and p.first_seconds >= p.seconds > 0 for p in second)


def test_a_changed_script_renders_only_its_panel(src, tmp_path):
    out = tmp_path / "out"
    _build(src, out)
    before = _mtimes(out)
    _edit(src / "01_pure_noise.py", "seed=1", "seed=2")
    done = _build(src, out)
    assert _rendered(done) == {"01_pure_noise"}
    after = _mtimes(out)
    assert after["01_pure_noise.png"] != before["01_pure_noise.png"]
    for name in ("12_marble.png", "19_material_marble.png", "19_material_marble_tiled.png"):
        assert after[name] == before[name]
    assert after["contact_sheet.png"] != before["contact_sheet.png"]  # it shows the new image


def test_touching_a_script_renders_nothing_the_key_is_its_bytes(src, tmp_path):
    out = tmp_path / "out"
    _build(src, out)
    _later(src / "12_marble.py")
    assert _rendered(_build(src, out)) == set()


def test_a_new_size_or_force_renders_every_panel(src, tmp_path):
    out = tmp_path / "out"
    _build(src, out)
    assert _rendered(_build(src, out, size=SIZE + 8)) == set(NAMES)
    assert read_image(out / "12_marble.png").shape == (SIZE + 8, SIZE + 8)
    assert _rendered(_build(src, out, size=SIZE + 8)) == set()
    lines = []
    assert _rendered(_build(src, out, lines, size=SIZE + 8, force=True)) == set(NAMES)
    assert sum("(forced)" in line for line in lines) == len(NAMES)


def test_another_device_renders_every_panel(src, tmp_path, monkeypatch):
    out = tmp_path / "out"
    _build(src, out)
    described = gallery_keys.device_description
    monkeypatch.setattr(gallery, "device_description", lambda rt: described(rt) + " v2")
    assert _rendered(_build(src, out)) == set(NAMES)


def test_edited_texlib_code_regenerates_the_keys_and_renders_only_changed_kernels(
    src, tmp_path, monkeypatch
):
    out = tmp_path / "out"

    def keys():
        panels = json.loads((out / MANIFEST).read_text())["panels"]
        return {n: (r["key"], r["fast_key"]) for n, r in panels.items()}

    _build(src, out)
    before = keys()
    # texlib's code changed (the fast keys differ), but no kernel did: nothing renders, and
    # the manifest takes the new fast keys (the next build skips without generating code)
    monkeypatch.setattr(gallery, "code_fingerprint", lambda skip=None: "edited")
    assert _rendered(_build(src, out)) == set()
    after = keys()
    for name in NAMES:
        assert after[name][0] == before[name][0] and after[name][1] != before[name][1]
    calls = []
    monkeypatch.setattr(gallery, "kernel_digests", lambda *a: calls.append(a) or ["x"])
    monkeypatch.setattr(gallery, "load_field", lambda *a: calls.append(a))
    assert _rendered(_build(src, out)) == set()
    assert calls == []  # every fast key matched: no script run, no code generated
    monkeypatch.undo()
    # a kernel's source changed: the panels of that kernel only render again
    real = gallery_keys.kernel_digests
    monkeypatch.setattr(gallery, "code_fingerprint", lambda skip=None: "edited again")

    def digests(fields, rt):
        found = real(fields, rt)
        return [d + "!" for d in found] if len(found) == 2 else found  # the material's

    monkeypatch.setattr(gallery, "kernel_digests", digests)
    assert _rendered(_build(src, out)) == {"19_material_marble"}


def test_a_corrupt_or_missing_manifest_renders_again(src, tmp_path):
    out = tmp_path / "out"
    _build(src, out)
    manifest = out / MANIFEST
    for broken in ("{not json", "[1, 2]", json.dumps({"format": 99, "panels": {}}), "\xff"):
        manifest.write_text(broken, encoding="latin-1")
        lines = []
        assert _rendered(_build(src, out, lines)) == set(NAMES)
        assert any("ignoring" in line for line in lines)
    manifest.unlink()
    assert _rendered(_build(src, out)) == set(NAMES)
    # a malformed record: that panel renders again, the others are skipped
    value = json.loads(manifest.read_text())
    value["panels"]["12_marble"]["seconds"] = "fast"
    manifest.write_text(json.dumps(value))
    assert _rendered(_build(src, out)) == {"12_marble"}


def test_a_missing_image_renders_its_panel_again(src, tmp_path):
    out = tmp_path / "out"
    _build(src, out)
    (out / "19_material_marble_tiled.png").unlink()
    (out / "contact_sheet.png").unlink()
    lines = []
    assert _rendered(_build(src, out, lines)) == {"19_material_marble"}
    assert any("(missing file)" in line for line in lines)
    assert (out / "19_material_marble_tiled.png").is_file()
    assert (out / "contact_sheet.png").is_file()


def test_the_manifest_is_replaced_atomically(src, tmp_path, monkeypatch):
    out = tmp_path / "out"
    _build(src, out)
    manifest = out / MANIFEST
    before = manifest.read_bytes()
    _edit(src / "12_marble.py", "seed=7", "seed=8")

    def fail(source, target):
        raise OSError(f"disk full writing {target}")

    real = os.replace

    def replace(source, target):
        (fail if Path(target).name == MANIFEST else real)(source, target)

    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(OSError, match="disk full"):
        _build(src, out)
    assert manifest.read_bytes() == before  # the old manifest, whole
    assert not [p for p in out.iterdir() if p.name.endswith(".tmp")]  # no temporary left
    monkeypatch.undo()
    assert _rendered(_build(src, out)) == {"12_marble"}
    value = json.loads(manifest.read_text())
    assert value["format"] == gallery_keys.FORMAT
    record = value["panels"]["19_material_marble"]
    assert record["kind"] == "material" and record["repeats"] == 3
    assert record["images"] == ["19_material_marble.png", "19_material_marble_tiled.png"]


def test_kernels_build_in_worker_processes(src, tmp_path):
    from texlib._runtime.context import runtime

    if runtime(None).facts.platform != "Portable Computing Language":
        pytest.skip("worker processes build for PoCL's disk cache only")
    tl.clear_caches()  # this process has none of the kernels: the panels are built in workers
    lines = []
    done = _build(src, tmp_path / "out", lines, jobs=2, repeats=1)
    assert any("in 2 processes" in line for line in lines)
    assert {p.name for p in done if p.build_seconds > 0} == set(NAMES)
    assert all(p.repeats == 1 for p in done)


def test_arguments_are_checked(src, tmp_path):
    with pytest.raises(tl.InvalidArgumentError, match="no panel named 99_nothing"):
        build_gallery(tmp_path, source_dir=src, only=["99_nothing"])
    with pytest.raises(tl.MissingFileError, match="no panel scripts"):
        build_gallery(tmp_path, source_dir=tmp_path / "empty")
    for bad in ({"size": 0}, {"jobs": 0}, {"repeats": 0}):
        with pytest.raises(tl.InvalidArgumentError):
            build_gallery(tmp_path, source_dir=src, **bad)
    with pytest.raises(tl.InvalidArgumentError, match="poll"):
        watch_gallery(tmp_path, source_dir=src, poll=0)


def test_only_renders_the_named_panels(src, tmp_path):
    done = _build(src, tmp_path / "out", only=["12_marble"])
    assert [p.name for p in done] == ["12_marble"]
    assert not (tmp_path / "out" / "01_pure_noise.png").exists()


# --------------------------------------------------------------------------- the page


class _Page(HTMLParser):
    """The page's links, images and open elements (checks that every tag is closed)."""

    VOID = frozenset({"meta", "img", "br", "link", "input", "hr"})

    def __init__(self):
        super().__init__()
        self.links, self.images, self.stack, self.errors = [], [], [], []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "a":
            self.links.append(attrs["href"])
        if tag == "img":
            self.images.append(attrs)
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_endtag(self, tag):
        if not self.stack or self.stack.pop() != tag:
            self.errors.append(tag)


def test_the_page_shows_each_panels_source_and_links_its_images(src, tmp_path):
    out = tmp_path / "out"
    done = _build(src, out)
    page = (out / "index.html").read_text()
    assert page.startswith('<!DOCTYPE html>\n<html lang="en">')
    parsed = _Page()
    parsed.feed(page)
    assert parsed.stack == [] and parsed.errors == []  # every element closed, in order
    for panel in done:
        code = script_text((src / f"{panel.name}.py").read_text()).code
        assert code and '"""' not in code
        for line in code.splitlines():
            assert html.escape(line) in page
        assert panel.image in parsed.links
    assert "19_material_marble_tiled.png" in parsed.links
    # every image is a link to itself (the full-size PNG) and exists
    srcs = [img["src"] for img in parsed.images]
    assert len(srcs) == len(NAMES) + 1
    for name in srcs:
        assert name in parsed.links and (out / name).is_file()
        assert all(img["alt"] for img in parsed.images)
    # reStructuredText becomes HTML: roles and literals are code, nothing raw is left
    assert ":func:" not in page and ":class:" not in page and "``" not in page
    assert "<code>perlin</code>" in page and "<code>tl.sin</code>" in page
    assert "<code>texlib.Field</code>" in page
    assert "<em>emphasis</em>" in page and "<strong>strong</strong>" in page
    assert "Marble, reworded" in page
    # the times: the fastest of three renders, the kernel build apart
    assert "fastest of 3" in page and "kernel build" in page
    # a responsive grid, no external resource
    assert "grid-template-columns: repeat(auto-fill, minmax(" in page
    assert not re.search(r"(src|href)=\"(https?:)?//", page)
    assert "<script" not in page


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("``a < b``", "<code>a &lt; b</code>"),
        (":func:`texlib.fbm`", "<code>texlib.fbm</code>"),
        (":meth:`~texlib.Field.render`", "<code>render</code>"),
        (":doc:`the lectures </lectures>`", "<code>the lectures</code>"),
        (":math:`x^2`", "x^2"),
        ("`texlib <https://example.org>`_", "texlib"),
        ("2 * x * 3 and a*b", "2 * x * 3 and a*b"),
        ("*grain* & <tags>", "<em>grain</em> &amp; &lt;tags&gt;"),
    ],
)
def test_rst_inline_markup(text, expected):
    assert rst_inline(text) == expected


def test_script_text_splits_the_docstring_from_the_code():
    text = script_text('# comment\n"""Title\n\nFirst line\nsecond.\n"""\n\nimport x\n\nfield = x\n')
    assert text.title == "Title"
    assert text.definition == "First line\nsecond."
    assert text.code == "# comment\n\nimport x\n\nfield = x"
    assert script_text("field = 1\n").title == ""
    assert script_text("def (:\n").code == "def (:"  # a syntax error: all code


# --------------------------------------------------------------------------- watch and CLI


@pytest.mark.slow  # a whole build, then a rebuild: with the slow set (CI runs both)
def test_watch_renders_a_changed_script_again(src, tmp_path):
    out = tmp_path / "out"
    lines = []
    polls = []

    def stop():
        polls.append(len(lines))
        if len(polls) == 1:  # after the first build: an edit
            _edit(src / "12_marble.py", "seed=7", "seed=9")
            _later(src / "12_marble.py")
        if len(polls) == 2:  # a poll that finds nothing new
            assert (out / "12_marble.png").is_file()
        return len(polls) >= 3

    builds = watch_gallery(
        out, source_dir=src, size=SIZE, progress=lines.append, stop=stop, poll=0.01
    )
    assert builds == 2
    renders = [line for line in lines if " ms (fastest" in line]
    assert len(renders) == len(NAMES) + 1  # the first build, then the edited panel only
    assert "Marble, reworded" in renders[-1]
    assert any("watching 3 scripts" in line for line in lines)


def test_watch_reports_a_broken_script_and_goes_on(src, tmp_path):
    lines = []
    polls = []

    def stop():
        polls.append(1)
        if len(polls) == 1:
            (src / "01_pure_noise.py").write_text("field = (\n")
        if len(polls) == 2:
            # fixed, with another seed
            fixed = (gallery_dir() / "01_pure_noise.py").read_text().replace("seed=1", "seed=5")
            (src / "01_pure_noise.py").write_text(fixed)
            _later(src / "01_pure_noise.py")
        return len(polls) >= 3

    builds = watch_gallery(
        tmp_path / "out", source_dir=src, size=SIZE, progress=lines.append, stop=stop, poll=0.01
    )
    assert builds == 3
    assert sum(line.startswith("error: SyntaxError") for line in lines) == 1
    assert lines[-2].startswith("rendered 1 of 3 panels")  # the fixed script's build


def test_watch_stops_cleanly_on_ctrl_c(src, tmp_path, monkeypatch):
    def interrupt(seconds):
        raise KeyboardInterrupt

    monkeypatch.setattr(gallery.time, "sleep", interrupt)
    lines = []
    assert watch_gallery(tmp_path / "out", source_dir=src, size=SIZE, progress=lines.append) == 1
    assert lines[-1] == "stopped"


def test_cli_passes_force_jobs_and_watch(monkeypatch, tmp_path, capsys):
    seen = {}

    def fake(name):
        def run(out, **options):
            seen[name] = (out, options)
            return []

        return run

    monkeypatch.setattr(gallery, "build_gallery", fake("build"))
    monkeypatch.setattr(gallery, "watch_gallery", fake("watch"))
    assert (
        cli.main(["gallery", "--out", str(tmp_path), "--size", "40", "--force", "--jobs", "3"]) == 0
    )
    options = seen["build"][1]
    assert (options["size"], options["jobs"], options["force"]) == (40, 3, True)
    assert "wrote 0 panels (0 unchanged, skipped)" in capsys.readouterr().out
    assert cli.main(["gallery", "--out", str(tmp_path), "--watch", "-q"]) == 0
    assert seen["watch"][1] == {"size": 512, "jobs": None, "force": False, "progress": None}


# --------------------------------------------------------------------------- in a browser


def _chromium():
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    if found is None:
        if os.environ.get("CI") == "true":
            pytest.fail("CI=true but no chromium binary: .ci/run installs Debian's chromium")
        pytest.skip("no chromium binary (apt-get install chromium; CI installs it)")
    return found


# Added to a copy of the page: collects errors and console.error calls, and on load writes
# whether every image decoded into <pre id="texlib-check"> for --dump-dom to show.
_CHECK = """<script>
window.__errors = [];
const __error = console.error;
console.error = (...args) => { window.__errors.push(args.join(" ")); __error(...args); };
window.addEventListener("error", (e) => window.__errors.push(
  e.message || ("failed to load " + (e.target && (e.target.src || e.target.href)))), true);
window.addEventListener("load", () => {
  const images = [...document.images];
  const result = document.createElement("pre");
  result.id = "texlib-check";
  result.textContent = JSON.stringify({
    images: images.length,
    broken: images.filter((i) => !(i.complete && i.naturalWidth > 0)).map((i) => i.src),
    errors: window.__errors,
    width: document.documentElement.scrollWidth,
  });
  document.body.append(result);
});
</script>
"""


def _run_chromium(binary, *args):
    command = [
        binary,
        "--headless=new",
        "--disable-gpu",
        "--no-sandbox",
        "--hide-scrollbars",
        "--no-first-run",
        "--disable-dev-shm-usage",
        "--virtual-time-budget=5000",
        "--enable-logging=stderr",
        "--v=0",
        *args,
    ]
    return subprocess.run(command, capture_output=True, text=True, timeout=120)


# two browser starts, about 3 s: in the default run (CI installs chromium; elsewhere skipped)
def test_the_page_loads_in_a_browser_without_errors(src, tmp_path):
    binary = _chromium()
    out = tmp_path / "out"
    _build(src, out, size=48)
    page = (out / "index.html").read_text()
    checked = out / "index-check.html"  # beside the page: the same relative image paths
    checked.write_text(page.replace("<head>\n", "<head>\n" + _CHECK, 1))
    done = _run_chromium(binary, "--window-size=1280,2000", "--dump-dom", checked.as_uri())
    found = re.search(r'<pre id="texlib-check">(.*?)</pre>', done.stdout, re.S)
    assert found, f"no result in the page (chromium said: {done.stderr[-2000:]})"
    result = json.loads(html.unescape(found.group(1)))
    assert result["images"] == len(NAMES) + 1
    assert result["broken"] == [] and result["errors"] == []
    assert result["width"] <= 1280  # the grid fits the window: no horizontal scroll
    console = [
        line for line in done.stderr.splitlines() if "Uncaught" in line or "ERROR:CONSOLE" in line
    ]
    assert console == []
    shot = tmp_path / "gallery.png"
    done = _run_chromium(
        binary, "--window-size=1280,2000", f"--screenshot={shot}", (out / "index.html").as_uri()
    )
    assert shot.is_file(), done.stderr[-2000:]
    image = read_image(shot)
    assert image.shape[:2] == (2000, 1280) and np.ptp(image) > 0
