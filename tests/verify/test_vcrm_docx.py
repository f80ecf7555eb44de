"""The VCRM as a Word document: read back with python-docx, and converted to PDF by
LibreOffice (an independent reader of .docx), whose bookmarks are the document's headings;
the same bytes for the same inputs."""

from __future__ import annotations

import io
import os
import re
import shutil
import subprocess
import zipfile
from collections.abc import Callable
from pathlib import Path

import pytest

from tests.processes import run_tool

Cli = Callable[..., tuple[int, str, str]]


def git(folder: Path, *args: str) -> str:
    return subprocess.run(["git", *args], cwd=folder, check=True, capture_output=True,
                          text=True).stdout.strip()


def _versioned(project: Path) -> str:
    git(project, "init", "-q", "-b", "main")
    git(project, "config", "user.name", "Grace Hopper")
    git(project, "config", "user.email", "grace@example.org")
    (project / ".gitignore").write_text("out/\n", encoding="utf-8")
    git(project, "add", "-A")
    subprocess.run(["git", "commit", "-q", "-m", "CDR baseline"], cwd=project, check=True,
                   env={**os.environ, "GIT_COMMITTER_DATE": "2026-11-02T09:30:00+01:00",
                        "GIT_AUTHOR_DATE": "2026-11-02T09:30:00+01:00"})
    return git(project, "rev-parse", "HEAD")


def test_the_vcrm_reads_back(project: Path, cli: Cli, monkeypatch: pytest.MonkeyPatch
                             ) -> None:
    import docx

    monkeypatch.chdir(project)
    commit = _versioned(project)
    cli("verify", "--no-plots", "--accept", "VLS-TVC-6", "--comment", "QR-12 section 4")
    git(project, "add", "-A")
    git(project, "commit", "-q", "-m", "signed")  # a new commit: its own date
    commit = git(project, "rev-parse", "HEAD")
    date = git(project, "show", "-s", "--format=%cI", "HEAD")
    status, out, _ = cli("report", "--no-plots", "--format", "docx")
    assert status == 1 and out == f"wrote {project / 'out' / 'vcrm.docx'}\n"
    path = project / "out" / "vcrm.docx"
    document = docx.Document(str(path))
    paragraphs = [(p.style.name, p.text) for p in document.paragraphs]
    assert paragraphs[0] == ("Title", "Verification Cross-Reference Matrix")
    from datetime import UTC, datetime

    from reqtool import __version__

    stamp = datetime.fromisoformat(date).astimezone(UTC).strftime("%Y-%m-%d %H:%M:%S")
    assert paragraphs[1:5] == [
        ("Normal", "Project: VLS-1 first-stage TVC actuation system"),
        ("Normal", f"Baseline: git {commit} (clean)"),
        ("Normal", f"Date: {stamp} UTC (the commit date of the baseline)"),
        ("Normal", f"Tool: reqtool {__version__}")]
    headings = [text for style, text in paragraphs if style.startswith("Heading")]
    assert headings == ["1 Summary", "2 Verification cross-reference matrix",
                        "3 Not verified, failed and suspect", "requirements/vls1.yaml",
                        "4 Findings", "requirements/vls1.yaml", "5 Sign-offs"]
    matrix = document.tables[0]
    rows = [[cell.text for cell in row.cells] for row in matrix.rows]
    assert rows[0] == ["Requirement", "Title / text", "Method", "Artifact", "Result",
                       "Verdict", "Accepted by / at"]
    by_id = {row[0]: row for row in rows[1:]}
    assert len(by_id) == 8
    from reqtool.load.quantities import format_number
    from reqtool.verify.runner import verify_project

    gain = verify_project([project / "requirements"], plots=False).analyses[
        "analyses/vls1.yaml"].value("stability.min_gain_margin_db")
    assert gain is not None
    assert by_id["VLS-TVC-7"][2:6] == [
        "analysis\nanalysis", "analyses/vls1.yaml\nanalyses/vls1.yaml",
        f"stability.min_gain_margin_db = {format_number(gain, 4)} dB: pass\n"
        "stability.min_phase_margin_deg = 25.52°: fail", "failed"]
    assert by_id["VLS-TVC-2"][4].startswith("required_slew_rate_deg_s = ")
    assert " °/s × 1.5 = " in by_id["VLS-TVC-2"][4]
    assert by_id["VLS-TVC-2"][5] == "verified (synthetic evidence)"
    signed = by_id["VLS-TVC-6"][6].split("\n")
    assert signed[0] == "Grace Hopper <grace@example.org>"  # the repository's git identity
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", signed[1])
    assert matrix.rows[0]._tr.trPr is not None  # the header row repeats on every page
    bullets = [text for style, text in paragraphs if style == "List Bullet"]
    assert any(t.startswith("VLS-TVC-7 (failed): fails: stability.min_phase_margin_deg")
               for t in bullets)
    log = document.tables[1]
    assert [c.text for c in log.rows[1].cells] == [
        "1", "VLS-TVC-6", "verified", "Grace Hopper <grace@example.org>", signed[1],
        "QR-12 section 4"]
    properties = document.core_properties
    assert properties.created.strftime("%Y-%m-%d %H:%M:%S") == stamp
    assert properties.author == f"reqtool {__version__}"
    # The same inputs, the same bytes; every zip entry dated 1980-01-01.
    first = path.read_bytes()
    cli("report", "--no-plots", "--format", "docx")
    assert path.read_bytes() == first
    with zipfile.ZipFile(io.BytesIO(first)) as archive:
        assert {info.date_time for info in archive.infolist()} == {(1980, 1, 1, 0, 0, 0)}
    # An uncommitted change: the baseline says so, and the date is the report timestamp.
    doc = project / "requirements" / "vls1.yaml"
    doc.write_text(doc.read_text(encoding="utf-8") + "\n", encoding="utf-8")
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1790000000")
    cli("report", "--no-plots", "--format", "docx")
    texts = [p.text for p in docx.Document(str(path)).paragraphs]
    assert texts[2] == f"Baseline: git {commit} with uncommitted changes (dirty)"
    assert texts[3] == ("Date: 2026-09-21 14:13:20 UTC (the report timestamp: the work tree "
                        "differs from the commit)")


def _pdf_bookmarks(pdf: bytes) -> list[str]:
    """The outline titles of a PDF (UTF-16BE hex strings, as LibreOffice writes them)."""
    titles = re.findall(rb"/Title<FEFF([0-9A-Fa-f]*)>", pdf)
    return [bytes.fromhex(t.decode()).decode("utf-16-be") for t in titles]


def test_libreoffice_reads_the_headings_as_the_outline(project: Path, cli: Cli,
                                                       monkeypatch: pytest.MonkeyPatch,
                                                       tmp_path: Path) -> None:
    soffice = shutil.which("soffice") or shutil.which("libreoffice")
    if soffice is None:
        if os.environ.get("CI") == "true":
            pytest.fail("CI must install libreoffice-writer-nogui (.ci/run)")
        pytest.skip("LibreOffice not installed (apt-get install libreoffice-writer-nogui)")
    monkeypatch.chdir(project)
    cli("report", "--no-plots", "--format", "docx")
    out = tmp_path / "pdf"
    run_tool([soffice, f"-env:UserInstallation={(tmp_path / 'profile').as_uri()}",
              "--headless", "--convert-to", "pdf", "--outdir", out,
              project / "out" / "vcrm.docx"], check=True, timeout=180)
    pdf = (out / "vcrm.pdf").read_bytes()
    assert pdf.startswith(b"%PDF-")
    bookmarks = _pdf_bookmarks(pdf)
    assert bookmarks[:7] == ["1 Summary", "2 Verification cross-reference matrix",
                             "3 Not verified, failed and suspect", "requirements/vls1.yaml",
                             "4 Findings", "requirements/vls1.yaml", "5 Sign-offs"]
    assert bookmarks[7].startswith("Verification Cross-Reference Matrix: VLS-1")  # the title
    pages = len(re.findall(rb"/Type\s*/Page\b", pdf))
    assert pages >= 2  # the title page, then the matrix
