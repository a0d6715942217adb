# Sphinx configuration of the cgakin API reference (make docs; pages from docs/api/build.py).
project = "cgakin"
author = "cgakin developers"
release = "0.1.0"
extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon", "myst_parser"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
autodoc_default_options = {"members": True, "undoc-members": True, "show-inheritance": False}
autodoc_member_order = "bysource"
myst_heading_anchors = 3
suppress_warnings = ["myst.header", "myst.xref_missing", "docutils", "autodoc"]
html_theme = "alabaster"
exclude_patterns = []
