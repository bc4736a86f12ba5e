"""A Sphinx extension that renders texlib's gallery panels for the site: each panel script
of ``gallery/`` is run, its field rendered, and shown beside its source, so the site and the
``texlib gallery`` command share one set of panel scripts."""

from __future__ import annotations

from pathlib import Path

SIZE = 192


def _write_page(app) -> None:
    import texlib as tl
    from texlib.gallery import kernels_of, load_field, panels, render_panel
    from texlib.io import write_image

    out = Path(app.srcdir) / "_generated" / "gallery"
    out.mkdir(parents=True, exist_ok=True)
    scripts = panels()
    loaded = [load_field(script) for script in scripts]
    tl.precompile([f for subject, _ in loaded for f in kernels_of(subject)])
    lines = [
        "Gallery",
        "=======",
        "",
        "The lecture notes' noise and formula panels (:doc:`/lectures`), then the materials of "
        ":doc:`/texturing` (base colour, normal map and lit on a sphere), each the ``field`` or "
        "``material`` of one script in ``gallery/``, rendered by one fused OpenCL kernel when "
        f"this site was built ({SIZE}x{SIZE}; ``texlib gallery`` renders them at any size).",
        "",
    ]
    for script, (subject, doc) in zip(scripts, loaded, strict=True):
        title, _, definition = doc.partition("\n")
        image = out / f"{script.stem}.png"
        write_image(image, render_panel(subject, (SIZE, SIZE)))
        title = title.strip()
        text = " ".join(definition.split()).replace("|", "\\|")  # |x| is not a substitution
        lines += [title, "-" * len(title), "", text, ""]
        lines += [f".. image:: gallery/{image.name}", f"   :alt: {title}", ""]
        lines += [f".. literalinclude:: ../../gallery/{script.name}", "   :language: python", ""]
    page = Path(app.srcdir) / "_generated" / "gallery.rst"
    text = "\n".join(lines) + "\n"
    if not page.exists() or page.read_text() != text:
        page.write_text(text)


def setup(app):
    app.connect("builder-inited", _write_page)
    return {"parallel_read_safe": True, "version": "1"}
