"""Fingerprints and the record of accepted verifications (suspect links).

Every verdict records the fingerprint of its requirement and of every input it depended on
(analysis files and the data they read, evidence files). ``reqtool verify --accept`` writes
them to ``verified.json`` at the project root, a file meant to be committed with the
project. When any of them later differs, the verdict turns *suspect* until it is accepted
again — Doorstop's suspect links, extended to analysis inputs and data files.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from reqtool.load.diagnostics import SourceError

BASELINE_NAME = "verified.json"
FORMAT_VERSION = 1
DISPERSIONS = "#dispersions"  # the input name of an analysis file's dispersions: section


def input_label(name: str) -> str:
    """An input's name as printed: ``the dispersions: section of analyses/vls1.yaml``."""
    if name.endswith(DISPERSIONS):
        return f"the dispersions: section of {name[:-len(DISPERSIONS)]}"
    return name


def file_fingerprint(path: Path) -> str:
    """sha256 of a file's bytes."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def input_fingerprint(path: Path) -> str:
    """The fingerprint of a verification input: for YAML (an analysis file), of its data,
    so that comments, key order and quoting do not count; for anything else, of its bytes."""
    if path.suffix not in (".yaml", ".yml"):
        return file_fingerprint(path)
    from reqtool.load.yaml_reader import read_yaml

    data = read_yaml(path, display=path.name).data
    text = json.dumps(data, sort_keys=True, ensure_ascii=False, default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def requirement_fingerprint(model: Any) -> str:
    """sha256 of the requirement's validated content (formatting and comments excluded)."""
    text = json.dumps(model.model_dump(mode="json"), sort_keys=True, ensure_ascii=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


@dataclass(slots=True)
class Accepted:
    """What was accepted for one requirement."""

    fingerprint: str
    inputs: dict[str, str]
    verdict: str


@dataclass(slots=True)
class Baseline:
    """The accepted verifications of a project, by requirement id."""

    path: Path
    entries: dict[str, Accepted] = field(default_factory=dict)

    @classmethod
    def read(cls, path: Path, shown: str) -> Baseline:
        if not path.exists():
            return cls(path)
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
            entries = {
                key: Accepted(str(value["fingerprint"]), dict(value.get("inputs", {})),
                              str(value.get("verdict", "verified")))
                for key, value in data["requirements"].items()
            }
        except (OSError, ValueError, KeyError, TypeError, AttributeError) as exc:
            raise SourceError(shown, f"cannot read the verification record: {exc}; restore "
                              "it from version control or delete it and accept again") from None
        return cls(path, entries)

    def to_json(self) -> str:
        data = {
            "format": FORMAT_VERSION,
            "requirements": {
                key: {"fingerprint": entry.fingerprint,
                      "inputs": dict(sorted(entry.inputs.items())), "verdict": entry.verdict}
                for key, entry in sorted(self.entries.items())
            },
        }
        return json.dumps(data, indent=1, ensure_ascii=False) + "\n"

    def changes(self, requirement: str, fingerprint: str, inputs: dict[str, str]) -> list[str]:
        """Why a verdict is suspect: what differs from the accepted record (empty: nothing)."""
        entry = self.entries.get(requirement)
        if entry is None:
            return []
        reasons = []
        if entry.fingerprint != fingerprint:
            reasons.append("the requirement changed since it was accepted")
        for name, digest in sorted(inputs.items()):
            before = entry.inputs.get(name)
            if before is None:
                reasons.append(f"{input_label(name)} is a new input")
            elif before != digest:
                reasons.append(f"{input_label(name)} changed since it was accepted")
        for name in sorted(set(entry.inputs) - set(inputs)):
            reasons.append(f"{input_label(name)} is no longer an input")
        return reasons
