"""Headless Chromium for the tests that open a page as a user would (a replay, a run report).

``browser_probe(page, script)`` opens a copy of ``page`` beside it (so relative links resolve)
with ``script`` added: the body of a JavaScript function run two seconds after the page has
loaded (in Chromium's virtual time), whose JSON result is written into the DOM and read back
with ``--dump-dom``. The tests are skipped only where Chromium is absent and the environment
variable DQDRAKE_REQUIRE_BROWSER is unset; CI (.ci/run) installs Chromium and sets it, so
there a missing browser fails the tests instead.
"""

import html
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

PROBE = """<script>
window.addEventListener("load", () => setTimeout(() => {
  let result;
  try { result = (() => { SCRIPT })(); } catch (error) { result = {error: String(error)}; }
  const pre = document.createElement("pre");
  pre.id = "dqdrake-probe";
  pre.textContent = JSON.stringify(result);
  document.body.appendChild(pre);
}, 2000));
</script>
"""


def chromium() -> str | None:
    names = ("chromium", "chromium-browser", "google-chrome")
    return next((shutil.which(n) for n in names if shutil.which(n)), None)


@pytest.fixture
def browser_probe():
    browser = chromium()
    if browser is None:
        if os.environ.get("DQDRAKE_REQUIRE_BROWSER"):
            pytest.fail("DQDRAKE_REQUIRE_BROWSER is set but no Chromium is on the PATH")
        pytest.skip("no Chromium on this machine (.ci/run installs it)")

    def probe(page: Path, script: str) -> object:
        text = page.read_text(encoding="utf-8")
        assert "</body>" in text, page
        copy = page.with_name(f"probe_{page.name}")
        copy.write_text(
            text.replace("</body>", PROBE.replace("SCRIPT", script) + "</body>"), encoding="utf-8"
        )
        run = subprocess.run(
            [browser, "--headless", "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader",
             "--enable-unsafe-swiftshader", "--window-size=800,600",
             "--virtual-time-budget=10000", "--dump-dom", copy.as_uri()],
            capture_output=True, text=True, timeout=180, check=True,
        )  # fmt: skip
        found = re.search(r'<pre id="dqdrake-probe">(.*?)</pre>', run.stdout, re.S)
        assert found, f"the probe did not run; Chromium said: {run.stderr[-2000:]}"
        return json.loads(html.unescape(found.group(1)))

    return probe
