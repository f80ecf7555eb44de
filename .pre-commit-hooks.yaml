# pre-commit hooks of reqtool: in a project's .pre-commit-config.yaml,
#   - repo: <this repository's URL>
#     rev: <a tag>
#     hooks:
#       - id: reqtool-check
- id: reqtool-check
  name: reqtool check
  description: Check typed TVC requirement documents (format, units, working envelope).
  entry: reqtool check
  language: python
  files: \.ya?ml$
  # Links (derived_from, duplicate ids) span the whole project: check it all, not just the
  # changed files.
  pass_filenames: false
  require_serial: true
- id: reqtool-check-files
  name: reqtool check (changed files only)
  description: Check only the changed requirement documents (faster; cross-file links are not
    resolved).
  entry: reqtool check
  language: python
  files: ^requirements/.*\.ya?ml$
