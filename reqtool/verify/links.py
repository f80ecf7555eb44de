"""One verification link, evaluated: pass, fail, pending (a human method) or error."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from reqtool.analyze.six_steps import FLOWN_RESULTS, NO_VALUE_KEY
from reqtool.analyze.stability_robust import RESULT_NAMES as ROBUST_NAMES
from reqtool.analyze.stability_robust import UNSTABLE_KEY as ROBUST_UNSTABLE_KEY
from reqtool.analyze.stability_search import MARGIN_NAMES, UNSTABLE_KEY
from reqtool.load.diagnostics import Position, SourceError
from reqtool.load.documents import Entry
from reqtool.load.model import (
    ActuatorEnergy,
    ActuatorForce,
    ActuatorPower,
    ActuatorSpeed,
    ActuatorStroke,
    AnyRequirement,
    Bandwidth,
    Controllability,
    FrequencyResponse,
    Overshoot,
    SlewRate,
    StabilityMargin,
    SteadyStateError,
    VectorAngle,
    VerificationLink,
)
from reqtool.load.quantities import RATIO, format_number
from reqtool.verify.artifacts import (
    ANALYSIS_SUFFIXES,
    EVIDENCE_SUFFIXES,
    ArtifactError,
    ArtifactStore,
)
from reqtool.verify.campaign_results import PREFIX as CAMPAIGN_PREFIX
from reqtool.verify.campaign_results import names_margin, runs_needed
from reqtool.verify.coverage import HUMAN_METHODS
from reqtool.verify.criteria import Criterion, CriterionError, evaluate
from reqtool.verify.evidence import Evidence
from reqtool.verify.junit_links import evaluate_junit, is_junit
from reqtool.verify.mask import evaluate_mask

# the loads of the six steps' flights (analysis file's nozzle_load:): flown values too
FLOWN_LOAD_PREFIXES = ("loads.", "wind_loads.", "loads_with_margins.")
MARGIN_RESULTS = frozenset(f"stability.{name}" for name in MARGIN_NAMES)
ROBUST_RESULTS = frozenset(f"stability.robust.{name}" for name in ROBUST_NAMES)

__all__ = ["HUMAN_METHODS", "LinkOutcome", "default_criterion", "evaluate_link"]


@dataclass(slots=True)
class LinkOutcome:
    """What one ``verified_by`` entry gave."""

    method: str
    artifact: str | None
    result: str | None
    criterion: str | None
    status: str  # "pass", "fail", "pending", "error", "skipped" (a JUnit case) or "accepted"
    detail: str
    position: Position
    inputs: dict[str, str] = field(default_factory=dict)
    error_code: str | None = None
    synthetic: bool = False  # the evidence it compared is marked synthetic
    cause: str | None = None  # the check rule whose finding is this error's root cause
    shown_result: str | None = None  # the result compared, with its unit: "x_deg = 3.1°"


def default_criterion(requirement: AnyRequirement, method: str,
                      result: str | None = None) -> str | None:
    """The criterion used when a link states none, by requirement kind and method.

    An analysis gives what the design *needs*: the requirement must cover it (a slew rate
    ``min >= result``). A test gives what the actuator *has*: it must meet the requirement
    (a measured slew rate ``min <= result``; a measured overshoot ``max >= result``). A
    stability margin is a minimum the loop must *have*: ``gain_margin <= result`` for a gain
    margin result (``stability.min_gain_margin_db``), ``phase_margin <= result`` for a phase
    margin (``stability.min_phase_margin_deg``).
    """
    test = method == "test"
    if isinstance(requirement, StabilityMargin) and result is not None:
        if "phase_margin" in result:
            return "phase_margin <= result"
        if "gain_margin" in result:
            return "gain_margin <= result"
    if isinstance(requirement, (SlewRate, Bandwidth)):
        return "min <= result" if test else "min >= result"
    if isinstance(requirement, VectorAngle):
        return "max <= result" if test else "max >= result"
    if isinstance(requirement, (Overshoot, SteadyStateError)):
        return "max >= result"
    if isinstance(requirement, Controllability) and not test:
        return "wind_factor <= result"
    if not test and result is not None:  # the loads of a flight: the capability covers them
        return _load_criterion(requirement, result)
    return None


def _load_criterion(requirement: AnyRequirement, result: str) -> str | None:
    if isinstance(requirement, ActuatorForce):
        return "continuous >= result" if "rms_force" in result else "stall >= result"
    if isinstance(requirement, ActuatorPower):
        return "peak >= result"
    if isinstance(requirement, ActuatorSpeed):
        return "no_load >= result"
    if isinstance(requirement, (ActuatorStroke, ActuatorEnergy)):
        return "max >= result"
    return None


def evaluate_link(entry: Entry, index: int, link: VerificationLink, store: ArtifactStore
                  ) -> LinkOutcome:
    req = entry.requirement
    position = entry.field_position("verified_by", index)
    outcome = LinkOutcome(link.method, link.artifact, link.result, link.criterion, "pending",
                          "", position)
    try:
        _evaluate(req, link, store, outcome, entry)
    except (ArtifactError, CriterionError) as exc:
        where = "artifact" if isinstance(exc, ArtifactError) else \
            ("criterion" if link.criterion else "result")
        outcome.position = entry.field_position("verified_by", index, where)
        outcome.status, outcome.detail, outcome.error_code = "error", str(exc), exc.code
        outcome.cause = getattr(exc, "cause", None)
    except SourceError as exc:
        outcome.position = entry.field_position("verified_by", index, "artifact")
        outcome.status, outcome.detail, outcome.error_code = "error", str(exc), "invalid-artifact"
    return outcome


def _evaluate(req: AnyRequirement, link: VerificationLink, store: ArtifactStore,
              outcome: LinkOutcome, entry: Entry) -> None:
    if link.artifact is None:
        if link.method in HUMAN_METHODS:
            outcome.detail = (f"{link.method}: to be accepted by a person (reqtool verify "
                              f"--accept {req.id})")
            return
        raise ArtifactError("unknown-artifact", f"a {link.method} link needs an 'artifact'")
    if link.method == "test" and is_junit(link.artifact):
        evaluate_junit(req, link, store, outcome,
                       default_criterion(req, link.method, link.result))
        return
    if link.case is not None:
        raise CriterionError("invalid-criterion", f"'case:' names a JUnit test case, but "
                             f"'{link.artifact}' is no JUnit XML report (.xml) of a test link")
    path = store.resolve(link.artifact)
    if link.method in HUMAN_METHODS:
        outcome.inputs[store.relative(path)] = store.fingerprint(path)
        outcome.detail = f"{link.method} of {link.artifact}: to be accepted by a person"
        return
    _check_loop(req, link, path.suffix)
    if isinstance(req, FrequencyResponse) and path.suffix in (*ANALYSIS_SUFFIXES,
                                                              *EVIDENCE_SUFFIXES):
        outcome.status, outcome.detail, inputs, outcome.synthetic = evaluate_mask(
            req, link, store, path)
        outcome.result = "frequency_response"
        outcome.inputs.update(inputs)
        return
    if path.suffix in ANALYSIS_SUFFIXES:
        record = store.analysis(path)
        outcome.inputs.update(record.inputs)
        if link.result is None:
            names = ", ".join(record.numeric_names())
            raise CriterionError("unknown-result", f"link to analysis '{link.artifact}' names no "
                                 f"result; give 'result:', one of: {names}")
        if link.result.startswith(CAMPAIGN_PREFIX):
            campaign = store.campaign(path, record, margins=names_margin(link.result))
            outcome.inputs.update(campaign.inputs)
            value = campaign.value(link.result)
            needed = runs_needed(link.result)
            if value is None and link.result in campaign.values and needed is not None \
                    and campaign.runs < needed:
                estimate = link.result.replace("_ci_high.", ".").replace("_ci_low.", ".")
                raise CriterionError(
                    "unknown-result", f"'{link.result}' needs at least {needed} runs for its "
                    f"95 % bound; the campaign of '{link.artifact}' has {campaign.runs}: raise "
                    f"'runs:' under dispersions: to {needed} or more, or link the estimate "
                    f"'{estimate}' instead")
            if value is None:
                last = link.result.split(".")[-1]
                shown = [n for n in campaign.names() if n.endswith(last)] or \
                    [n for n in campaign.names() if last in n]
                raise CriterionError(
                    "unknown-result", f"the campaign of '{link.artifact}' gives no "
                    f"'{link.result}' ({campaign.runs} runs; a confidence bound may need more "
                    f"runs); it gives e.g.: {', '.join((shown or campaign.names())[:6])}")
            _compare(req, link, outcome, link.result, value,
                     f"campaign of {link.artifact}, {campaign.runs} runs, seed {campaign.seed}")
            _criteria_note(req, link, store, path, outcome)
            return
        no_value = record.steps.get(NO_VALUE_KEY)
        flown = link.result in FLOWN_RESULTS or link.result.startswith(FLOWN_LOAD_PREFIXES)
        if flown and isinstance(no_value, str):
            # no value from a diverging flight (issue 17): the link fails, with why
            outcome.result = link.result
            outcome.criterion = link.criterion or default_criterion(req, link.method,
                                                                    link.result)
            outcome.status = "fail"
            outcome.detail = f"{link.result}: analysis {link.artifact}: no value: {no_value}"
            return
        unstable = record.steps.get(UNSTABLE_KEY)
        if link.result in ROBUST_RESULTS and not isinstance(unstable, str):
            # a placement within the mode uncertainty destabilises the loop: no robust margin
            unstable = record.steps.get(ROBUST_UNSTABLE_KEY)
        if (link.result in MARGIN_RESULTS | ROBUST_RESULTS) and isinstance(unstable, str):
            # the minimum over the stable times is no margin of a loop that is unstable
            outcome.result = link.result
            outcome.criterion = link.criterion or default_criterion(req, link.method,
                                                                    link.result)
            outcome.status = "fail"
            outcome.detail = f"{link.result}: analysis {link.artifact}: {unstable}"
            return
        value = record.value(link.result)
        if value is None:
            raise CriterionError("unknown-result", f"analysis '{link.artifact}' has no numeric "
                                 f"result '{link.result}'; use one of: "
                                 f"{', '.join(record.numeric_names())}")
        _compare(req, link, outcome, link.result, value, f"analysis {link.artifact}")
        _criteria_note(req, link, store, path, outcome)
    elif path.suffix in EVIDENCE_SUFFIXES:
        evidence = store.evidence_file(path)
        outcome.inputs[evidence.file] = store.fingerprint(path)
        if isinstance(req, StabilityMargin) and evidence.kind != "open_loop_response":
            raise ArtifactError("invalid-artifact", f"'{link.artifact}' is a "
                                f"{evidence.kind.replace('_', ' ')} test, which gives no "
                                "loop margins: link an open-loop frequency response of the "
                                "loop (columns 'frequency [Hz], loop_gain [dB], loop_phase "
                                "[deg]')")
        outcome.synthetic = evidence.synthetic
        name, value, how = _measured(req, link, evidence)
        _compare(req, link, outcome, name, value, f"test {link.artifact}: {how}")
    else:
        raise ArtifactError("unknown-artifact", f"artifact '{link.artifact}' is neither an "
                            "analysis file (.yaml) nor test evidence (.csv, or JUnit XML "
                            ".xml for a test)")


def _criteria_note(req: AnyRequirement, link: VerificationLink, store: ArtifactStore,
                   path: Path, outcome: LinkOutcome) -> None:
    """A margin requirement verified by an analysis whose own ``stability.criteria`` ask for
    another margin (they judge step 7's "criteria met" and size the actuator bandwidth it
    derives): said beside the verdict, so that two thresholds for one loop are not read as
    one, nor the derived bandwidth as sized for this requirement."""
    if not isinstance(req, StabilityMargin) or link.result is None:
        return
    from reqtool.analyze.stability_spec import StabilityCriteria

    if "disk" in link.result:  # the disk margins are reported, never judged by criteria
        return
    section = store.stability_section(path)
    criteria = section.criteria if section is not None else StabilityCriteria()
    if "phase_margin" in link.result and req.phase_margin is not None:
        what, own, theirs, unit = ("phase", req.phase_margin.value,
                                   criteria.phase_margin.value, "°")
    elif "gain_margin" in link.result and "bending" not in link.result \
            and req.gain_margin is not None:
        what, own, theirs, unit = "gain", req.gain_margin.value, criteria.gain_margin.value, " dB"
    else:
        return
    if math.isclose(own, theirs, rel_tol=1e-9, abs_tol=1e-12):
        return
    which = ("its stability.criteria" if section is not None and "criteria" in
             section.model_fields_set else "the default criteria: the file states none")
    uses = "the verdicts 'criteria met'" + (
        " and the bandwidth search" if section is not None
        and section.bandwidth_search is not None else "")
    outcome.detail += (f"; note: {link.artifact} judges step 7 by {what} margin ≥ "
                       f"{theirs:g}{unit} ({which}: {uses}), not this requirement's "
                       f"{own:g}{unit}")


def _check_loop(req: AnyRequirement, link: VerificationLink, suffix: str) -> None:
    """A stability margin is verified against its own loop: the flight-control loop's by the
    analysis (step 7 breaks the vehicle's pitch loop at the nozzle command), the actuator's
    servo loop's by test evidence of that loop."""
    if not isinstance(req, StabilityMargin):
        return
    if req.loop == "actuator" and suffix in ANALYSIS_SUFFIXES:
        raise ArtifactError(
            "invalid-artifact", f"{req.id} is a margin of the actuator's servo loop (loop: "
            f"actuator), and analysis '{link.artifact}' gives the margins of the flight-"
            "control loop (the vehicle's pitch loop broken at the nozzle command): verify it "
            "with test evidence of the servo loop, an open-loop frequency response "
            "('frequency [Hz], loop_gain [dB], loop_phase [deg]'), or set 'loop: "
            "flight_control' if the flight-control loop is meant")


def _compare(req: AnyRequirement, link: VerificationLink, outcome: LinkOutcome, name: str,
             value: float, source: str) -> None:
    text = link.criterion or default_criterion(req, link.method, name)
    if text is None:
        raise CriterionError("invalid-criterion", f"no default criterion for a {req.kind} "
                             "requirement; state one, e.g. 'min >= result'")
    outcome.criterion = text
    outcome.result = name
    comparison = evaluate(Criterion.parse(text), req, name, value)
    outcome.shown_result = comparison.right
    outcome.status = "pass" if comparison.passed else "fail"
    outcome.detail = comparison.describe(source)


def _measured(req: AnyRequirement, link: VerificationLink, evidence: Evidence
              ) -> tuple[str, float, str]:
    """The measured value that a test link compares, by requirement kind and evidence kind."""
    if link.result is not None and link.result in evidence.values:
        measured = evidence.values[link.result]
        return measured.name, measured.value, measured.how
    offered = (["measured_bandwidth_hz"] if evidence.kind == "frequency_response"
               else list(evidence.values))
    if link.result is not None and link.result not in offered:
        raise CriterionError("unknown-result", f"test evidence '{evidence.file}' gives no "
                             f"'{link.result}'; it gives: {', '.join(offered)}")
    if evidence.kind == "frequency_response":
        if not isinstance(req, Bandwidth):
            raise CriterionError("unknown-result", f"a frequency-response test verifies "
                                 f"bandwidth requirements, not {req.kind}")
        amplitude = req.amplitude.value if req.amplitude else None
        if amplitude is None:
            raise CriterionError("unknown-result", "the bandwidth has no amplitude: a "
                                 "frequency-response test cannot be matched to it",
                                 cause="bandwidth-without-amplitude")
        tested = evidence.bandwidth_for(amplitude)
        if tested is None:
            largest = max((b.amplitude_deg for b in evidence.bandwidths), default=0.0)
            raise CriterionError("unknown-result", f"no test at an amplitude of ±"
                                 f"{format_number(amplitude, 4)}° or more in {evidence.file} "
                                 f"(largest tested: ±{format_number(largest, 4)}°)")
        use_phase = req.criterion == "phase_90deg" or (
            req.criterion == "both" and tested.phase_90_hz is not None
            and tested.phase_90_hz < tested.gain_3db_hz)
        hz = tested.phase_90_hz if use_phase and tested.phase_90_hz is not None \
            else tested.gain_3db_hz
        reached = tested.phase_90_reached if use_phase else tested.gain_3db_reached
        level = "−90° phase" if use_phase else "−3 dB"
        how = (f"{level} at ±{format_number(tested.amplitude_deg, 4)}°"
               + ("" if reached else ", not reached up to the highest tested frequency"))
        return "measured_bandwidth_hz", hz, how
    if evidence.kind == "open_loop_response":
        if not isinstance(req, StabilityMargin):
            raise CriterionError("unknown-result", f"an open-loop response test verifies "
                                 f"stability margins, not {req.kind}")
        raise CriterionError("unknown-result", f"test evidence '{evidence.file}' gives "
                             f"{', '.join(evidence.values) or 'no margin (no crossing)'}: "
                             "name the one this link verifies with 'result:'")
    names = {SlewRate: "measured_slew_rate_deg_s", Overshoot: "measured_overshoot_percent"}
    name = names.get(type(req))
    if isinstance(req, SteadyStateError):
        name = ("measured_steady_state_error_percent" if req.max.kind is RATIO
                else "measured_steady_state_error_deg")
    if name is None or name not in evidence.values:
        raise CriterionError("unknown-result", f"a step test gives "
                             f"{', '.join(evidence.values)}; none verifies a {req.kind} "
                             "requirement by default: name one with 'result:'")
    measured = evidence.values[name]
    return name, measured.value, measured.how
