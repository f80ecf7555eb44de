# .github/workflows/reqtool.yml: check the requirement documents on every push and pull
# request, show the findings as code-scanning alerts (SARIF) and keep the HTML report.
name: reqtool

on:
  push:
    branches: [main]
  pull_request:

permissions:
  contents: read

jobs:
  requirements:
    runs-on: ubuntu-latest
    permissions:
      contents: read
      security-events: write  # to upload SARIF to code scanning
    steps:
      - uses: actions/checkout@v4

      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"

      - name: Install reqtool
        # In reqtool's own repository; elsewhere install it from where you get it, e.g.
        # python -m pip install "reqtool @ git+https://<host>/<owner>/reqtool@<tag>"
        run: python -m pip install .

      - name: Check the requirement documents
        id: check
        # Exit status 1 on an error finding: upload the findings first, fail the job below.
        continue-on-error: true
        run: reqtool check --format sarif --output reqtool.sarif

      - name: Upload the findings to code scanning
        if: ${{ !cancelled() && hashFiles('reqtool.sarif') != '' }}
        uses: github/codeql-action/upload-sarif@v3
        with:
          sarif_file: reqtool.sarif
          category: reqtool

      - name: Verify and write the HTML report
        id: report
        continue-on-error: true
        run: reqtool report --format html --output out

      - name: Keep the report
        if: ${{ !cancelled() && hashFiles('out/report.html') != '' }}
        uses: actions/upload-artifact@v4
        with:
          name: reqtool-report
          path: out/report.html

      - name: Fail on error findings or unverified requirements
        if: ${{ steps.check.outcome == 'failure' || steps.report.outcome == 'failure' }}
        run: |
          echo "reqtool check: ${{ steps.check.outcome }}, reqtool report: ${{ steps.report.outcome }}"
          exit 1
