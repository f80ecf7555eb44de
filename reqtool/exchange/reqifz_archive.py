"""Reading ``.reqifz`` archives (zip) without trusting their headers.

Every member is checked before anything is read or written: its name must stay inside the
target folder (no absolute paths, drive letters or ``..``), and the archive must not
inflate beyond fixed limits (a zip bomb). Sizes are counted while inflating, not taken from
the headers, which an attacker writes.
"""

from __future__ import annotations

import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from reqtool.load.diagnostics import SourceError

MAX_MEMBERS = 10_000
MAX_MEMBER_BYTES = 64 * 1024 * 1024
MAX_TOTAL_BYTES = 256 * 1024 * 1024
MAX_RATIO = 200  # inflated / compressed, for members larger than 1 MiB
_CHUNK = 1024 * 1024

REQIF_SUFFIXES = (".reqif", ".xml")


@dataclass(slots=True)
class ArchiveContents:
    """The ReqIF documents of an archive and its other files (attachments)."""

    documents: dict[str, bytes] = field(default_factory=dict)
    attachments: dict[str, bytes] = field(default_factory=dict)


def safe_member_path(member: str) -> PurePosixPath | None:
    """The member name as a relative path inside the target folder, or None if it escapes."""
    if not member or "\\" in member or "\x00" in member:
        return None
    path = PurePosixPath(member)
    if path.is_absolute() or (path.parts and ":" in path.parts[0]):
        return None
    if any(part == ".." for part in path.parts):
        return None
    return path


def _open(path: Path, name: str, kind: str) -> zipfile.ZipFile:
    try:
        return zipfile.ZipFile(path)
    except (zipfile.BadZipFile, OSError) as exc:
        raise SourceError(name, f"not a {kind} (zip) archive: {exc}") from None


def _members(archive: zipfile.ZipFile, name: str) -> list[zipfile.ZipInfo]:
    members = [info for info in archive.infolist() if not info.is_dir()]
    if len(members) > MAX_MEMBERS:
        raise SourceError(name, f"the archive has {len(members)} files, over the limit of "
                          f"{MAX_MEMBERS}")
    for info in members:
        if safe_member_path(info.filename) is None:
            raise SourceError(
                name, f"archive member '{info.filename}' would be written outside the "
                "target folder; the archive was rejected and nothing was written")
    return members


def scan_archive(path: Path, name: str, *, screen_xml_members: bool = False) -> None:
    """Check a zip (e.g. an .xlsx) within the limits without keeping its contents.

    With ``screen_xml_members``, an XML part that declares a DTD or entities is refused.
    """
    with _open(path, name, "zip") as archive:
        total = 0
        for info in _members(archive, name):
            data = _inflate(archive, info, name, MAX_TOTAL_BYTES - total)
            total += len(data)
            if screen_xml_members and (b"<!DOCTYPE" in data or b"<!ENTITY" in data):
                raise SourceError(name, f"archive member '{info.filename}' declares a DTD or "
                                  "entities (XXE / entity expansion); rejected, nothing was "
                                  "expanded or fetched")


def read_archive(path: Path, name: str) -> ArchiveContents:
    """Read a ``.reqifz`` archive within the limits, or raise ``SourceError``."""
    with _open(path, name, ".reqifz") as archive:
        contents = ArchiveContents()
        total = 0
        for info in _members(archive, name):
            data = _inflate(archive, info, name, MAX_TOTAL_BYTES - total)
            total += len(data)
            if PurePosixPath(info.filename).suffix.lower() in REQIF_SUFFIXES:
                contents.documents[info.filename] = data
            else:
                contents.attachments[info.filename] = data
    if not contents.documents:
        raise SourceError(name, "the archive holds no .reqif document")
    return contents


def _bomb(name: str, member: str, why: str) -> SourceError:
    return SourceError(name, f"archive member '{member}' {why} (a zip bomb?); the archive was "
                       "rejected and nothing was written")


def _inflate(archive: zipfile.ZipFile, info: zipfile.ZipInfo, name: str, room: int) -> bytes:
    limit = min(MAX_MEMBER_BYTES, room)
    if info.file_size > limit:
        raise _bomb(name, info.filename, f"inflates to {info.file_size} bytes, over the limit")
    chunks: list[bytes] = []
    size = 0
    try:
        with archive.open(info) as stream:
            while chunk := stream.read(_CHUNK):
                size += len(chunk)
                if size > limit:
                    raise _bomb(name, info.filename, "inflates beyond the size limit")
                if size > _CHUNK and size > MAX_RATIO * max(info.compress_size, 1):
                    raise _bomb(name, info.filename,
                                f"inflates over {MAX_RATIO} times its compressed size")
                chunks.append(chunk)
    except (zipfile.BadZipFile, zlib.error, OSError, EOFError, NotImplementedError,
            RuntimeError) as exc:
        raise SourceError(name, f"cannot read archive member '{info.filename}': {exc}") from None
    return b"".join(chunks)
