"""``reqtool campaign``: a Monte Carlo dispersion campaign over an analysis file."""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
from pathlib import Path
from typing import Any

FORMATS = ("text", "json")
EXIT_INTERRUPTED = 130


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "campaign", formatter_class=_DefaultChunkHelp,
        help="Monte Carlo dispersion campaign: percentiles of β, ω_SR, margin",
        description="Disperse the inputs of an analysis file as its 'dispersions:' section "
                    "states, fly the pitch loop for every sample and report the "
                    "distributions (percentiles with 95 % confidence intervals) of max |β|, "
                    "the required slew rate, the critical wind factor and the probability of loss "
                    "of control, with the worst cases. Exit 0: done; 2: bad input or an "
                    "unreachable scheduler; 130: interrupted (partial statistics printed).")
    parser.add_argument("path", metavar="ANALYSIS", help="analysis file with 'dispersions:'")
    parser.add_argument("--runs", type=int, default=None,
                        help="number of runs (default: dispersions.runs of the file)")
    parser.add_argument("--seed", type=int, default=None,
                        help="random seed (default: dispersions.seed of the file)")
    parser.add_argument("--format", choices=FORMATS, default="text",
                        help="output format (default: text)")
    parser.add_argument("--scheduler", metavar="ADDRESS", default=None,
                        help="Dask scheduler, e.g. tcp://host:8786 (default: "
                             "$REQTOOL_SCHEDULER, else this machine's cores)")
    parser.add_argument("--chunk", type=int, default=None,
                        help="runs per chunk / Dask task (default: {DEFAULT_CHUNK})")
    parser.add_argument("--margins", action=argparse.BooleanOptionalAction, default=False,
                        help="step 7's stability margins per run (the file's stability "
                             "criteria), with their percentiles and P(criteria met) "
                             "(default: off; about 2 ms a run)")
    parser.set_defaults(run=run)


class _DefaultChunkHelp(argparse.HelpFormatter):
    """``--help`` states the chunk size the campaign uses, read from its one source
    (``reqtool.campaign.chunks.DEFAULT_CHUNK``) only when the help is shown."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = super()._get_help_string(action)
        if text is not None and "{DEFAULT_CHUNK}" in text:
            from reqtool.campaign.chunks import DEFAULT_CHUNK

            text = text.replace("{DEFAULT_CHUNK}", str(DEFAULT_CHUNK))
        return text


def run(args: argparse.Namespace) -> int:
    from reqtool import api
    from reqtool.campaign.output import json_text, text_report
    from reqtool.campaign.runner import CampaignError
    from reqtool.cli.main import UsageError
    from reqtool.cli.progress import Terminal

    scheduler = args.scheduler or os.environ.get("REQTOOL_SCHEDULER") or None
    terminal = Terminal() if Terminal.wanted() else None
    try:
        result = api.campaign(args.path, runs=args.runs, seed=args.seed, chunk=args.chunk,
                              scheduler=scheduler,
                              progress=terminal.runs if terminal is not None else None,
                              margins=args.margins)
    except CampaignError as exc:
        raise UsageError(str(exc)) from None
    finally:
        if terminal is not None:
            terminal.close()
    text = json_text(result) if args.format == "json" else text_report(result)
    sys.stdout.write(text + "\n")
    if result.interrupted:
        print(f"reqtool: interrupted; the statistics above cover {result.done} of "
              f"{result.requested} runs", file=sys.stderr)
        return EXIT_INTERRUPTED
    if args.runs is None and args.seed is None and args.chunk is None:  # verify's campaign
        from reqtool.verify.analysis_cache import record_campaign

        with contextlib.suppress(OSError):  # a read-only project: the results are printed
            record_campaign(Path(args.path), result.plan.seed, result)
    return 0
