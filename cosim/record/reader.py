"""Read a cosim MCAP log back: what ran, how it ended, what it holds.

A finished file is read through its summary section (``mcap.reader.make_reader``): counts
and times come from the Statistics record without touching the messages. A file without a
footer (the writer was killed, e.g. by SIGKILL) is read by scanning its data section record
by record (``mcap.stream_reader.StreamReader``) up to the first incomplete record: every
complete chunk is recovered, the rest is lost, and :attr:`RunLog.recovered` says so.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping

from mcap.decoder import DecoderFactory
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Attachment, Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap_protobuf.decoder import DecoderFactory as ProtobufDecoderFactory

from cosim.errors import InputError
from cosim.record import topics

#: The 8 bytes an MCAP file starts and ends with.
MAGIC = b"\x89MCAP0\r\n"


@dataclass(frozen=True)
class TopicInfo:
    """One topic of a log: its schema name, message encoding and message count."""

    topic: str
    schema: str
    encoding: str
    messages: int


@dataclass(frozen=True)
class RunLog:
    """What a log says about its run.

    Attributes
    ----------
    path : Path
    status : str
        ``complete``, ``interrupted`` or ``failed`` as the recorder closed the file, or
        ``unfinished`` when it never did (the process was killed).
    reason : str
        Why a run did not complete, as recorded.
    metadata : mapping of str to mapping of str to str
        Every metadata record, by name (``cosim.run``, ``cosim.status``).
    scenario_text : str or None
        The scenario YAML stored in the file.
    summary : dict or None
        The stored JSON summary (the ``cosim fly --json`` object), if the run stored one.
    topics : mapping of str to TopicInfo
    start_ns, end_ns : int or None
        MCAP times of the first and last message.
    finished : bool
        The file has its footer and summary section.
    recovered : bool
        The file was read by scanning its data section (no usable summary section).
    attachments : tuple of str
        Names of the attachments (``scenario.yaml``, ``plan-000.json``, ``summary.json``...).
    """

    path: Path
    status: str
    reason: str
    metadata: Mapping[str, Mapping[str, str]]
    scenario_text: str | None
    summary: dict[str, Any] | None
    topics: Mapping[str, TopicInfo]
    start_ns: int | None
    end_ns: int | None
    finished: bool
    recovered: bool
    attachments: tuple[str, ...]

    @property
    def message_counts(self) -> dict[str, int]:
        return {t: info.messages for t, info in self.topics.items()}

    @property
    def messages(self) -> int:
        return sum(info.messages for info in self.topics.values())

    @property
    def start_s(self) -> float | None:
        """Simulated time of the first message, seconds."""
        return None if self.start_ns is None else topics.sim_seconds(self.start_ns)

    @property
    def end_s(self) -> float | None:
        """Simulated time of the last message, seconds."""
        return None if self.end_ns is None else topics.sim_seconds(self.end_ns)

    @property
    def duration_s(self) -> float:
        if self.start_ns is None or self.end_ns is None:
            return 0.0
        return (self.end_ns - self.start_ns) / 1e9

    @property
    def scenario_name(self) -> str:
        return self.metadata.get(topics.META_RUN, {}).get("scenario", "")


@dataclass(frozen=True)
class DecodedMessage:
    """One message of a log, decoded (protobuf to its message class, JSON to a dict)."""

    topic: str
    schema: str
    encoding: str
    log_time_ns: int
    publish_time_ns: int
    message: Any


class JsonDecoderFactory(DecoderFactory):
    """Decodes JSON-encoded channels (cosim's custom numeric channels) to dicts."""

    def decoder_for(self, message_encoding: str, schema: Schema | None) -> Callable[[bytes], Any] | None:
        if message_encoding != "json":
            return None
        return lambda data: json.loads(data)


def _check_file(path: Path) -> tuple[bool, int]:
    """(file ends with the magic, size); InputError if missing or not MCAP."""
    source = str(path)
    if not path.exists():
        raise InputError(source, "", "no such file")
    if path.is_dir():
        raise InputError(source, "", "is a folder, not an MCAP file")
    try:
        size = path.stat().st_size
        with open(path, "rb") as f:
            head = f.read(len(MAGIC))
            ends = False
            if size >= 2 * len(MAGIC):
                f.seek(-len(MAGIC), 2)
                ends = f.read(len(MAGIC)) == MAGIC
    except OSError as exc:
        raise InputError(source, "", f"cannot read: {exc.strerror or exc}") from exc
    if head != MAGIC:
        raise InputError(source, "", "not an MCAP file (no MCAP magic at its start)")
    return ends, size


def read_log(path: str | Path) -> RunLog:
    """Read a cosim log's metadata, attachments, topics, counts and time range.

    Raises
    ------
    InputError
        The file does not exist, is not MCAP, or nothing of it can be read.
    """
    p = Path(path)
    ends_with_magic, _ = _check_file(p)
    if ends_with_magic:
        try:
            return _read_indexed(p)
        except (McapError, ValueError, KeyError, EOFError):
            pass  # a damaged summary section: the data section may still be whole
    return _read_scanned(p)


def _read_indexed(p: Path) -> RunLog:
    with open(p, "rb") as f:
        reader = make_reader(f, decoder_factories=[ProtobufDecoderFactory(), JsonDecoderFactory()])
        summary = reader.get_summary()
        if summary is None or summary.statistics is None:
            raise ValueError("no summary statistics")
        stats = summary.statistics
        infos: dict[str, TopicInfo] = {}
        for ch in summary.channels.values():
            schema = summary.schemas.get(ch.schema_id)
            n = stats.channel_message_counts.get(ch.id, 0)
            prev = infos.get(ch.topic)
            infos[ch.topic] = TopicInfo(ch.topic, schema.name if schema else "", ch.message_encoding,
                                        n + (prev.messages if prev else 0))
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        attachments = list(reader.iter_attachments())
    has_messages = stats.message_count > 0
    return _run_log(p, metadata, attachments, infos,
                    stats.message_start_time if has_messages else None,
                    stats.message_end_time if has_messages else None,
                    finished=True, recovered=False)


def _records(f: Any) -> Iterator[Any]:
    """Every complete record of the data section, in file order, chunks decompressed."""
    try:
        yield from StreamReader(f, skip_magic=False, emit_chunks=False).records
    except Exception:  # noqa: BLE001 - see below
        # A file cut by a kill ends inside a record: the mcap reader then fails with
        # EndOfFile, struct.error, a zstd error... whichever the cut lands in. Each means
        # the same here: what came before is all that can be recovered.
        return


def _read_scanned(p: Path) -> RunLog:
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    counts: dict[int, int] = {}
    metadata: dict[str, dict[str, str]] = {}
    attachments: list[Attachment] = []
    start = end = None
    records = 0
    with open(p, "rb") as f:
        for rec in _records(f):
            records += 1
            if isinstance(rec, Message):
                counts[rec.channel_id] = counts.get(rec.channel_id, 0) + 1
                t = rec.log_time
                start = t if start is None or t < start else start
                end = t if end is None or t > end else end
            elif isinstance(rec, Schema):
                schemas[rec.id] = rec
            elif isinstance(rec, Channel):
                channels[rec.id] = rec
            elif isinstance(rec, Metadata):
                metadata[rec.name] = dict(rec.metadata)
            elif isinstance(rec, Attachment):
                attachments.append(rec)
    if records == 0:
        raise InputError(str(p), "", "no readable MCAP record (the file is damaged)")
    infos: dict[str, TopicInfo] = {}
    for cid, ch in channels.items():
        schema = schemas.get(ch.schema_id)
        prev = infos.get(ch.topic)
        infos[ch.topic] = TopicInfo(ch.topic, schema.name if schema else "", ch.message_encoding,
                                    counts.get(cid, 0) + (prev.messages if prev else 0))
    return _run_log(p, metadata, attachments, infos, start, end, finished=False, recovered=True)


def _run_log(p: Path, metadata: dict[str, dict[str, str]], attachments: list[Attachment],
             infos: dict[str, TopicInfo], start: int | None, end: int | None, *,
             finished: bool, recovered: bool) -> RunLog:
    by_name = {a.name: a for a in attachments}
    scenario = by_name.get(topics.ATTACH_SCENARIO)
    summary_att = by_name.get(topics.ATTACH_SUMMARY)
    summary = None
    if summary_att is not None:
        try:
            loaded = json.loads(summary_att.data)
            summary = loaded if isinstance(loaded, dict) else None
        except ValueError:
            summary = None
    status_md = metadata.get(topics.META_STATUS)
    status = status_md.get("status", topics.UNFINISHED) if status_md else topics.UNFINISHED
    return RunLog(
        path=p, status=status, reason=status_md.get("reason", "") if status_md else "",
        metadata=metadata,
        scenario_text=scenario.data.decode("utf-8", errors="replace") if scenario else None,
        summary=summary, topics=dict(sorted(infos.items())), start_ns=start, end_ns=end,
        finished=finished, recovered=recovered, attachments=tuple(a.name for a in attachments))


def iter_messages(path: str | Path, topics_: tuple[str, ...] | None = None) -> Iterator[DecodedMessage]:
    """Every message of a log in file order, decoded; a file without footer is scanned.

    Parameters
    ----------
    path : str or Path
    topics_ : tuple of str or None
        Only these topics (all when ``None``).
    """
    p = Path(path)
    ends_with_magic, _ = _check_file(p)
    factories = [ProtobufDecoderFactory(), JsonDecoderFactory()]
    wanted = None if topics_ is None else set(topics_)
    with open(p, "rb") as f:
        if ends_with_magic:
            reader = make_reader(f, decoder_factories=factories)
            for schema, channel, message, decoded in reader.iter_decoded_messages(
                    topics=None if wanted is None else sorted(wanted), log_time_order=False):
                yield DecodedMessage(channel.topic, schema.name if schema else "",
                                     channel.message_encoding, message.log_time,
                                     message.publish_time, decoded)
            return
        yield from _scan_messages(p, f, factories, wanted)


def _scan_messages(p: Path, f: Any, factories: list[Any], wanted: set[str] | None) -> Iterator[DecodedMessage]:
    """The messages of a file without footer, scanned record by record up to where it is cut."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    decoders: dict[int, Callable[[bytes], Any]] = {}
    for rec in _records(f):
        if isinstance(rec, Schema):
            schemas[rec.id] = rec
        elif isinstance(rec, Channel):
            channels[rec.id] = rec
        elif isinstance(rec, Message):
            ch = channels[rec.channel_id]
            if wanted is not None and ch.topic not in wanted:
                continue
            schema = schemas.get(ch.schema_id)
            dec = decoders.get(ch.id)
            if dec is None:
                for fac in factories:
                    dec = fac.decoder_for(ch.message_encoding, schema)
                    if dec is not None:
                        break
                if dec is None:
                    raise InputError(str(p), ch.topic, f"no decoder for {ch.message_encoding}")
                decoders[ch.id] = dec
            yield DecodedMessage(ch.topic, schema.name if schema else "", ch.message_encoding,
                                 rec.log_time, rec.publish_time, dec(rec.data))
