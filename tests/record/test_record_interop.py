"""An independent reader agrees: ``@mcap/core``, the TypeScript reader Foxglove itself uses.

The JS side (``tests/record/js/``: package.json, package-lock.json, read_mcap.mjs) is
installed with ``npm ci`` into pytest's cache folder (a fixed temporary folder under
``-p no:cacheprovider``), once per lock file; ``node_modules`` never lives in the
repository. Skipped, with the reason, where node or npm is missing.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

from cosim.record import Recorder, iter_messages, read_log, topics

from .conftest import SCENARIO_YAML, record_run, summary

JS_DIR = Path(__file__).parent / "js"
JS_FILES = ("package.json", "package-lock.json", "read_mcap.mjs")



@pytest.fixture(scope="module")
def js_reader(request: pytest.FixtureRequest) -> Path:
    node, npm = shutil.which("node"), shutil.which("npm")
    if node is None or npm is None:
        pytest.skip("node and npm are needed for the @mcap/core interop test "
                    f"(node: {node or 'missing'}, npm: {npm or 'missing'})")
    lock = (JS_DIR / "package-lock.json").read_bytes()
    name = f"cosim-mcap-js-{hashlib.sha256(lock).hexdigest()[:12]}"
    cache = getattr(request.config, "cache", None)  # None under -p no:cacheprovider
    if cache is not None:
        folder = Path(cache.mkdir(name))
    else:  # a fixed folder per lock file, so npm ci still runs once, not every session
        folder = Path(tempfile.gettempdir()) / name
        folder.mkdir(exist_ok=True)
    for name in JS_FILES:
        shutil.copyfile(JS_DIR / name, folder / name)
    if not all((folder / "node_modules" / pkg).is_dir() for pkg in ("@mcap/core", "protobufjs")):
        proc = subprocess.run([npm, "ci", "--ignore-scripts", "--no-audit", "--no-fund"], cwd=folder,
                              capture_output=True, text=True, timeout=240)
        if proc.returncode != 0:
            pytest.skip(f"npm ci failed (no registry?): {proc.stderr.strip()[-400:]}")
    return folder / "read_mcap.mjs"


def _node(script: Path, log: Path, *flags: str) -> dict:
    proc = subprocess.run(["node", str(script), str(log), *flags], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return json.loads(proc.stdout)


@pytest.fixture(scope="module")
def log_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from .conftest import make_scenario

    folder = tmp_path_factory.mktemp("interop")
    sc = make_scenario(folder)
    path = folder / "interop.mcap"
    with Recorder(path, scenario=sc, scenario_text=SCENARIO_YAML) as rec:
        record_run(rec, sc, run_s=25.0)  # > 2 flush intervals: several chunks
        rec.close(summary())
    return path


def test_indexed_read_agrees_with_python(js_reader: Path, log_path: Path) -> None:
    js = _node(js_reader, log_path)
    assert js["error"] is None
    py = read_log(log_path)
    assert {t: v["messages"] for t, v in js["topics"].items()} == py.message_counts
    assert {t: v["schema"] for t, v in js["topics"].items()} == {t: i.schema for t, i in py.topics.items()}
    assert {t: v["encoding"] for t, v in js["topics"].items()} == {t: i.encoding for t, i in py.topics.items()}
    assert all(v["schema"].startswith("foxglove.") for t, v in js["topics"].items()
               if not t.endswith("/state"))
    assert js["metadata"] == {k: dict(v) for k, v in py.metadata.items()}
    assert tuple(js["attachments"]) == py.attachments
    assert min(int(v["firstNs"]) for v in js["topics"].values()) == py.start_ns
    assert max(int(v["lastNs"]) for v in js["topics"].values()) == py.end_ns


def test_stream_read_is_in_time_order_and_complete(js_reader: Path, log_path: Path) -> None:
    js = _node(js_reader, log_path, "--stream")
    assert js["error"] is None and js["done"] is True  # reached a valid footer
    assert all(v["monotonic"] for v in js["topics"].values()), js["topics"]
    assert {t: v["messages"] for t, v in js["topics"].items()} == read_log(log_path).message_counts


def test_truncated_file_recovers_the_same_messages(js_reader: Path, log_path: Path,
                                                   tmp_path: Path) -> None:
    cut = tmp_path / "cut.mcap"
    data = log_path.read_bytes()
    cut.write_bytes(data[: len(data) * 2 // 3])
    js = _node(js_reader, cut, "--stream")
    assert js["done"] is False
    py = read_log(cut)
    assert py.recovered and py.messages > 0
    assert {t: v["messages"] for t, v in js["topics"].items()} == py.message_counts


def test_the_map_topic_decodes_with_foxglove_s_schema(js_reader: Path, log_path: Path) -> None:
    js = _node(js_reader, log_path, "--decode", topics.MAP)
    assert js["error"] is None
    py = [m.message.geojson for m in iter_messages(log_path, (topics.MAP,))]
    assert [d["geojson"] for d in js["decoded"]] == py and len(py) == 2
    kinds = [f["properties"]["kind"] for f in json.loads(js["decoded"][-1]["geojson"])["features"]]
    assert kinds.count("nfz") == 2 and kinds.count("threat") == 2 and kinds.count("target") == 3


def test_location_fix_heading_decodes(js_reader: Path, log_path: Path) -> None:
    topic = topics.fix_topic("uav1")
    js = _node(js_reader, log_path, "--decode", topic)
    py = [m.message.heading for m in iter_messages(log_path, (topic,))]
    assert [d["heading"] for d in js["decoded"]] == pytest.approx(py) and max(py) > 0.0
