"""The HTTP VLM backends (``openai``, ``gemini``) against a real local server.

Every fault is injected by ``tests/vlm_server.py`` over a real socket;
retries are counted on the server side, waits through the ``sleep`` hook
(which really sleeps), never by timing the test.
"""
from __future__ import annotations

import base64
import json
import logging
import socket
import time
from datetime import datetime, timezone

import pytest

from owl2pddl.errors import Owl2PddlError
from owl2pddl.vlm import VlmError, VlmRequest, available_backends, load_backend
from owl2pddl.vlm import gemini, openai
from owl2pddl.vlm.http import HttpSettings, Secret, canonical_json, retry_after_seconds
from owl2pddl.vlm.recording import record
from vlm_server import (Drop, Error, Json, Raw, Reply, Slow, Trickle, VlmServer,  # noqa: F401
                        vlm_server)

KEY = "sk-test-S3CRET-0123456789abcdef"
PNG = b"\x89PNG\r\n\x1a\n" + bytes(range(256))
FAST = {"backoff_base": "0.01", "backoff_max": "0.05", "timeout": "5"}


class Sleeps(list):
    """The ``sleep`` hook: records each wait, then really waits."""

    def __call__(self, seconds: float) -> None:
        self.append(seconds)
        time.sleep(seconds)


@pytest.fixture(autouse=True)
def _no_vendor_environment(monkeypatch):
    for name in ("OPENAI_API_KEY", "OPENAI_BASE_URL", "OWL2PDDL_VLM_MODEL", "OWL2PDDL_OPENAI_MODEL",
                 "GEMINI_API_KEY", "GOOGLE_API_KEY", "OWL2PDDL_GEMINI_MODEL",
                 "OWL2PDDL_GEMINI_BASE_URL"):
        monkeypatch.delenv(name, raising=False)


def backend(kind: str, server: VlmServer, sleeps: Sleeps | None = None, **options):
    """A backend of ``kind`` pointed at ``server``, fast backoff, key KEY."""
    options = {**FAST, "api_key": KEY, "sleep": sleeps if sleeps is not None else Sleeps(),
               **options}
    if kind == "openai":
        return openai.make_backend(**{"base_url": server.openai_url, "model": "test-model", **options})
    return gemini.make_backend(**{"base_url": server.base_url, "model": "gemini-test", **options})


BOTH = pytest.mark.parametrize("kind", ["openai", "gemini"])


# --- the wire formats ---

def test_openai_request_carries_prompt_image_and_key(vlm_server):
    vlm_server.api_key = KEY
    reply = backend("openai", vlm_server).complete(VlmRequest("describe the scene", PNG))
    assert reply == "reply 1"
    (seen,) = vlm_server.requests
    assert seen.path == "/v1/chat/completions"
    assert seen.headers["authorization"] == f"Bearer {KEY}"
    body = seen.json
    assert body["model"] == "test-model" and body["temperature"] == 0
    text, image = body["messages"][0]["content"]
    assert text == {"type": "text", "text": "describe the scene"}
    prefix = "data:image/png;base64,"
    assert image["type"] == "image_url" and image["image_url"]["url"].startswith(prefix)
    assert base64.b64decode(image["image_url"]["url"][len(prefix):]) == PNG
    assert "max_tokens" not in body and "seed" not in body  # nothing a local server may refuse


def test_openai_without_image_or_key_sends_plain_text_and_no_authorization(vlm_server):
    b = openai.make_backend(base_url=vlm_server.openai_url, model="llama")
    assert b.complete(VlmRequest("just text")) == "reply 1"
    seen = vlm_server.requests[0]
    assert "authorization" not in seen.headers
    assert seen.json["messages"] == [{"role": "user", "content": "just text"}]


@BOTH
def test_request_bodies_are_the_same_bytes_with_sorted_keys(vlm_server, kind):
    b = backend(kind, vlm_server)
    b.complete(VlmRequest("same", PNG, "image/jpeg"))
    b.complete(VlmRequest("same", PNG, "image/jpeg"))
    first, second = vlm_server.requests
    assert first.body == second.body
    assert first.body == canonical_json(json.loads(first.body))


def test_openai_content_parts_are_joined(vlm_server):
    vlm_server.script(Reply([{"type": "text", "text": "(define (problem p)"},
                             {"type": "text", "text": " (:domain d))"}]))
    assert backend("openai", vlm_server).complete(VlmRequest("x")) == "(define (problem p) (:domain d))"


def test_openai_refusal_and_error_body_with_200_are_errors(vlm_server):
    vlm_server.script(
        Json({"choices": [{"message": {"role": "assistant", "content": None,
                                       "refusal": "I cannot help with that."}}]}),
        Json({"error": {"message": "model overloaded, try later"}}),
        Json({"choices": []}))
    b = backend("openai", vlm_server)
    with pytest.raises(VlmError, match="the model refused: I cannot help with that"):
        b.complete(VlmRequest("x"))
    with pytest.raises(VlmError, match="answered with an error: model overloaded"):
        b.complete(VlmRequest("x"))
    with pytest.raises(VlmError, match=r"no choices\[0\]"):
        b.complete(VlmRequest("x"))


def test_options_arrive_as_strings(vlm_server):
    b = backend("openai", vlm_server, temperature="0.7", max_tokens="256", seed="7",
                max_retries="0", timeout="2.5")
    b.complete(VlmRequest("x"))
    body = vlm_server.requests[0].json
    assert (body["temperature"], body["max_tokens"], body["seed"]) == (0.7, 256, 7)
    assert b.settings.max_retries == 0 and b.settings.timeout == 2.5
    backend("openai", vlm_server, temperature="none").complete(VlmRequest("x"))
    assert "temperature" not in vlm_server.requests[1].json


@pytest.mark.parametrize("options, message", [
    ({"model": "m", "base_url": "http://h", "colour": "red"}, r"unknown option\(s\) colour"),
    ({"model": "m", "base_url": "http://h", "timeout": "soon"}, r"timeout='soon' is not a number"),
    ({"model": "m", "base_url": "http://h", "max_retries": "-1"}, "max_retries='-1' must be"),
    ({"model": "m", "base_url": "ftp://h"}, "not an http:// or https:// URL"),
    ({"model": "m", "base_url": "http://h/v1?key=abc"}, "must not carry user info, a query"),
    ({"base_url": "http://h"}, "no model named"),
    ({"model": "gpt-4o"}, "no API key for api.openai.com"),
])
def test_bad_options_are_one_line_errors(options, message):
    with pytest.raises(VlmError, match=message) as caught:
        openai.make_backend(**options)
    assert isinstance(caught.value, Owl2PddlError) and "\n" not in str(caught.value)


def test_openai_settings_from_the_environment(vlm_server, monkeypatch):
    vlm_server.api_key = KEY
    monkeypatch.setenv("OPENAI_API_KEY", KEY)
    monkeypatch.setenv("OPENAI_BASE_URL", vlm_server.openai_url + "/")
    monkeypatch.setenv("OWL2PDDL_VLM_MODEL", "env-model")
    assert openai.make_backend().complete(VlmRequest("x")) == "reply 1"
    assert vlm_server.requests[0].json["model"] == "env-model"


def test_load_backend_goes_through_the_entry_points(vlm_server):
    assert {"openai", "gemini", "replay"} <= set(available_backends())
    b = load_backend("openai", base_url=vlm_server.openai_url, model="m")
    assert isinstance(b, openai.OpenAIBackend) and b.name == "openai"
    assert b.complete(VlmRequest("x")) == "reply 1"
    g = load_backend("gemini", base_url=vlm_server.base_url, model="g", api_key=KEY)
    assert isinstance(g, gemini.GeminiBackend) and g.complete(VlmRequest("y")) == "reply 2"


def test_gemini_request_carries_key_in_header_and_image_inline(vlm_server):
    vlm_server.api_key = KEY
    b = backend("gemini", vlm_server, model="models/gemini-test", max_tokens="64")
    assert b.complete(VlmRequest("what is on the table?", PNG)) == "reply 1"
    (seen,) = vlm_server.requests
    assert seen.path == "/v1beta/models/gemini-test:generateContent"  # no ?key= in the URL
    assert seen.headers["x-goog-api-key"] == KEY and "authorization" not in seen.headers
    body = seen.json
    text, image = body["contents"][0]["parts"]
    assert text == {"text": "what is on the table?"}
    assert image["inline_data"]["mime_type"] == "image/png"
    assert base64.b64decode(image["inline_data"]["data"]) == PNG
    assert body["generationConfig"] == {"maxOutputTokens": 64, "temperature": 0}


def test_gemini_base_url_may_name_the_version(vlm_server):
    b = gemini.make_backend(base_url=vlm_server.base_url + "/v1beta", model="g", api_key=KEY)
    assert b.complete(VlmRequest("x")) == "reply 1"
    assert vlm_server.requests[0].path == "/v1beta/models/g:generateContent"


def test_gemini_joins_text_parts_and_leaves_thoughts_out(vlm_server):
    vlm_server.script(Reply([{"text": "let me think", "thought": True}, {"text": "(define"},
                             {"text": " (problem p))"}], finish="MAX_TOKENS"))
    assert backend("gemini", vlm_server).complete(VlmRequest("x")) == "(define (problem p))"


def test_gemini_blocked_prompt_and_safety_stop_are_clear_errors(vlm_server):
    vlm_server.script(
        Json({"promptFeedback": {"blockReason": "SAFETY", "safetyRatings": [
            {"category": "HARM_CATEGORY_HARASSMENT", "probability": "NEGLIGIBLE"},
            {"category": "HARM_CATEGORY_DANGEROUS_CONTENT", "probability": "HIGH"}]}}),
        Json({"candidates": [{"finishReason": "SAFETY", "safetyRatings": [
            {"category": "HARM_CATEGORY_DANGEROUS_CONTENT", "probability": "MEDIUM"}]}]}),
        Json({"candidates": [{"content": {"parts": []}, "finishReason": "STOP"}]}))
    b = backend("gemini", vlm_server)
    with pytest.raises(VlmError, match=r"blocked the prompt: blockReason SAFETY "
                                       r"\(HARM_CATEGORY_DANGEROUS_CONTENT=HIGH\)$"):
        b.complete(VlmRequest("x"))
    with pytest.raises(VlmError, match="stopped the answer: finishReason SAFETY "
                                       r"\(HARM_CATEGORY_DANGEROUS_CONTENT=MEDIUM\)"):
        b.complete(VlmRequest("x"))
    with pytest.raises(VlmError, match=r"candidates\[0\] holds no text \(finishReason STOP\)"):
        b.complete(VlmRequest("x"))


def test_gemini_needs_a_key_for_googles_host():
    with pytest.raises(VlmError, match="no API key for Gemini"):
        gemini.make_backend(model="gemini-2.0-flash")


# --- faults: retries, waits, refusals ---

@BOTH
def test_5xx_is_retried_on_the_deterministic_schedule(vlm_server, kind):
    vlm_server.script(Error(500), Error(502), Reply("good"))
    sleeps = Sleeps()
    assert backend(kind, vlm_server, sleeps).complete(VlmRequest("x")) == "good"
    assert len(vlm_server.requests) == 3
    assert len({seen.body for seen in vlm_server.requests}) == 1  # the same request each time
    assert sleeps == [0.01, 0.02]


@BOTH
def test_5xx_gives_up_after_max_retries(vlm_server, kind):
    vlm_server.script(Error(500, "boom 1"), Error(500, "boom 2"), Error(500, "boom 3"), Reply("late"))
    with pytest.raises(VlmError, match=r"HTTP 500 Internal Server Error: boom 3 "
                                       r"\(gave up after 3 attempts\)"):
        backend(kind, vlm_server, max_retries="2").complete(VlmRequest("x"))
    assert len(vlm_server.requests) == 3


@BOTH
def test_retry_after_on_429_and_503_is_honoured(vlm_server, kind):
    vlm_server.script(Error(429, "slow down", {"Retry-After": "1"}),
                      Error(503, "overloaded", {"Retry-After": "1"}), Reply("good"))
    sleeps = Sleeps()
    assert backend(kind, vlm_server, sleeps).complete(VlmRequest("x")) == "good"
    assert [seen.path for seen in vlm_server.requests] == [vlm_server.requests[0].path] * 3
    assert sleeps == [1.0, 1.0]  # the server's wait, not the 0.01 s backoff


def test_429_without_retry_after_uses_the_backoff(vlm_server):
    vlm_server.script(Error(429), Reply("good"))
    sleeps = Sleeps()
    assert backend("openai", vlm_server, sleeps).complete(VlmRequest("x")) == "good"
    assert sleeps == [0.01] and len(vlm_server.requests) == 2


def test_retry_after_longer_than_max_wait_is_reported_not_waited(vlm_server):
    vlm_server.script(Error(429, "quota exceeded", {"Retry-After": "3600"}))
    sleeps = Sleeps()
    with pytest.raises(VlmError, match="HTTP 429 Too Many Requests: quota exceeded; the server asks "
                                       "to retry after 3600 s, longer than max_wait=60 s"):
        backend("openai", vlm_server, sleeps, max_wait="60").complete(VlmRequest("x"))
    assert sleeps == [] and len(vlm_server.requests) == 1


@BOTH
def test_slow_answers_time_out_after_bounded_retries(vlm_server, kind):
    vlm_server.script(Slow(30, Reply("late")), Slow(30, Reply("late")), Reply("never asked"))
    with pytest.raises(VlmError, match=r"no answer within timeout=0.3 s \(gave up after 2 attempts\)"):
        backend(kind, vlm_server, timeout="0.3", max_retries="1").complete(VlmRequest("x"))
    assert len(vlm_server.requests) == 2


def test_a_timeout_then_an_answer_succeeds(vlm_server):
    vlm_server.script(Slow(30), Reply("in time"))
    assert backend("openai", vlm_server, timeout="0.3").complete(VlmRequest("x")) == "in time"
    assert len(vlm_server.requests) == 2


def test_an_answer_trickling_in_past_the_timeout_is_cut_off(vlm_server):
    body = json.dumps({"choices": [{"message": {"content": "x" * 200}}]}).encode()
    vlm_server.script(Trickle(body, step=4, interval=0.05))  # every read well inside 0.4 s
    with pytest.raises(VlmError, match=r"no answer within timeout=0.4 s \(gave up after 1 attempt\)"):
        backend("openai", vlm_server, timeout="0.4", max_retries="0").complete(VlmRequest("x"))
    assert len(vlm_server.requests) == 1


def test_dropped_connection_and_cut_short_body_are_retried(vlm_server):
    whole = json.dumps({"choices": [{"message": {"content": "never whole"}}]}).encode()
    vlm_server.script(Drop(), Raw(whole[:30], content_length=len(whole)), Reply("good"))
    sleeps = Sleeps()
    assert backend("openai", vlm_server, sleeps).complete(VlmRequest("x")) == "good"
    assert len(vlm_server.requests) == 3 and sleeps == [0.01, 0.02]


def test_connection_refused_is_a_clear_error():
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]  # closed again before the request: nothing listens
    sleeps = Sleeps()
    b = openai.make_backend(base_url=f"http://127.0.0.1:{port}/v1", model="m", max_retries="1",
                            backoff_base="0.01", sleep=sleeps)
    with pytest.raises(VlmError, match=rf"openai http://127.0.0.1:{port}/v1/chat/completions: "
                                       r"error: cannot connect: .*\(gave up after 2 attempts\)"):
        b.complete(VlmRequest("x"))
    assert sleeps == [0.01]


@BOTH
def test_other_4xx_is_one_line_with_status_and_server_message(vlm_server, kind):
    vlm_server.script(Error(400, "Invalid value for 'temperature': must be <= 2.\nSee docs."))
    with pytest.raises(VlmError) as caught:
        backend(kind, vlm_server).complete(VlmRequest("x"))
    text = str(caught.value)
    assert "HTTP 400 Bad Request: Invalid value for 'temperature': must be <= 2. See docs." in text
    assert "\n" not in text and len(vlm_server.requests) == 1


def test_404_names_what_to_check(vlm_server):
    b = openai.make_backend(base_url=vlm_server.base_url, model="m")  # forgot the /v1
    with pytest.raises(VlmError, match=r"HTTP 404 Not Found: no route for /chat/completions "
                                       r"\(check base_url="):
        b.complete(VlmRequest("x"))


def test_redirect_is_refused_not_followed(vlm_server):
    vlm_server.script(Error(307, "moved", {"Location": vlm_server.openai_url + "/chat/completions?x=1"}))
    with pytest.raises(VlmError, match=r"HTTP 307 Temporary Redirect: redirects to "
                                       r"http://127.0.0.1:\d+/v1/chat/completions; use that address"):
        backend("openai", vlm_server).complete(VlmRequest("x"))
    assert len(vlm_server.requests) == 1  # the key was not carried anywhere else


@BOTH
def test_truncated_json_is_an_error_not_a_crash(vlm_server, kind):
    whole = json.dumps({"choices": [{"message": {"content": "(define"}}]}).encode()
    vlm_server.script(Raw(whole[: len(whole) // 2]))
    with pytest.raises(VlmError, match=r"the answer is not valid JSON \(cut off\?\)"):
        backend(kind, vlm_server).complete(VlmRequest("x"))
    assert len(vlm_server.requests) == 1


@BOTH
def test_wrong_content_type_is_an_error(vlm_server, kind):
    vlm_server.script(Raw(b"<html><body>502 Bad Gateway</body></html>", content_type="text/html"))
    with pytest.raises(VlmError, match=r"content type 'text/html', not JSON: <html><body>502"):
        backend(kind, vlm_server).complete(VlmRequest("x"))


def test_bytes_that_are_not_utf8_become_replacement_characters(vlm_server):
    vlm_server.script(Raw(b'{"choices": [{"message": {"content": "caf\xe9 \xff (define)"}}]}'))
    reply = backend("openai", vlm_server).complete(VlmRequest("x"))
    assert reply == "caf\ufffd \ufffd (define)"


@pytest.mark.parametrize("declared", [-1, None], ids=["content-length", "read-to-close"])
def test_huge_answers_are_refused(vlm_server, declared):
    vlm_server.script(Raw(b'{"choices": "' + b"x" * (2 * 2**20) + b'"}', content_length=declared))
    with pytest.raises(VlmError, match=r"over the limit of 1048576 bytes \(option max_response_bytes=\)"):
        backend("openai", vlm_server, max_response_bytes=str(2**20)).complete(VlmRequest("x"))
    assert len(vlm_server.requests) == 1


def test_deeply_nested_json_is_an_error_not_a_recursion_crash(vlm_server):
    vlm_server.script(Raw(b"[" * 200_000 + b"]" * 200_000))
    with pytest.raises(VlmError, match="nests JSON too deeply"):
        backend("openai", vlm_server).complete(VlmRequest("x"))


# --- the key never shows ---

@BOTH
def test_the_key_never_appears_in_errors_logs_reprs_or_recordings(vlm_server, kind, caplog, tmp_path):
    caplog.set_level(logging.DEBUG)
    vlm_server.api_key = KEY
    # a hostile server echoes the key in its error messages
    vlm_server.script(Error(500, f"upstream failed for key {KEY}"), Reply("good"),
                      Error(400, f"bad request signed {KEY}"))
    b = backend(kind, vlm_server)
    recording = tmp_path / "calls.jsonl"
    recorded = record(b, recording)
    assert recorded.complete(VlmRequest("first", PNG)) == "good"
    with pytest.raises(VlmError) as refused:
        recorded.complete(VlmRequest("second"))
    wrong = backend(kind, vlm_server, api_key=KEY[::-1])  # the server echoes the key it got
    vlm_server.api_key = KEY[::-1][:-1] + "?"
    with pytest.raises(VlmError) as echoed:
        wrong.complete(VlmRequest("third"))
    produced = [str(refused.value), repr(refused.value), str(refused.value.args),
                str(echoed.value), repr(echoed.value), str(echoed.value.args),
                caplog.text, recording.read_text(), repr(b), str(b), repr(recorded), str(vars(b))]
    assert "upstream failed for key ***" in caplog.text  # the message was logged, scrubbed
    assert "bad request signed ***" in str(refused.value)
    assert "***" in str(echoed.value)
    for text in produced:
        assert KEY not in text and KEY[::-1] not in text
    header = "authorization" if kind == "openai" else "x-goog-api-key"
    assert KEY in vlm_server.requests[0].headers[header]  # it was sent, only where it belongs
    assert all(KEY not in seen.path for seen in vlm_server.requests)


def test_secret_hides_its_value():
    secret = Secret(KEY)
    assert KEY not in repr(secret) and KEY not in str(secret) and KEY not in f"{secret}"
    assert secret.reveal() == KEY


# --- the schedule itself ---

def test_backoff_schedule_is_deterministic_and_capped():
    settings = HttpSettings(backoff_base=0.5, backoff_max=3.0)
    assert [settings.backoff(n) for n in range(5)] == [0.5, 1.0, 2.0, 3.0, 3.0]


def test_retry_after_reads_seconds_and_http_dates():
    now = datetime(2025, 1, 1, 12, 0, 0, tzinfo=timezone.utc)
    assert retry_after_seconds("2", now) == 2.0
    assert retry_after_seconds("Wed, 01 Jan 2025 12:00:30 GMT", now) == 30.0
    assert retry_after_seconds("Wed, 01 Jan 2025 11:00:00 GMT", now) == 0.0  # past: no wait
    assert retry_after_seconds("soon", now) is None and retry_after_seconds(None, now) is None
