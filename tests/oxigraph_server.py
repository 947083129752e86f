"""A real Oxigraph SPARQL server for the tests, one per session.

``oxigraph_server`` starts ``oxigraph serve --location <tmp> --bind
127.0.0.1:<free port>`` (the ``oxigraph`` package on PyPI ships the
binary), waits until it answers a query, yields its base URL
(``http://127.0.0.1:PORT``; queries at ``/query``, updates at ``/update``)
and stops it at the end (terminate, wait, kill).  ``clean_endpoint`` gives
a test that server emptied (``DROP ALL``) and yields its query URL.

Without the binary the tests fail under CI (``CI`` set), where it must be
installed, and are skipped elsewhere.  ``OWL2PDDL_OXIGRAPH`` names another
binary.
"""
from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path
from typing import Iterator, Optional

import pytest

REQUIREMENT = "oxigraph>=0.5,<0.6"
START_TIMEOUT = 20.0


def oxigraph_binary() -> Optional[str]:
    """The ``oxigraph`` command: ``$OWL2PDDL_OXIGRAPH``, beside this Python
    (a virtual environment not on PATH), or on PATH."""
    named = os.environ.get("OWL2PDDL_OXIGRAPH")
    if named:
        return shutil.which(named)
    beside = Path(sys.executable).parent / "oxigraph"
    if beside.is_file() and os.access(beside, os.X_OK):
        return str(beside)
    return shutil.which("oxigraph")


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def post(url: str, text: str, content_type: str, accept: str = "*/*") -> bytes:
    request = urllib.request.Request(url, data=text.encode("utf-8"), method="POST",
                                     headers={"Content-Type": content_type, "Accept": accept})
    with urllib.request.urlopen(request, timeout=10) as response:
        return response.read()


def _answers(base: str) -> bool:
    try:
        post(f"{base}/query", "ASK {}", "application/sparql-query")
        return True
    except (urllib.error.URLError, OSError):
        return False


def _stop(process: subprocess.Popen) -> None:
    if process.poll() is None:
        process.terminate()
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait(timeout=10)


def _start(binary: str, location: Path, log: Path) -> tuple[subprocess.Popen, str]:
    """A started server and its base URL; a port taken between choosing
    and binding it is retried."""
    for _ in range(3):
        port = free_port()
        base = f"http://127.0.0.1:{port}"
        with open(log, "ab") as out:
            process = subprocess.Popen(
                [binary, "serve", "--location", str(location), "--bind", f"127.0.0.1:{port}"],
                stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        deadline = time.monotonic() + START_TIMEOUT
        while time.monotonic() < deadline and process.poll() is None:
            if _answers(base):
                return process, base
            time.sleep(0.05)
        _stop(process)
    raise RuntimeError(f"oxigraph did not start; its log:\n{log.read_text(errors='replace')}")


@pytest.fixture(scope="session")
def oxigraph_server(tmp_path_factory) -> Iterator[str]:
    binary = oxigraph_binary()
    if binary is None:
        message = (f"the oxigraph server binary is not installed "
                   f"(pip install '{REQUIREMENT}', or set OWL2PDDL_OXIGRAPH)")
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    root = tmp_path_factory.mktemp("oxigraph")
    process, base = _start(binary, root / "store", root / "server.log")
    try:
        yield base
    finally:
        _stop(process)


@pytest.fixture
def clean_endpoint(oxigraph_server) -> str:
    """The session's server with nothing in it: its query URL."""
    post(f"{oxigraph_server}/update", "DROP ALL", "application/sparql-update")
    return f"{oxigraph_server}/query"
