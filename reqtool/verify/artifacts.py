"""Verification artifacts: analysis files (run once, cached by input fingerprint: see
``analysis_cache``) and evidence files (read once per run), resolved strictly inside the
project folder."""

from __future__ import annotations

import subprocess
import sys
import time
from collections.abc import Callable
from contextlib import AbstractContextManager, nullcontext
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

from reqtool.analyze.stability_spec import StabilitySpec
from reqtool.load.diagnostics import SourceError
from reqtool.verify.analysis_cache import AnalysisCache, AnalysisRecord
from reqtool.verify.baseline import input_fingerprint
from reqtool.verify.campaign_results import CampaignRecord, campaign_record
from reqtool.verify.evidence import Evidence, read_evidence
from reqtool.verify.junit_evidence import JUnitReport, read_junit

__all__ = ["AnalysisRecord", "ArtifactError", "ArtifactStore", "Progress", "resolve_artifact"]

T = TypeVar("T")
# The second process of ``_compile_campaign_alongside``: the campaign's kernels compiled
# into numba's cache for the file (``campaign.runner.compile_kernels``). It runs with -P and
# imports reqtool from where this process did (``sys.argv[2]``): numba keys its cache by the
# source file's path, so a reqtool found elsewhere (``python -c`` puts the working folder
# first: a checkout of reqtool beside an installed one) would compile for nobody.
_COMPILE_CAMPAIGN = ("import sys\n"
                     "sys.path.insert(0, sys.argv[2])\n"
                     "from reqtool.physics.numba_blas_probe import skip_numba_blas_probe\n"
                     "skip_numba_blas_probe()\n"
                     "from reqtool.campaign.runner import compile_kernels\n"
                     "compile_kernels(sys.argv[1], beside_analysis=True)\n")

# The folder this process imported reqtool from.
_REQTOOL_PARENT = Path(__file__).resolve().parents[2]

# At most this long the campaign waits for the compile process (it takes 20-40 s).
COMPANION_WAIT_S = 300

ANALYSIS_SUFFIXES = (".yaml", ".yml")
EVIDENCE_SUFFIXES = (".csv",)


MARGINS_KEY = "#margins"  # the campaign computed step 7's margins per run


@dataclass(frozen=True, slots=True)
class Progress:
    """Where verification says what it computes, as it goes (``reqtool verify --progress``):
    ``note`` gets short lines ("analyzing analyses/vls1.yaml ...", "... (cached)"), ``runs``
    a campaign's runs done and total after each chunk (None: no run counter), ``task`` a live
    line for each analysis computed."""

    note: Callable[[str], None]
    runs: Callable[[int, int], None] | None = None
    # a live display while an analysis runs: task(label) gives a context whose value names
    # the stages as they start (None: lines only)
    task: Callable[[str], AbstractContextManager[Callable[[str], None] | None]] | None = None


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


class ArtifactStore:
    """Loads each artifact once per run; analyses go through the on-disk cache."""

    def __init__(self, root: Path, cache_dir: Path, *, plots: bool = True,
                 progress: Progress | None = None) -> None:
        self.root = root
        self.progress = progress
        self.cache_dir = cache_dir
        self.plots = plots
        self.analyses: dict[str, AnalysisRecord] = {}
        self.campaigns: dict[str, CampaignRecord] = {}
        self.evidence: dict[str, Evidence] = {}
        self.junit: dict[str, JUnitReport] = {}
        self.stability_sections: dict[str, StabilitySpec | None] = {}
        self.failed: dict[str, SourceError] = {}
        self.ran = 0
        self.reused = 0
        self.campaigns_ran = 0
        self.campaigns_reused = 0
        self._resolved: dict[str, Path | ArtifactError] = {}
        self._fingerprints: dict[Path, str] = {}
        self._relative: dict[Path, str] = {}
        self._root = root.resolve()
        self.cache = AnalysisCache(root, cache_dir)
        self._companion: subprocess.Popen[bytes] | None = None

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

    def resolve_glob(self, pattern: str) -> list[Path]:
        """The files a glob names inside the project (``results/*.xml``), sorted; one file
        when ``pattern`` has no wildcard. None matching is an ``unknown-artifact``."""
        if not any(ch in pattern for ch in "*?["):
            return [self.resolve(pattern)]
        candidate = Path(pattern)
        if candidate.is_absolute() or ".." in candidate.parts:
            raise ArtifactError("link-outside-project", f"artifact '{pattern}' leaves the "
                                "project folder; give a glob relative to the project root")
        found = sorted({self.resolve(match.relative_to(self.root).as_posix())
                        for match in self.root.glob(pattern) if match.is_file()},
                       key=self.relative)
        if not found:
            raise ArtifactError("unknown-artifact", f"artifact '{pattern}' matches no file "
                                f"(looked in {self.root})")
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
        return self._once(self.analyses, key, lambda: self._analysis(path, key))

    def stability_section(self, path: Path) -> StabilitySpec | None:
        """The analysis file's ``stability:`` section (None: none), read once per run."""
        key = self.relative(path)

        def read() -> StabilitySpec | None:
            from reqtool.analyze.spec import load_spec

            return load_spec(path, display=key)[0].stability

        return self._once(self.stability_sections, key, read)

    def evidence_file(self, path: Path) -> Evidence:
        key = self.relative(path)
        return self._once(self.evidence, key, lambda: read_evidence(path, key))

    def junit_file(self, path: Path) -> JUnitReport:
        key = self.relative(path)
        return self._once(self.junit, key, lambda: read_junit(path, key))

    def campaign(self, path: Path, record: AnalysisRecord, margins: bool = False
                 ) -> CampaignRecord:
        """The campaign of an analysis file (its ``dispersions:``), run once and cached by the
        fingerprints of what it reads (``record``: the file's six-step results); ``margins``:
        with step 7's margins per run (a link names one of them)."""
        key = self.relative(path)
        return self._once(self.campaigns, key + (MARGINS_KEY if margins else ""),
                          lambda: self._campaign(path, key, record, margins),
                          failure=f"campaign:{key}")

    def _analysis(self, path: Path, key: str) -> AnalysisRecord:
        record = self.cache.load_analysis(path, key, plots=self.plots)
        if record is not None:
            self.reused += 1
            self._note(f"analysis {key} (cached)")
            return record
        begin = time.perf_counter()
        self._note(f"analyzing {key} (six steps{', plots' if self.plots else ''}) ...")
        from reqtool.analyze import load_analysis, run_analysis
        from reqtool.analyze.spec import load_spec
        from reqtool.finite_json import finite_json

        # the campaign's compile starts first: building the flight model compiles too
        read = load_spec(path, display=key)
        if read[0].dispersions is not None:
            self._compile_campaign_alongside(path)
        analysis = load_analysis(path, key, read=read)
        inputs = self.cache.six_step_inputs(path, key, analysis)
        self.cache.reasons[f"analysis {key}"] = self.cache.why_rerun(
            key, "analysis", inputs, plots=self.plots)
        plots: dict[str, str] = {}
        task = self.progress.task if self.progress is not None else None
        with (task(f"analyzing {key}") if task is not None else nullcontext()) as stage:
            result = run_analysis(path, key, stage=stage)
            if self.plots:
                from reqtool.analyze.plots import render_plots

                if stage is not None:
                    stage("plots")
                plots = {name: svg.decode("utf-8") for name, svg in render_plots(result).items()}
        record = AnalysisRecord(key, result.title, result.fingerprint,
                                finite_json(result.result_values()), inputs, plots)
        self.cache.store_analysis(path, record)
        self.ran += 1
        self._note(f"  {key}: analyzed in {time.perf_counter() - begin:.1f} s")
        return record

    def _compile_campaign_alongside(self, path: Path) -> None:
        """After an install or an upgrade numba compiles the analysis's kernels and then the
        campaign's; the campaign's are compiled here in a second process while this one
        analyzes (on the other core; ``compile_kernels`` takes the stability screen first,
        so that the flight kernel this process compiles first is in numba's cache when the
        flights' turn comes), and the campaign waits for it. Nothing starts when they are in
        numba's cache already."""
        from reqtool.campaign import kernel
        from reqtool.physics.jit_cache import kernels_cached

        if self._companion is not None or kernels_cached(kernel):
            return
        self._note("  compiling the campaign's kernels alongside, in a second process")
        self._companion = subprocess.Popen(
            [sys.executable, "-P", "-c", _COMPILE_CAMPAIGN, str(path), str(_REQTOOL_PARENT)],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def _wait_for_companion(self) -> None:
        """Until the compile process ends (its failure is ours to meet: this process
        compiles what is missing, as ever); one that is still at work after
        ``COMPANION_WAIT_S`` is stopped, and this process compiles."""
        if self._companion is None:
            return
        try:
            self._companion.wait(timeout=COMPANION_WAIT_S)
        except subprocess.TimeoutExpired:
            self._companion.kill()
            self._companion.wait()
            self._note(f"  the second compile process did not finish in {COMPANION_WAIT_S} s"
                       " and was stopped; compiling here")

    def _note(self, message: str) -> None:
        if self.progress is not None:
            self.progress.note(message)

    def _campaign(self, path: Path, key: str, analysis: AnalysisRecord, margins: bool = False
                  ) -> CampaignRecord:
        inputs = self.cache.campaign_inputs(path, key, analysis.inputs)
        if margins:  # a campaign with margins is another record than one without
            inputs[key + MARGINS_KEY] = "step 7 margins per run"
        cache = self.cache.campaign_path(key, inputs)
        data = self.cache.read(cache)
        try:
            if data is None:
                raise ValueError("no cached campaign")
            record = CampaignRecord.from_json(data, inputs)
        except (ValueError, KeyError, TypeError):
            self.cache.reasons[f"campaign {key}"] = self.cache.why_rerun(key, "campaign", inputs)
            record = self._run_campaign(path, key, inputs, margins)
            self.cache.store_campaign(key, inputs, record)
            self.campaigns_ran += 1
            return record
        self.campaigns_reused += 1
        self._note(f"campaign of {key} (cached)")
        return record

    def _run_campaign(self, path: Path, key: str, inputs: dict[str, str],
                      margins: bool = False) -> CampaignRecord:
        from reqtool.campaign.runner import CampaignError, campaign_plan, run_campaign

        plan = campaign_plan(path, display=key, margins=margins)
        self._wait_for_companion()
        self._note(f"campaign of {key}: {plan.default_runs} runs ...")
        runs = self.progress.runs if self.progress is not None else None
        try:  # the counter starts with the campaign (run_campaign reports 0 done first)
            result = run_campaign(plan, progress=runs)
        except CampaignError as exc:
            raise SourceError(key, f"the campaign cannot run: {exc}") from None
        if result.interrupted:
            raise KeyboardInterrupt
        self._note(f"  {key}: {result.stats.runs} runs in {result.elapsed_s:.1f} s")
        return campaign_record(key, plan.seed, result, inputs)
