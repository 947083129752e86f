"""``replay`` and the recording wrapper: record a run, replay it exactly.

Recordings are made from the real ``openai`` backend talking to the local
test server (``tests/vlm_server.py``), so the round trip covers what a
user's experiment does.
"""
from __future__ import annotations

import json
import logging

import pytest

from owl2pddl.vlm import VlmError, VlmRequest, load_backend
from owl2pddl.vlm import openai, replay
from owl2pddl.vlm.recording import prompt_sha256, record
from vlm_server import Error, Reply, vlm_server  # noqa: F401

PNG = b"\x89PNG\r\n\x1a\n" + bytes(range(64))
KEY = "sk-replay-K3Y-abcdef0123456789"
REQUESTS = (VlmRequest("first prompt", PNG, context={"attempt": 1}),
            VlmRequest("second prompt: fix the unknown predicate", PNG, context={"attempt": 2}),
            VlmRequest("third, text only \u00e9\u4e2d"))


def live(server) -> openai.OpenAIBackend:
    return openai.make_backend(base_url=server.openai_url, model="m", api_key=KEY, backoff_base="0.01")


def run(backend, requests=REQUESTS) -> list:
    """Each request's reply, or the error line it raised."""
    out = []
    for request in requests:
        try:
            out.append(backend.complete(request))
        except VlmError as exc:
            out.append(f"raised: {exc}")
    return out


def test_record_then_replay_gives_the_same_replies_and_errors(vlm_server, tmp_path):
    vlm_server.script(Reply("(define (problem a))"), Error(401, "no access"), Reply("third \u00e9"))
    path = tmp_path / "run" / "replies.jsonl"
    recorded = run(record(live(vlm_server), path))
    assert recorded[0] == "(define (problem a))" and recorded[2] == "third \u00e9"
    assert recorded[1].startswith("raised: openai http://127.0.0.1:") and "HTTP 401" in recorded[1]
    replayed = load_backend("replay", path=str(path))
    assert run(replayed) == recorded
    assert len(vlm_server.requests) == 3  # the replay asked nobody
    with pytest.raises(VlmError, match=r"holds 3 answer\(s\) and call 4 asked for one more"):
        replayed.complete(REQUESTS[0])


def test_recording_is_one_line_per_call_and_the_same_bytes_each_run(vlm_server, tmp_path):
    first, second = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    run(record(live(vlm_server), first))
    with type(vlm_server)() as again:
        run(record(live(again), second))
    lines = first.read_text().splitlines()
    assert len(lines) == 3
    records = [json.loads(line) for line in lines]
    assert [r["call"] for r in records] == [1, 2, 3]
    assert [r.get("attempt") for r in records] == [1, 2, None]
    assert records[0]["prompt_sha256"] == prompt_sha256(REQUESTS[0])
    assert records[2]["image_sha256"] is None and records[0]["image_mime"] == "image/png"
    assert records[0]["source"]["model"] == "m" and KEY not in first.read_text()
    masked = [line.replace(vlm_server.base_url, "URL") for line in lines]
    assert masked == [line.replace(again.base_url, "URL") for line in second.read_text().splitlines()]


def test_a_changed_prompt_is_refused_unless_strict_is_off(tmp_path, caplog):
    path = tmp_path / "r.jsonl"
    path.write_text("".join(json.dumps({"prompt_sha256": prompt_sha256(r), "reply": f"r{i}"}) + "\n"
                            for i, r in enumerate(REQUESTS)))
    strict = replay.make_backend(path=str(path))
    assert strict.complete(REQUESTS[0]) == "r0"
    with pytest.raises(VlmError, match=rf"{path}:2: error: call 2 differs from the recording in "
                                       r"the prompt .*\(strict=false replays it anyway\)"):
        strict.complete(VlmRequest("a prompt nobody recorded", PNG))
    lenient = load_backend("replay", path=str(path), strict="false")
    lenient.complete(REQUESTS[0])
    with caplog.at_level(logging.WARNING, logger="owl2pddl.vlm.replay"):
        assert lenient.complete(VlmRequest("changed")) == "r1"
    assert "call 2 differs from the recording in the prompt" in caplog.text


def test_a_recorded_prompt_shows_where_the_new_one_differs(tmp_path):
    source = tmp_path / "replies.json"
    source.write_text('["a"]')
    path = tmp_path / "r.jsonl"
    run(record(replay.make_backend(path=str(source)), path),
        [VlmRequest("domain: blocks\ninstruction: stack a on b\nend")])
    assert json.loads(path.read_text())["prompt"] == "domain: blocks\ninstruction: stack a on b\nend"
    with pytest.raises(VlmError, match=r"line 2: recorded 'instruction: stack a on b', "
                                       r"asked 'instruction: stack b on a'\)"):
        replay.make_backend(path=str(path)).complete(
            VlmRequest("domain: blocks\ninstruction: stack b on a\nend"))


def test_a_changed_image_is_a_mismatch_too(vlm_server, tmp_path):
    path = tmp_path / "r.jsonl"
    run(record(live(vlm_server), path), REQUESTS[:1])
    with pytest.raises(VlmError, match=r"differs from the recording in the image \(none, recorded sha256"):
        replay.make_backend(path=str(path)).complete(VlmRequest(REQUESTS[0].prompt))


def test_hand_written_reply_list_scripts_bad_then_good(tmp_path):
    path = tmp_path / "replies.json"
    path.write_text(json.dumps({"replies": ["(define (problem p) (:objects extra))",
                                            {"reply": "(define (problem p))"}]}))
    b = replay.make_backend(path=str(path))
    assert b.complete(VlmRequest("any")) == "(define (problem p) (:objects extra))"
    assert b.complete(VlmRequest("other")) == "(define (problem p))"
    assert b.used == 2
    plain = tmp_path / "list.json"
    plain.write_text('["only"]')
    assert replay.make_backend(path=str(plain)).complete(VlmRequest("x")) == "only"


def test_folder_of_reply_files_in_numeric_order(tmp_path):
    for number, text in ((1, "one"), (2, "two"), (10, "ten")):
        (tmp_path / f"reply-{number:02d}.txt").write_text(text)
    for number in range(3, 10):
        (tmp_path / f"reply-{number}.pddl").write_text(f"r{number}")
    (tmp_path / "README.md").write_text("not a reply")
    b = replay.make_backend(path=str(tmp_path))
    replies = [b.complete(VlmRequest("x")) for _ in range(10)]
    assert replies == ["one", "two"] + [f"r{n}" for n in range(3, 10)] + ["ten"]


def test_reply_file_with_bytes_that_are_not_utf8_is_replayed_with_replacements(tmp_path):
    (tmp_path / "reply-1.txt").write_bytes(b"(define \xff\xfe (problem p))")
    assert replay.make_backend(path=str(tmp_path)).complete(VlmRequest("x")) == \
        "(define \ufffd\ufffd (problem p))"


@pytest.mark.parametrize("files, message", [
    ({}, r"no reply-1.txt, reply-2.txt, ... files"),
    ({"reply-1.txt": "a", "reply-3.txt": "c"}, "reply 2 is missing"),
    ({"reply-1.txt": "a", "reply-01.pddl": "b"}, "both hold reply 1"),
])
def test_bad_folders_are_clear_errors(tmp_path, files, message):
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    with pytest.raises(VlmError, match=message):
        replay.make_backend(path=str(tmp_path))


@pytest.mark.parametrize("text, message", [
    ('{"reply": "a"}\nnot json\n{"reply": "c"}\n', r"r.jsonl:2: error: not a JSON record"),
    ('{"replies": "one"}', r"expected \{\"replies\": \[...\]\}"),
    ('{"replies": [42]}', r"replies\[0\]: error: expected a reply string or a record object"),
    ('{"answer": "a"}\n', r'a record needs "reply"'),
    ('{"reply": "a", "prompt_sha256": 7}\n', "prompt_sha256 must be a string or null"),
])
def test_bad_recordings_are_clear_errors(tmp_path, text, message):
    path = tmp_path / "r.jsonl"
    path.write_text(text)
    with pytest.raises(VlmError, match=message):
        replay.make_backend(path=str(path))


def test_options_are_checked(tmp_path):
    with pytest.raises(VlmError, match="replay needs path="):
        replay.make_backend()
    with pytest.raises(VlmError, match="no such file or folder"):
        replay.make_backend(path=str(tmp_path / "missing.jsonl"))
    (tmp_path / "r.json").write_text('["a"]')
    with pytest.raises(VlmError, match="strict='maybe' is not true or false"):
        replay.make_backend(path=str(tmp_path / "r.json"), strict="maybe")
    with pytest.raises(VlmError, match=r"unknown option\(s\) loop"):
        replay.make_backend(path=str(tmp_path / "r.json"), loop="yes")
    (tmp_path / "bad.jsonl").write_bytes(b'{"reply": "\xff"}\n')
    with pytest.raises(VlmError, match=r"bad.jsonl:1: error: the byte at offset 11 is not UTF-8"):
        replay.make_backend(path=str(tmp_path / "bad.jsonl"))


class Crash(Exception):
    """Stands for the process dying in the middle of a run."""


class CrashesOnThirdCall:
    name = "flaky"

    def __init__(self):
        self.calls = 0

    def complete(self, request: VlmRequest) -> str:
        self.calls += 1
        if self.calls == 3:
            raise Crash()
        return f"answer {self.calls}"


def test_a_crash_keeps_every_earlier_record(tmp_path, caplog):
    path = tmp_path / "r.jsonl"
    recorder = record(CrashesOnThirdCall(), path)
    assert run(recorder, REQUESTS[:2]) == ["answer 1", "answer 2"]
    with pytest.raises(Crash):
        recorder.complete(REQUESTS[2])
    assert len(path.read_text().splitlines()) == 2  # the crashed call left nothing half-written
    with open(path, "a") as fh:  # and a record cut off while being written is skipped
        fh.write('{"call": 3, "prompt_sha256": "ab')
    with caplog.at_level(logging.WARNING, logger="owl2pddl.vlm.replay"):
        b = replay.make_backend(path=str(path))
    assert "r.jsonl:3: skipping the cut-off last record" in caplog.text
    assert run(b, REQUESTS[:2]) == ["answer 1", "answer 2"]
    with pytest.raises(VlmError, match=r"holds 2 answer\(s\)"):
        b.complete(REQUESTS[2])


def test_a_replay_can_itself_be_recorded_and_replayed(tmp_path):
    source = tmp_path / "replies.json"
    source.write_text(json.dumps({"replies": ["a", "b"]}))
    again = tmp_path / "again.jsonl"
    assert run(record(replay.make_backend(path=str(source)), again), REQUESTS[:2]) == ["a", "b"]
    assert run(replay.make_backend(path=str(again)), REQUESTS[:2]) == ["a", "b"]
