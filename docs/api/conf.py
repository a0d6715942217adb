# Sphinx configuration of the cgakin documentation site (make docs; sources written by
# docs/api/build.py: the landing page, the guide docs/*.md, the API reference, the figures).
project = "cgakin"
author = "cgakin developers"
release = "0.1.0"
# No napoleon: the docstrings have no Google or NumPy sections, and napoleon would read the
# first line of a property's docstring ("(3,3) rotation from world to camera axes: x_cam =
# R x + t") as a type followed by a description.
extensions = ["sphinx.ext.autodoc", "myst_parser"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
autodoc_default_options = {"members": True, "undoc-members": True, "show-inheritance": False}
autodoc_member_order = "bysource"
# Anchors for every heading level, as GitHub makes them, so that a link such as
# [text](ik.md#heading-anchor) works both on GitHub and in the site.
myst_heading_anchors = 6
html_theme = "alabaster"
html_title = "cgakin"
exclude_patterns = []


# The docstrings are plain text for help() as much as reStructuredText for this site, and
# write absolute values and norms as |x|, which reStructuredText reads as a substitution
# reference (none is defined: "Undefined substitution referenced").  Escape those bars so
# that the page shows |x| as written; inline literals, interpreted text, literal blocks
# (after "::", directives included) and doctest blocks are left as they are.
import re

_SUBSTITUTION = re.compile(r"(?<![\\\w|])\|(?=[^\s|])([^|\n]*?[^\s|\\])\|(?![\w|])")
_LITERAL = re.compile(r"(``.+?``|`[^`]+`)")


def _escape_bars(text):
    parts = _LITERAL.split(text)
    parts[::2] = [_SUBSTITUTION.sub(r"\\|\1\\|", p) for p in parts[::2]]
    return "".join(parts)


def _escape_substitution_bars(app, what, name, obj, options, lines):
    literal_indent = None  # the indentation of the line that opened a literal block
    doctest = False
    for i, line in enumerate(lines):
        stripped = line.strip()
        indent = len(line) - len(line.lstrip())
        if literal_indent is not None:
            if not stripped or indent > literal_indent:
                continue
            literal_indent = None
        if doctest or stripped.startswith(">>>"):
            doctest = bool(stripped)
            continue
        lines[i] = _escape_bars(line)
        if stripped.endswith("::"):
            literal_indent = indent


def setup(app):
    app.connect("autodoc-process-docstring", _escape_substitution_bars)
