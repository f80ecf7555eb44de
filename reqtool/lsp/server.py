"""The pygls server of ``reqtool lsp``: LSP messages in, the project's findings out.

Diagnostics are published on open and, debounced, on change: for the file edited (with its
version) and for every other file of the project whose findings changed with it (a duplicate
id, an unknown ``derived_from``). Positions are converted between the editor's encoding
(UTF-16 by default) and the code-point columns of the check by pygls' position codec.
"""

from __future__ import annotations

import asyncio
import logging
import math
from pathlib import Path
from typing import Any

from lsprotocol import types as lsp
from pygls.lsp.server import LanguageServer
from pygls.uris import from_fs_path, to_fs_path

from reqtool import __version__
from reqtool.load.diagnostics import Finding, Severity
from reqtool.lsp.actions import Action, code_actions
from reqtool.lsp.completion import complete
from reqtool.lsp.hover import hover, link_at
from reqtool.lsp.project import ANALYSIS, DOCUMENT, OTHER, FileState, Project, Projects
from reqtool.lsp.text_spans import Span, position_span

_SEVERITY = {Severity.ERROR: lsp.DiagnosticSeverity.Error,
             Severity.WARNING: lsp.DiagnosticSeverity.Warning,
             Severity.INFO: lsp.DiagnosticSeverity.Information}
_KINDS = {"kind": lsp.CompletionItemKind.Enum, "field": lsp.CompletionItemKind.Field,
          "unit": lsp.CompletionItemKind.Unit, "id": lsp.CompletionItemKind.Reference}

log = logging.getLogger(__name__)


class ReqtoolServer(LanguageServer):
    """The server, its projects, and what it last published for each file."""

    def __init__(self, debounce: float) -> None:
        super().__init__("reqtool", __version__,
                         text_document_sync_kind=lsp.TextDocumentSyncKind.Incremental)
        self.debounce = debounce
        self.projects = Projects()
        self.published: dict[str, list[Any]] = {}
        self.pending: dict[Path, asyncio.TimerHandle] = {}
        self.last_change: dict[Path, float] = {}
        self.published_for: dict[Path, set[str]] = {}  # the uris published, per project

    # -- positions -------------------------------------------------------------------
    def to_client(self, lines: list[str], span: Span) -> lsp.Range:
        """A span (code-point columns) in the position encoding agreed with the client."""
        encoding = self.workspace.position_encoding or lsp.PositionEncodingKind.Utf16
        codec = {lsp.PositionEncodingKind.Utf16: "utf-16-le",
                 lsp.PositionEncodingKind.Utf8: "utf-8"}.get(encoding)  # type: ignore[call-overload]
        width = 2 if codec == "utf-16-le" else 1

        def units(line: int, column: int) -> int:
            text = lines[line] if line < len(lines) else ""
            if codec is None or text.isascii():
                return column
            return len(text[:column].encode(codec)) // width

        return lsp.Range(lsp.Position(span.line, units(span.line, span.column)),
                         lsp.Position(span.end_line, units(span.end_line, span.end_column)))

    def from_client(self, uri: str, position: lsp.Position) -> tuple[int, int]:
        document = self.workspace.get_text_document(uri)
        found = document.position_codec.position_from_client_units(document.lines, position)
        return found.line, found.character

    # -- the project of a file -----------------------------------------------------
    def locate(self, uri: str) -> tuple[Project, Path] | None:
        path = to_fs_path(uri)
        if path is None:
            return None
        resolved = Path(path).resolve()
        return self.projects.for_file(resolved), resolved

    def schedule(self, project: Project, uri: str, version: int | None, delay: float) -> None:
        """Check the project after ``delay``; a change after a quiet spell (no change for
        a debounce interval) at once, changes in quick succession once after the last."""
        key = project.config.root
        loop = asyncio.get_running_loop()
        now = loop.time()
        quiet = now - self.last_change.get(key, -math.inf) >= delay
        self.last_change[key] = now
        handle = self.pending.pop(key, None)
        if handle is not None:
            handle.cancel()
        elif quiet:
            delay = 0.0
        self.pending[key] = loop.call_later(delay, self.publish, project, uri, version)

    def publish(self, project: Project, uri: str, version: int | None) -> None:
        self.pending.pop(project.config.root, None)
        findings = project.findings()
        states = list(project.states.values())
        edited = [s for s in states if from_fs_path(str(s.path)) == uri]
        others = [s for s in states if from_fs_path(str(s.path)) != uri]
        for state in [*others, *edited]:  # the edited file last: then all are up to date
            file_uri = from_fs_path(str(state.path)) or uri
            diagnostics = self.diagnostics(state, findings.get(state.path, []))
            if file_uri == uri or self.published.get(file_uri) != diagnostics:
                self.published[file_uri] = diagnostics
                self.text_document_publish_diagnostics(lsp.PublishDiagnosticsParams(
                    file_uri, diagnostics, version if file_uri == uri else None))
        current = {from_fs_path(str(s.path)) for s in states}
        error, config = project.config_error, project.config_path
        if error is not None and config is not None:  # the config's own defect, at its line
            config_uri = from_fs_path(str(config))
            try:
                lines = config.read_text(encoding="utf-8").split("\n")
            except (OSError, UnicodeDecodeError):
                lines = [""]
            if config_uri is not None:
                current.add(config_uri)
                self.text_document_publish_diagnostics(lsp.PublishDiagnosticsParams(
                    config_uri, [lsp.Diagnostic(
                        self.to_client(lines, position_span(lines, error.position)),
                        f"{error.message} (reqtool uses the default settings meanwhile)",
                        severity=lsp.DiagnosticSeverity.Error, code="invalid-config",
                        source="reqtool")]))
        before = self.published_for.get(project.config.root, set())
        for file_uri in before - current:  # deleted, or no longer a document: clear it
            self.published.pop(file_uri, None)
            self.text_document_publish_diagnostics(lsp.PublishDiagnosticsParams(file_uri, []))
        self.published_for[project.config.root] = {u for u in current if u is not None}

    def diagnostics(self, state: FileState, findings: list[Finding]) -> list[lsp.Diagnostic]:
        lines = state.lines
        out = []
        if state.error is not None:
            span = position_span(lines, state.error.position)
            code = "invalid-analysis" if state.role != DOCUMENT else "invalid-yaml"
            if state.yaml is None:
                code = "invalid-yaml"
            out.append(lsp.Diagnostic(self.to_client(lines, span), state.error.message,
                                      severity=lsp.DiagnosticSeverity.Error, code=code,
                                      source="reqtool"))
        header = state.yaml.positions.get(("document",)) if state.yaml else None
        for finding in findings:
            span = position_span(lines, finding.position or header)
            message = "\n".join((finding.message, *finding.notes))
            out.append(lsp.Diagnostic(
                self.to_client(lines, span), message, severity=_SEVERITY[finding.severity],
                code=finding.rule, source="reqtool",
                data={"requirement": finding.requirement} if finding.requirement else None))
        return out

    def action(self, uri: str, lines: list[str], action: Action,
               context: list[lsp.Diagnostic]) -> lsp.CodeAction:
        edits = [lsp.TextEdit(self.to_client(lines, e.span), e.new_text) for e in action.edits]
        related = []
        if action.finding is not None:
            span = self.to_client(lines, position_span(lines, action.finding.position))
            related = [d for d in context if d.code == action.finding.rule
                       and d.range.start.line == span.start.line] or [
                lsp.Diagnostic(span, action.finding.message, code=action.finding.rule,
                               source="reqtool")]
        kind = lsp.CodeActionKind.SourceFixAll if action.fix_all else lsp.CodeActionKind.QuickFix
        return lsp.CodeAction(action.title, kind=kind, diagnostics=related or None,
                              is_preferred=action.preferred or None,
                              edit=lsp.WorkspaceEdit(changes={uri: edits}))


def build_server(debounce: float) -> ReqtoolServer:
    server = ReqtoolServer(debounce)

    @server.feature(lsp.INITIALIZED)
    def initialized(ls: ReqtoolServer, params: lsp.InitializedParams) -> None:
        root = ls.workspace.root_path
        ls.projects.workspace_root = Path(root).resolve() if root else None

    @server.feature(lsp.TEXT_DOCUMENT_DID_OPEN)
    def did_open(ls: ReqtoolServer, params: lsp.DidOpenTextDocumentParams) -> None:
        found = ls.locate(params.text_document.uri)
        if found is not None:
            project, path = found
            project.set_buffer(path, params.text_document.text)
            ls.schedule(project, params.text_document.uri, params.text_document.version, 0.0)

    @server.feature(lsp.TEXT_DOCUMENT_DID_CHANGE)
    def did_change(ls: ReqtoolServer, params: lsp.DidChangeTextDocumentParams) -> None:
        uri = params.text_document.uri
        found = ls.locate(uri)
        if found is not None:
            project, path = found
            project.set_buffer(path, ls.workspace.get_text_document(uri).source)
            ls.schedule(project, uri, params.text_document.version, ls.debounce)

    @server.feature(lsp.TEXT_DOCUMENT_DID_SAVE)
    def did_save(ls: ReqtoolServer, params: lsp.DidSaveTextDocumentParams) -> None:
        found = ls.locate(params.text_document.uri)
        if found is not None:
            ls.schedule(found[0], params.text_document.uri, None, ls.debounce)

    @server.feature(lsp.TEXT_DOCUMENT_DID_CLOSE)
    def did_close(ls: ReqtoolServer, params: lsp.DidCloseTextDocumentParams) -> None:
        found = ls.locate(params.text_document.uri)
        if found is not None:
            project, path = found
            project.set_buffer(path, None)
            ls.schedule(project, params.text_document.uri, None, 0.0)

    @server.feature(lsp.WORKSPACE_DID_CHANGE_WATCHED_FILES)
    def watched(ls: ReqtoolServer, params: lsp.DidChangeWatchedFilesParams) -> None:
        configs = {"reqtool.toml", "pyproject.toml"}
        if any(c.uri.rsplit("/", 1)[-1] in configs for c in params.changes):
            for project in ls.projects.reset():
                ls.schedule(project, "", None, ls.debounce)
            return
        for change in params.changes:
            found = ls.locate(change.uri)
            if found is not None:
                if change.type != lsp.FileChangeType.Changed:
                    found[0].rediscover()
                ls.schedule(found[0], change.uri, None, ls.debounce)

    @server.feature(lsp.TEXT_DOCUMENT_HOVER)
    def on_hover(ls: ReqtoolServer, params: lsp.HoverParams) -> lsp.Hover | None:
        found = ls.locate(params.text_document.uri)
        state = found[0].state(found[1]) if found else None
        if found is None or state is None or state.doc is None:
            return None
        line, column = ls.from_client(params.text_document.uri, params.position)
        result = hover(found[0], state, line, column)
        if result is None:
            return None
        text, where = result
        span = Span(where[0], where[1], where[0], where[2]) if where else None
        return lsp.Hover(lsp.MarkupContent(lsp.MarkupKind.Markdown, text),
                         ls.to_client(state.lines, span) if span else None)

    @server.feature(lsp.TEXT_DOCUMENT_DEFINITION)
    def definition(ls: ReqtoolServer, params: lsp.DefinitionParams) -> lsp.Location | None:
        found = ls.locate(params.text_document.uri)
        state = found[0].state(found[1]) if found else None
        if found is None or state is None:
            return None
        line, column = ls.from_client(params.text_document.uri, params.position)
        link = link_at(state, line, column)
        target = found[0].declared(link[0]) if link else None
        if target is None:
            return None
        parent, declared = target
        lines = parent.lines
        span = position_span(lines, declared.position)
        return lsp.Location(from_fs_path(str(parent.path)) or "", ls.to_client(lines, span))

    @server.feature(lsp.TEXT_DOCUMENT_COMPLETION,
                    lsp.CompletionOptions(trigger_characters=[":", " ", "["]))
    def completion(ls: ReqtoolServer, params: lsp.CompletionParams) -> lsp.CompletionList:
        uri = params.text_document.uri
        found = ls.locate(uri)
        if found is None:
            return lsp.CompletionList(False, [])
        state = found[0].state(found[1])
        if state is None or state.role == ANALYSIS or (state.role == OTHER
                                                       and state.yaml is not None):
            return lsp.CompletionList(False, [])  # an analysis file, or other YAML
        document = ls.workspace.get_text_document(uri)
        line, column = ls.from_client(uri, params.position)
        ids = [d.id for d in found[0].ids()]
        items = complete(document.source.split("\n"), line, column, ids)
        return lsp.CompletionList(False, [
            lsp.CompletionItem(item.label, kind=_KINDS[item.what], detail=item.detail or None)
            for item in items])

    @server.feature(lsp.TEXT_DOCUMENT_CODE_ACTION, lsp.CodeActionOptions(
        code_action_kinds=[lsp.CodeActionKind.QuickFix, lsp.CodeActionKind.SourceFixAll]))
    def on_code_action(ls: ReqtoolServer, params: lsp.CodeActionParams
                       ) -> list[lsp.CodeAction] | None:
        uri = params.text_document.uri
        found = ls.locate(uri)
        state = found[0].state(found[1]) if found else None
        if found is None or state is None or state.doc is None:
            return None
        findings = found[0].findings().get(state.path, [])
        first, _ = ls.from_client(uri, params.range.start)
        last, _ = ls.from_client(uri, params.range.end)
        lines = state.lines
        return [ls.action(uri, lines, action, list(params.context.diagnostics))
                for action in code_actions(state, findings, first, last)]

    return server


def serve(debounce: float = 0.05) -> None:
    """Run the server on stdin/stdout until the client exits."""
    build_server(debounce).start_io()
