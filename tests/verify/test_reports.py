"""The HTML report and the Excel workbook, as a reviewer sees them."""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest

from reqtool.report.writer import write_reports
from reqtool.verify.runner import verify_project

Cli = Callable[..., tuple[int, str, str]]
HOSTILE_TITLE = '=HYPERLINK("http://evil.invalid","x") <script>alert(1)</script>'


@pytest.fixture
def hostile(project: Path) -> Path:
    doc = project / "requirements" / "vls1.yaml"
    doc.write_text(doc.read_text().replace("title: Overshoot", f"title: '{HOSTILE_TITLE}'"))
    return project


def test_verify_with_report_writes_both_files(project: Path, cli: Cli,
                                              monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(project)
    status, out, _ = cli("verify", "--no-plots", "--report", "out")
    assert status == 1  # VLS-TVC-7 fails: the loop has less phase margin than it requires
    line = next(x for x in out.splitlines() if x.startswith("VLS-TVC-7"))
    assert "failed" in line and "stability_margin" in line
    assert "wrote out/report.html" in out and "wrote out/traceability.xlsx" in out
    status, out, _ = cli("report", "--no-plots", "--format", "json")
    assert status == 1 and (project / "out" / "report.json").exists()  # VLS-TVC-7 again


def test_html_is_deterministic_self_contained_and_escaped(
        hostile: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    result = verify_project([hostile / "requirements"])
    first, second = tmp_path / "a", tmp_path / "b"
    write_reports(result, first, ("html",))
    write_reports(verify_project([hostile / "requirements"]), second, ("html",))
    html = (first / "report.html").read_bytes()
    assert html == (second / "report.html").read_bytes()
    text = html.decode()
    assert "2023-11-14 22:13:20 UTC" in text
    assert "<script>alert(1)</script>" not in text
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in text
    assert "http://" not in text.replace("http://www.w3.org", "").replace(
        "http://purl.org", "").replace("http://creativecommons.org", "").replace(
        "http://evil.invalid", "")  # nothing fetched from a network: no external resources
    assert 'src="http' not in text and "<link" not in text
    assert text.count("<svg") >= 10  # envelope, analysis plots, campaign distributions
    assert "cumulative distribution" in text and "Monte Carlo campaigns" in text
    assert "VLS-TVC-3" in text and "measured_bandwidth_hz" in text


def test_workbook_reads_back(hostile: Path, tmp_path: Path) -> None:
    from openpyxl import load_workbook

    write_reports(verify_project([hostile / "requirements"], plots=False), tmp_path, ("xlsx",))
    book = load_workbook(tmp_path / "traceability.xlsx")
    assert book.sheetnames == ["Requirements", "Documents", "Findings", "Traceability",
                               "Coverage", "Links", "Analysis results", "Campaign results",
                               "Evidence"]
    requirements = book["Requirements"]
    assert requirements.freeze_panes == "A2"
    assert requirements.auto_filter.ref.startswith("A1:")
    header = [c.value for c in requirements[1]]
    assert header[:3] == ["id", "document", "file"]
    rows = {r[0]: r for r in requirements.iter_rows(min_row=2, values_only=True)}
    assert rows["VLS-TVC-2"][6] == "min 4 deg/s" and rows["VLS-TVC-2"][8] == "verified"
    assert rows["VLS-TVC-7"][6] == "gain_margin 6 dB; phase_margin 45 deg"
    hostile_cell = next(c for c in requirements["E"] if c.value == HOSTILE_TITLE)
    assert hostile_cell.data_type == "s"  # stored as text, never as a formula
    verdict_cell = next(c for c in requirements["I"] if c.value == "verified")
    assert verdict_cell.fill.fgColor.rgb.endswith("DAFBE1")
    documents = book["Documents"]
    assert [c.value for c in documents[1]][3:] == ["β_max [deg]", "ω_SR [deg/s]", "D_P [Hz]"]
    results = {r[1]: r for r in book["Analysis results"].iter_rows(min_row=2, values_only=True)}
    assert results["required_slew_rate_deg_s"][3] == "deg/s"
    assert 2.2 < results["required_slew_rate_deg_s"][2] < 2.8
    campaign = {r[3]: r for r in book["Campaign results"].iter_rows(min_row=2, values_only=True)}
    p997 = campaign["campaign.p99_7_ci_high.required_slew_rate_deg_s"]
    assert p997[1] == 2000 and p997[5] == "deg/s" and 2.3 < p997[4] < 3.0
    evidence = list(book["Evidence"].iter_rows(min_row=2, values_only=True))
    assert any(r[3] == "measured_slew_rate_deg_s" and r[1] == "yes" for r in evidence)


def _chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


def test_report_in_headless_chromium(project: Path, tmp_path: Path) -> None:
    if _chromium() is None or shutil.which("chromedriver") is None:
        if os.environ.get("CI"):
            pytest.fail("chromium and chromedriver must be installed in CI (.ci/run does it)")
        pytest.skip("chromium/chromedriver not installed (apt-get install chromium "
                    "chromium-driver)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import Select

    write_reports(verify_project([project / "requirements"]), tmp_path, ("html",))
    options = webdriver.ChromeOptions()
    options.binary_location = _chromium() or ""
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync",
                 f"--user-data-dir={tmp_path / 'profile'}"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=options)
    try:
        driver.get((tmp_path / "report.html").as_uri())
        rows = driver.find_elements(By.CSS_SELECTOR, "#matrix-table tbody tr")
        assert len(rows) == 8
        assert rows[0].find_element(By.TAG_NAME, "td").text == "VLS-SYS-1"
        Select(driver.find_element(By.ID, "verdict-filter")).select_by_value("not verified")
        visible = [r for r in rows if r.is_displayed()]
        assert [r.find_element(By.TAG_NAME, "td").text for r in visible] == ["VLS-TVC-6"]
        assert driver.find_element(By.ID, "shown-count").text == "1 shown"
        Select(driver.find_element(By.ID, "verdict-filter")).select_by_value("")
        driver.find_element(By.CSS_SELECTOR, "th[data-col='3']").click()  # sort by verdict
        first = driver.find_element(By.CSS_SELECTOR, "#matrix-table tbody tr td:nth-child(4)")
        assert first.text == "failed"  # VLS-TVC-7, its phase margin
        errors = [e for e in driver.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
        assert errors == []
    finally:
        driver.quit()
