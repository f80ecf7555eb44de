"""Verification artifacts: analysis files (run once, cached by input fingerprint) and
evidence files (read once per run), resolved strictly inside the project folder."""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from reqtool import __version__
from reqtool.atomic_write import write_atomic
from reqtool.load.diagnostics import SourceError
from reqtool.verify.baseline import file_fingerprint, input_fingerprint
from reqtool.verify.campaign_results import CampaignRecord, distributions, flatten
from reqtool.verify.evidence import Evidence, read_evidence

T = TypeVar("T")

ANALYSIS_SUFFIXES = (".yaml", ".yml")
EVIDENCE_SUFFIXES = (".csv",)


class ArtifactError(ValueError):
    """A link whose artifact cannot be used; ``code`` names the finding."""

    def __init__(self, code: str, message: str) -> None:
        self.code = code
        super().__init__(message)


def resolve_artifact(root: Path, name: str) -> Path:
    """``name`` relative to the project root; refuse anything that leaves the project."""
    candidate = Path(name)
    if candidate.is_absolute() or ".." in candidate.parts:
        raise ArtifactError("link-outside-project", f"artifact '{name}' leaves the project "
                            "folder; give a path relative to the project root, inside it")
    path = (root / candidate).resolve()
    try:
        path.relative_to(root.resolve())
    except ValueError:
        raise ArtifactError("link-outside-project", f"artifact '{name}' resolves outside the "
                            "project folder (a symbolic link?); keep artifacts inside it") from None
    if not path.is_file():
        raise ArtifactError("unknown-artifact", f"artifact '{name}' does not exist (looked "
                            f"for {path})")
    return path


@dataclass(slots=True)
class AnalysisRecord:
    """The results of one analysis file, fresh or from the cache."""

    file: str
    title: str
    fingerprint: str
    steps: dict[str, Any]
    inputs: dict[str, str]
    plots: dict[str, str] = field(default_factory=dict)
    cached: bool = False

    def value(self, name: str) -> float | None:
        value = self.steps.get(name)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return None
        return float(value)

    def numeric_names(self) -> list[str]:
        return sorted(k for k in self.steps if self.value(k) is not None)


class ArtifactStore:
    """Loads each artifact once per run; analyses go through the on-disk cache."""

    def __init__(self, root: Path, cache_dir: Path, *, plots: bool = True) -> None:
        self.root = root
        self.cache_dir = cache_dir
        self.plots = plots
        self.analyses: dict[str, AnalysisRecord] = {}
        self.campaigns: dict[str, CampaignRecord] = {}
        self.evidence: dict[str, Evidence] = {}
        self.failed: dict[str, SourceError] = {}
        self.ran = 0
        self.reused = 0
        self.campaigns_ran = 0
        self.campaigns_reused = 0
        self._resolved: dict[str, Path | ArtifactError] = {}
        self._fingerprints: dict[Path, str] = {}
        self._relative: dict[Path, str] = {}
        self._root = root.resolve()

    def resolve(self, name: str) -> Path:
        """``resolve_artifact`` once per distinct name in a run."""
        found = self._resolved.get(name)
        if found is None:
            try:
                found = resolve_artifact(self.root, name)
            except ArtifactError as exc:
                found = exc
            self._resolved[name] = found
        if isinstance(found, ArtifactError):
            raise found
        return found

    def fingerprint(self, path: Path) -> str:
        """sha256 of a file, computed once per run."""
        digest = self._fingerprints.get(path)
        if digest is None:
            digest = self._fingerprints[path] = input_fingerprint(path)
        return digest

    def relative(self, path: Path) -> str:
        """The project-relative name of a resolved artifact path."""
        name = self._relative.get(path)
        if name is None:
            name = self._relative[path] = path.relative_to(self._root).as_posix()
        return name

    def _once(self, table: dict[str, T], key: str, compute: Callable[[], T],
              failure: str | None = None) -> T:
        """``table[key]``, computed on first use; a failure is remembered and re-raised."""
        failure = failure or key
        if failure in self.failed:
            raise self.failed[failure]
        if key not in table:
            try:
                table[key] = compute()
            except SourceError as exc:
                self.failed[failure] = exc
                raise
        return table[key]

    def analysis(self, path: Path) -> AnalysisRecord:
        key = self.relative(path)
        return self._once(self.analyses, key,
                          lambda: self._cached(path, key) or self._run(path, key))

    def evidence_file(self, path: Path) -> Evidence:
        key = self.relative(path)
        return self._once(self.evidence, key, lambda: read_evidence(path, key))

    def campaign(self, path: Path, inputs: dict[str, str]) -> CampaignRecord:
        """The campaign of an analysis file (its ``dispersions:``), run once and cached by
        the same fingerprint as the analysis (``inputs``: the analysis's input files)."""
        key = self.relative(path)
        return self._once(self.campaigns, key, lambda: self._campaign(path, key, inputs),
                          failure=f"campaign:{key}")

    def _campaign(self, path: Path, key: str, inputs: dict[str, str]) -> CampaignRecord:
        cache = self._cache_path(path, "campaign", inputs)
        try:
            record = CampaignRecord.from_json(json.loads(cache.read_text(encoding="utf-8")))
        except (OSError, ValueError, KeyError, TypeError):
            record = self._run_campaign(path, key)
            write_atomic(cache, json.dumps(record.to_json(), sort_keys=True) + "\n")
            self.campaigns_ran += 1
            return record
        self.campaigns_reused += 1
        return record

    def _run_campaign(self, path: Path, key: str) -> CampaignRecord:
        from reqtool.analyze.campaign import CampaignError, campaign_plan, run_campaign

        plan = campaign_plan(path, display=key)
        try:
            result = run_campaign(plan)
        except CampaignError as exc:
            raise SourceError(key, f"the campaign cannot run: {exc}") from None
        if result.interrupted:
            raise KeyboardInterrupt
        return CampaignRecord(key, result.done, plan.seed, flatten(result.summary()),
                              distributions(result))

    def _cache_path(self, path: Path, kind: str = "analysis",
                    inputs: dict[str, str] | None = None) -> Path:
        """The cache file of ``path``: named by reqtool's version, the file's bytes and,
        for a campaign, the fingerprints of every input the analysis read."""
        import hashlib

        digest = hashlib.sha256(f"{__version__}\0{self.relative(path)}\0".encode())
        digest.update(input_fingerprint(path).encode())
        for name, fingerprint in sorted((inputs or {}).items()):
            digest.update(f"\0{name}\0{fingerprint}".encode())
        return self.cache_dir / f"{kind}-{digest.hexdigest()[:32]}.json"

    def _cached(self, path: Path, key: str) -> AnalysisRecord | None:
        cache = self._cache_path(path)
        try:
            data = json.loads(cache.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        try:
            inputs = dict(data["inputs"])
            for name, digest in inputs.items():
                dependency = self.root / name
                if not dependency.is_file() or input_fingerprint(dependency) != digest:
                    return None
            record = AnalysisRecord(key, str(data["title"]), str(data["fingerprint"]),
                                    dict(data["steps"]), inputs, dict(data.get("plots", {})),
                                    cached=True)
        except (KeyError, TypeError, ValueError):
            return None
        if self.plots and not record.plots:
            return None
        self.reused += 1
        return record

    def _run(self, path: Path, key: str) -> AnalysisRecord:
        from reqtool.analyze import load_analysis, run_analysis
        from reqtool.analyze.campaign_output import finite_json

        analysis = load_analysis(path, key)
        inputs = {key: input_fingerprint(path)}
        profiles = [analysis.spec.wind.profile]
        dispersions = analysis.spec.dispersions
        if dispersions is not None and dispersions.wind is not None:
            profiles += dispersions.wind.profiles or []  # the campaign's alternative winds
        for profile in profiles:
            if profile.csv is None:
                continue
            data_file = (path.parent / profile.csv.file).resolve()
            if not data_file.is_file():
                continue  # the campaign reports it when it runs
            try:
                inputs[self.relative(data_file)] = file_fingerprint(data_file)
            except ValueError:
                inputs[data_file.as_posix()] = file_fingerprint(data_file)
        result = run_analysis(path, key)
        plots: dict[str, str] = {}
        if self.plots:
            from reqtool.analyze.plots import render_plots

            plots = {name: svg.decode("utf-8") for name, svg in render_plots(result).items()}
        record = AnalysisRecord(key, result.title, result.fingerprint,
                                finite_json(result.result_values()), inputs, plots)
        payload = {"reqtool": __version__, "file": key, "title": record.title,
                   "fingerprint": record.fingerprint, "inputs": inputs,
                   "steps": record.steps, "plots": plots}
        write_atomic(self._cache_path(path), json.dumps(payload, sort_keys=True) + "\n")
        self.ran += 1
        return record
