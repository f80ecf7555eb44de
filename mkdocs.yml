site_name: reqtool
site_description: Typed, physics-aware requirements for thrust vector control actuation systems
docs_dir: docs
theme:
  name: mkdocs
  # no web fonts, no CDN: the site builds and reads offline
  highlightjs: false
hooks:
  - docs/hooks/reqtool_docs.py   # renders the format and rule references from the code
exclude_docs: |
  hooks/
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
  - admonition
nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - The six-step method: method.md
  - Reference:
      - Requirement format: reference/format.md
      - Rules: reference/rules.md
      - Analysis file format: reference/analysis-format.md
  - Design: design.md
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
