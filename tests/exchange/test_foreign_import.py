"""Importing what other tools write: DOORS-style ReqIF and Excel tables, then the check."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from reqtool.load.yaml_reader import read_yaml
from tests.exchange.sheets import write_sheet

Cli = Callable[..., tuple[int, str, str]]
Write = Callable[[str, str], Path]
DATA = Path(__file__).parent / "data"


def _requirements(path: Path) -> list[dict[str, Any]]:
    data = read_yaml(path).data
    assert isinstance(data, dict)
    return list(data["requirements"])


def test_doors_reqif_maps_attributes_units_enums_and_links(tmp_path: Path, cli: Cli) -> None:
    status, out, err = cli("import", str(DATA / "doors_export.reqif"), "-o", str(tmp_path))
    assert status == 0, err
    path = tmp_path / "booster-tvc-requirements.yaml"
    first, second = _requirements(path)
    assert first["id"] == "BT-1" and first["kind"] == "vector_angle"
    assert first["max"] == "5.5 deg"  # a REAL attribute named 'Maximum [deg]'
    assert first["text"] == "The TVC shall deflect\nup to 5 deg & more."  # XHTML -> text
    assert second["min"] == "15 deg/s" and second["derived_from"] == ["BT-1"]
    # what has no field is kept and reported, never dropped
    assert "Priority: High" in first["tags"] and "relation Satisfies: BT-2" in first["tags"]
    assert "attribute 'Priority' has no reqtool field" in err
    # the checker ran on what was imported
    assert "1 file, 2 requirements" in out and "missing-parameter" in out
    assert list(first)[:3] == ["id", "kind", "max"]


def test_user_map_overrides_names(tmp_path: Path, cli: Cli, write: Write) -> None:
    mapping = write("map.toml", '[columns]\n"Priority" = "status"\n')
    status, _, err = cli("import", str(DATA / "doors_export.reqif"), "-o", str(tmp_path / "o"),
                         "--mapping", str(mapping))
    assert status == 0, err
    first = _requirements(tmp_path / "o" / "booster-tvc-requirements.yaml")[0]
    assert first["status"] == "High" and "Priority: High" not in first["tags"]


@pytest.mark.parametrize(("args", "words"), [
    (["--map", "Priority"], "not NAME=FIELD"),
    (["--map", "Priority=statu"], "did you mean 'status'"),
])
def test_bad_map_is_one_line_exit_2(args: list[str], words: str, tmp_path: Path,
                                    cli: Cli) -> None:
    status, _, err = cli("import", str(DATA / "doors_export.reqif"), "-o", str(tmp_path / "o"),
                         *args)
    assert status == 2 and words in err and err.count("\n") == 1, err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize(("text", "words"), [
    ("[columns]\nPriority = 3\n", "[columns] table"),
    ("[columns\n", "invalid TOML"),
])
def test_bad_mapping_file(text: str, words: str, tmp_path: Path, cli: Cli, write: Write) -> None:
    mapping = write("map.toml", text)
    status, _, err = cli("import", str(DATA / "doors_export.reqif"), "-o", str(tmp_path / "o"),
                         "--mapping", str(mapping))
    assert status == 2 and words in err and "map.toml" in err, err


def _workbook(path: Path, rows: list[list[Any]], sheet: str = "Spec") -> Path:
    return write_sheet(path, rows, sheet)


ROWS: list[list[Any]] = [
    [None],
    ["Req ID", "Title", "Type", "Maximum [deg]", "Minimum (deg/s)", "Value", "Unit",
     "Amplitude", "Owner"],
    ["X-1", "Vector angle", "vector angle", 5, None, None, None, None, "GNC"],
    ["X-2", "Slew rate", "Slew rate", None, 15, None, None, None, None],
    ["X-3", "Bandwidth", "bandwidth", None, None, None, "Hz", "1 deg", "GNC"],
]


def test_xlsx_rows_become_requirements_and_are_checked(tmp_path: Path, cli: Cli) -> None:
    rows = [row[:] for row in ROWS]
    rows[4][5] = 10  # Value 10, Unit Hz: a bandwidth's bare value is its minimum
    source = _workbook(tmp_path / "spec.xlsx", rows)
    status, out, err = cli("import", str(source), "-o", str(tmp_path / "out"),
                           "--map", "Req ID=id", "--title", "Booster")
    assert status == 0, err
    path = tmp_path / "out" / "spec.yaml"
    data = read_yaml(path).data
    assert data["document"] == "Booster"
    one, two, three = data["requirements"]
    assert one == {"id": "X-1", "title": "Vector angle", "kind": "vector_angle",
                   "max": "5 deg", "tags": ["Owner: GNC"]}
    assert two["min"] == "15 deg/s" and two["kind"] == "slew_rate"
    assert three["min"] == "10 Hz" and three["amplitude"] == "1 deg"
    assert "column 'Owner' has no reqtool field" in err
    # 10 Hz at ±1° needs 62.8 °/s from a 15 °/s actuator: the check says so
    assert "bandwidth-exceeds-slew-rate" in out


def test_xlsx_needs_an_id_column(tmp_path: Path, cli: Cli) -> None:
    source = _workbook(tmp_path / "spec.xlsx", [["Name", "Max"], ["a", "5 deg"]])
    status, _, err = cli("import", str(source), "-o", str(tmp_path / "out"))
    assert status == 2 and "no column maps to 'id'" in err and "Spec!row 1" in err
    assert not (tmp_path / "out").exists()


def test_xlsx_unknown_sheet_and_empty_sheet(tmp_path: Path, cli: Cli) -> None:
    source = _workbook(tmp_path / "spec.xlsx", ROWS)
    status, _, err = cli("import", str(source), "-o", str(tmp_path / "o"), "--sheet", "Nope")
    assert status == 2 and "no worksheet 'Nope'" in err and "Spec" in err
    empty = _workbook(tmp_path / "empty.xlsx", [])
    status, _, err = cli("import", str(empty), "-o", str(tmp_path / "o"))
    assert status == 2 and "is empty" in err


def test_xlsx_values_without_units_are_reported_by_the_check(tmp_path: Path, cli: Cli) -> None:
    source = _workbook(tmp_path / "spec.xlsx", [["id", "kind", "max"], ["Y-1", "vector_angle",
                                                                         5]])
    status, out, err = cli("import", str(source), "-o", str(tmp_path / "o"))
    assert status == 0, err
    assert "unit-mismatch" in out and "has no unit" in out


def test_two_columns_giving_one_field_of_a_row_is_an_error_naming_both(
        tmp_path: Path, cli: Cli) -> None:
    rows = [["id", "kind", "Minimum [deg/s]", "Minimum [Hz]"],
            ["B-1", "slew_rate", 15, None],
            ["B-2", "bandwidth", 2, 10]]
    source = _workbook(tmp_path / "spec.xlsx", rows)
    status, _, err = cli("import", str(source), "-o", str(tmp_path / "out"))
    assert status == 2, err
    assert "Spec!C3 and D3" in err
    assert "'Minimum [deg/s]' and 'Minimum [Hz]' both give 'min'" in err
    assert not (tmp_path / "out").exists()
    rows[2][2] = None  # one value per row: each column fills 'min' of its own rows
    source = _workbook(tmp_path / "spec.xlsx", rows)
    status, _, err = cli("import", str(source), "-o", str(tmp_path / "out"))
    assert status in (0, 1), err
    one, two = read_yaml(tmp_path / "out" / "spec.yaml").data["requirements"]
    assert one["min"] == "15 deg/s" and two["min"] == "10 Hz"


def test_a_row_without_an_id_is_reported_as_such(tmp_path: Path, cli: Cli) -> None:
    source = _workbook(tmp_path / "spec.xlsx", [["id", "kind", "max"],
                                                ["Y-1", "vector_angle", "5 deg"],
                                                [None, "vector_angle", "4 deg"]])
    status, out, err = cli("import", str(source), "-o", str(tmp_path / "o"))
    assert status == 0 and "Spec!row 3: the row has no id" in err
    assert "missing field 'id'" in out
