"""Diagnostics over JSON-RPC: the findings of ``reqtool check``, project-wide, while typing."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

from tests.lsp.lsp_client import REQTOOL, LspClient, uri

SEVERITY = {"error": 1, "warning": 2, "info": 3}


def check_json(root: Path) -> list[dict[str, object]]:
    done = subprocess.run([REQTOOL, "check", "--format", "json"], cwd=root,
                          capture_output=True, text=True, check=False)
    assert done.returncode in (0, 1), done.stderr
    findings: list[dict[str, object]] = json.loads(done.stdout)["findings"]
    return findings


def document_line(path: Path) -> int:
    lines = path.read_text(encoding="utf-8").split("\n")
    return next(i for i, line in enumerate(lines) if line.startswith("document:"))


def test_every_document_gets_the_findings_of_reqtool_check(project: Path,
                                                            server: LspClient) -> None:
    expected = check_json(project)
    assert any(f["rule"] == "design-point" and f["severity"] == "warning" for f in expected)
    documents = sorted((project / "requirements").glob("*.yaml"))
    for path in documents:
        server.open(path)
    # the file a check was for is published last: then every other file is up to date
    server.wait_diagnostics(uri(documents[-1]), version=1)
    got: list[tuple[object, ...]] = []
    for path in documents:
        for d in server.diagnostics[uri(path)]:
            got.append((path.name, d["code"], d["severity"], d["range"]["start"]["line"],
                        d["range"]["start"]["character"], d["message"].split("\n")[0]))
    want = []
    for f in expected:
        path = project / str(f["file"])
        line = int(f["line"]) - 1 if f["line"] is not None else document_line(path)
        column = int(f["column"]) - 1 if f["column"] is not None else 0
        want.append((path.name, f["rule"], SEVERITY[str(f["severity"])], line, column,
                     f["message"]))
    assert sorted(got, key=str) == sorted(want, key=str)
    assert len(want) > 10


def test_a_duplicate_id_in_another_file_and_an_unknown_parent_show_at_their_range(
        project: Path, server: LspClient) -> None:
    other = project / "requirements" / "extra.yaml"
    text = ("document: Extra\nrequirements:\n  - id: A5-TVC-1   # also in ariane5.yaml\n"
            "    kind: overshoot\n    max: 10 %\n  - id: X-2\n    kind: overshoot\n"
            "    max: 5 %\n    derived_from: [A5-TVC-9]\n")
    file_uri = server.open(other, text)
    diagnostics, _ = server.wait_diagnostics(file_uri, version=1)
    by_code = {d["code"]: d for d in diagnostics}
    duplicate = by_code["duplicate-id"]
    assert duplicate["range"]["start"] == {"line": 2, "character": 4}
    assert duplicate["range"]["end"] == {"line": 2, "character": len("  - id: A5-TVC-1")}
    assert "ariane5.yaml:" in duplicate["message"]
    unknown = by_code["unknown-link"]
    assert unknown["range"]["start"] == {"line": 8, "character": text.split("\n")[8].index("A5")}
    assert "did you mean 'A5-TVC-3'" in unknown["message"]

    server.change(file_uri, 2, text.replace("A5-TVC-1   #", "X-1   #").replace("A5-TVC-9",
                                                                             "A5-TVC-2"))
    diagnostics, _ = server.wait_diagnostics(file_uri, version=2)
    assert {"duplicate-id", "unknown-link"}.isdisjoint(d["code"] for d in diagnostics)


def test_an_edit_in_one_file_updates_the_findings_of_another(project: Path,
                                                             server: LspClient) -> None:
    ariane = project / "requirements" / "ariane5.yaml"
    ariane_uri = server.open(ariane)
    server.wait_diagnostics(ariane_uri, version=1)
    other = project / "requirements" / "first.yaml"
    text = "document: First\nrequirements:\n  - id: B-1\n    kind: overshoot\n    max: 10 %\n"
    first_uri = server.open(other, text)
    server.wait_diagnostics(first_uri, version=1)
    # files are read in check's order (ariane5.yaml before first.yaml), so the id of
    # first.yaml is the duplicate; renaming the one in ariane5.yaml clears first.yaml.
    server.change(first_uri, 2, text.replace("B-1", "A5-TVC-2"))
    diagnostics, _ = server.wait_diagnostics(first_uri, version=2)
    assert "duplicate-id" in {d["code"] for d in diagnostics}
    lines = ariane.read_text(encoding="utf-8")
    server.change(ariane_uri, 2, lines.replace("id: A5-TVC-2", "id: A5-TVC-2b"))
    server.wait_diagnostics(ariane_uri, version=2)
    assert "duplicate-id" not in {d["code"] for d in server.diagnostics[first_uri]}


def test_rapid_changes_are_debounced_into_one_check(project: Path) -> None:
    client = LspClient(project, "--debounce", "400")
    try:
        client.initialize()
        path = project / "requirements" / "ariane5.yaml"
        text = path.read_text(encoding="utf-8")
        file_uri = client.open(path)
        client.wait_diagnostics(file_uri, version=1)
        time.sleep(0.5)  # a quiet spell longer than the debounce
        for version in range(2, 9):
            client.change(file_uri, version, text.replace("min: 10 Hz", f"min: {version} Hz"))
        diagnostics, _ = client.wait_diagnostics(file_uri, version=8)
        time.sleep(0.6)
        # the first change after a quiet spell is checked at once (version 2), the burst
        # after it once, after its last change: versions 3-7 were never checked
        assert client.versions[file_uri] == [1, 2, 8]
        assert any("bandwidth 8 Hz has no amplitude" in d["message"] for d in diagnostics)
    finally:
        client.close()


def test_invalid_yaml_is_one_diagnostic_at_its_place_and_clears_when_fixed(
        project: Path, server: LspClient) -> None:
    path = project / "requirements" / "ariane5.yaml"
    text = path.read_text(encoding="utf-8")
    file_uri = server.open(path, text.replace("kind: slew_rate", "kind: [slew_rate"))
    diagnostics, _ = server.wait_diagnostics(file_uri, version=1)
    assert len(diagnostics) == 1 and diagnostics[0]["code"] == "invalid-yaml"
    assert diagnostics[0]["message"].startswith("invalid YAML")
    done = subprocess.run([REQTOOL, "check", "requirements/ariane5.yaml"], cwd=project,
                          input=None, capture_output=True, text=True, check=False)
    assert done.returncode == 0 or done.returncode == 1  # the file on disk is still valid
    path.with_name("broken.yaml").write_text(text.replace("kind: slew_rate",
                                                          "kind: [slew_rate"), encoding="utf-8")
    broken = subprocess.run([REQTOOL, "check", "requirements/broken.yaml"], cwd=project,
                            capture_output=True, text=True, check=False)
    line, column = broken.stderr.split(":")[1:3]
    assert diagnostics[0]["range"]["start"] == {"line": int(line) - 1,
                                                "character": int(column) - 1}
    server.change(file_uri, 2, text)
    diagnostics, _ = server.wait_diagnostics(file_uri, version=2)
    assert "invalid-yaml" not in {d["code"] for d in diagnostics}


def test_analysis_files_are_validated_like_reqtool_analyze_without_running(
        project: Path, server: LspClient) -> None:
    path = project / "analyses" / "vls1.yaml"
    text = path.read_text(encoding="utf-8")
    file_uri = server.open(path)
    diagnostics, _ = server.wait_diagnostics(file_uri, version=1)
    assert diagnostics == []
    bad = text.replace("Z_beta: 27 m/s^2/rad", "Z_beta: 27 m/s", 1)
    assert bad != text
    server.change(file_uri, 2, bad)
    diagnostics, _ = server.wait_diagnostics(file_uri, version=2)
    assert [d["code"] for d in diagnostics] == ["invalid-analysis"]
    path.with_name("bad.yaml").write_text(bad, encoding="utf-8")
    run = subprocess.run([REQTOOL, "analyze", "analyses/bad.yaml"], cwd=project,
                         capture_output=True, text=True, check=False)
    assert run.returncode == 2
    where, _, message = run.stderr.strip().partition(": ")
    line = int(where.split(":")[1])
    assert diagnostics[0]["message"] == message
    assert diagnostics[0]["range"]["start"]["line"] == line - 1
    assert not (project / "out").exists()  # validated, nothing simulated or cached


def test_yaml_that_is_no_requirement_document_gets_no_diagnostics(
        project: Path, server: LspClient) -> None:
    workflow = project / ".github" / "workflows" / "ci.yaml"
    workflow.parent.mkdir(parents=True)
    workflow.write_text("on: [push]\njobs:\n  check:\n    runs-on: ubuntu-latest\n",
                        encoding="utf-8")
    file_uri = server.open(workflow)  # `on:` is a boolean key: not even a valid document
    server.wait_diagnostics(file_uri)
    assert server.diagnostics[file_uri] == []
    server.notify("textDocument/hover", {})  # a malformed notification is ignored
    other = project / "notes.yaml"
    other_uri = server.open(other, "title: meeting notes\nitems: [a, b]\n")
    server.wait_diagnostics(other_uri)
    assert server.diagnostics[other_uri] == []
    ariane = server.open(project / "requirements" / "ariane5.yaml")
    server.wait_diagnostics(ariane)
    assert server.diagnostics[ariane] and server.diagnostics[file_uri] == []


def test_reqtool_version_does_not_import_the_language_server() -> None:
    code = ("import sys; from reqtool.cli.main import main\n"
            "try:\n    main(['--version'])\nexcept SystemExit:\n    pass\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in "
            "('pygls', 'lsprotocol') or m.startswith('reqtool.lsp')))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    assert done.stdout.strip().splitlines()[-1] == "[]"


def test_a_changed_config_and_a_new_file_on_disk_are_picked_up(project: Path,
                                                               server: LspClient) -> None:
    ariane = project / "requirements" / "ariane5.yaml"
    ariane_uri = server.open(ariane)
    diagnostics, _ = server.wait_diagnostics(ariane_uri, version=1)
    assert "bandwidth-without-amplitude" in {d["code"] for d in diagnostics}
    config = project / "reqtool.toml"
    config.write_text(config.read_text(encoding="utf-8")
                      + 'bandwidth-without-amplitude = "off"\n', encoding="utf-8")
    server.notify("workspace/didChangeWatchedFiles",
                  {"changes": [{"uri": uri(config), "type": 2}]})
    diagnostics, _ = server.wait_diagnostics(ariane_uri)
    assert "bandwidth-without-amplitude" not in {d["code"] for d in diagnostics}
    assert diagnostics  # the other findings stay
    new = project / "requirements" / "zz_new.yaml"
    new.write_text("document: New\nrequirements:\n  - id: A5-TVC-1\n    kind: overshoot\n"
                   "    max: 5 %\n", encoding="utf-8")
    server.notify("workspace/didChangeWatchedFiles", {"changes": [{"uri": uri(new), "type": 1}]})
    diagnostics, _ = server.wait_diagnostics(uri(new))  # published although not open
    assert [d["range"]["start"]["line"] for d in diagnostics
            if d["code"] == "duplicate-id"] == [2]


def test_a_deleted_file_has_its_diagnostics_cleared(project: Path, server: LspClient) -> None:
    doomed = project / "requirements" / "castor120.yaml"
    ariane_uri = server.open(project / "requirements" / "ariane5.yaml")
    server.wait_diagnostics(ariane_uri)
    assert server.diagnostics.get(uri(doomed))  # published although not open
    doomed.unlink()
    server.notify("workspace/didChangeWatchedFiles",
                  {"changes": [{"uri": uri(doomed), "type": 3}]})
    diagnostics, _ = server.wait_diagnostics(uri(doomed))
    assert diagnostics == []


def test_bad_usage_is_one_line_and_the_server_ends_with_its_input(project: Path) -> None:
    done = subprocess.run([REQTOOL, "lsp", "--debounce", "-5"], capture_output=True,
                          text=True, check=False)
    assert done.returncode == 2
    assert done.stderr == "reqtool: --debounce must be between 0 and 10000 ms\n"
    client = LspClient(project)
    client.initialize()
    assert client.process.stdin is not None
    client.process.stdin.close()  # the editor went away without shutdown/exit
    assert client.process.wait(timeout=30) is not None
    assert b"Traceback" not in (client.process.stderr.read() if client.process.stderr else b"")


def test_a_broken_config_is_a_diagnostic_on_it_and_the_defaults_apply(
        project: Path) -> None:
    config = project / "reqtool.toml"
    config.write_text('paths = ["requirements"]\nslew_rate_tolerance = "a lot"\n',
                      encoding="utf-8")
    client = LspClient(project)
    try:
        client.initialize()
        ariane_uri = client.open(project / "requirements" / "ariane5.yaml")
        diagnostics, _ = client.wait_diagnostics(uri(config))
        assert [(d["code"], d["range"]["start"]["line"]) for d in diagnostics] == [
            ("invalid-config", 1)]
        assert "slew_rate_tolerance" in diagnostics[0]["message"]
        # published before the config's own diagnostic, with the default settings
        assert "bandwidth-without-amplitude" in {d["code"] for d in
                                                 client.diagnostics[ariane_uri]}
        config.write_text('paths = ["requirements"]\n', encoding="utf-8")
        client.notify("workspace/didChangeWatchedFiles",
                      {"changes": [{"uri": uri(config), "type": 2}]})
        diagnostics, _ = client.wait_diagnostics(uri(config))
        assert diagnostics == []
    finally:
        client.close()


def test_incremental_changes_are_applied_as_an_editor_sends_them(project: Path,
                                                                 server: LspClient) -> None:
    path = project / "requirements" / "ariane5.yaml"
    text = path.read_text(encoding="utf-8")
    file_uri = server.open(path)
    server.wait_diagnostics(file_uri, version=1)
    row = next(i for i, line in enumerate(text.split("\n")) if "min: 10 Hz" in line)
    column = text.split("\n")[row].index("10 Hz")
    server.notify("textDocument/didChange", {
        "textDocument": {"uri": file_uri, "version": 2},
        "contentChanges": [{"range": {"start": {"line": row, "character": column},
                                      "end": {"line": row, "character": column + 2}},
                            "text": "12"}]})
    diagnostics, _ = server.wait_diagnostics(file_uri, version=2)
    assert any(d["message"].startswith("bandwidth 12 Hz has no amplitude")
               for d in diagnostics)
