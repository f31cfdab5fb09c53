"""The explorer used as a person would, in headless Chromium driven by Selenium: the page loads
with nothing from another host, moving the trail slider changes the plotted weave speed to the
value whipple.boundaries gives, an uploaded parameter file is read, an invalid value shows the
Python API's message beside its field, and a screenshot is saved.

Needs Debian's chromium and chromium-driver (/usr/bin/chromium, /usr/bin/chromedriver) and the
selenium package: `make test-browser` installs selenium and runs this file; without them every
test here is skipped (so `make test` does not depend on a browser), unless
BIKEGEN_REQUIRE_BROWSER=1 (as in CI, .ci/run), where a missing browser is a failure. With
BIKEGEN_SCREENSHOT=PATH the screenshot is written to PATH (the README's picture is made so),
with BIKEGEN_SCREENSHOT_LANE=PATH the one of the lane change."""

import json
import os
import pathlib
import shutil
import time
import warnings

import pytest

CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
REQUIRED = os.environ.get("BIKEGEN_REQUIRE_BROWSER") == "1"
if not (os.path.exists(CHROMEDRIVER) and os.path.exists(CHROMIUM)):
    if REQUIRED:
        raise RuntimeError(f"BIKEGEN_REQUIRE_BROWSER=1 but {CHROMIUM} or {CHROMEDRIVER} is "
                           "missing: apt-get install chromium chromium-driver")
    pytest.skip("needs Debian's chromium and chromium-driver", allow_module_level=True)
if REQUIRED:
    import selenium.webdriver as webdriver  # noqa: E402  (an ImportError fails the run)
else:
    webdriver = pytest.importorskip("selenium.webdriver")
pytest.importorskip("starlette")

from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.common.keys import Keys  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402

from bikegen import bicycles, whipple  # noqa: E402
from test_explore import server  # noqa: E402,F401  (the fixture: the explorer on 127.0.0.1)

pytestmark = [pytest.mark.browser,
              pytest.mark.filterwarnings("ignore:rear frame inertia:UserWarning")]


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    opts = Options()
    opts.binary_location = CHROMIUM
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--window-size=1600,1500",
                 f"--user-data-dir={tmp_path_factory.mktemp('chromium')}"):
        opts.add_argument(flag)
    opts.set_capability("goog:loggingPrefs", {"performance": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
    driver.set_page_load_timeout(60)
    yield driver
    driver.quit()


def _weave_shown(driver):
    """The weave speeds the page shows (the summary under the eigenvalue plot's data)."""
    text = driver.find_element(By.ID, "summary-eig").get_attribute("data-boundaries")
    return json.loads(text)["weave"] if text else None


def _wait(driver, predicate, what, timeout=30):
    return WebDriverWait(driver, timeout).until(lambda d: predicate(d), message=what)


def _requests(driver):
    urls = []
    for entry in driver.get_log("performance"):
        msg = json.loads(entry["message"])["message"]
        if msg["method"] == "Network.requestWillBeSent":
            urls.append(msg["params"]["request"]["url"])
    return urls


def test_a_person_explores_a_design(server, browser, tmp_path):  # noqa: F811
    host, port = server
    origin = f"http://{host}:{port}"
    browser.get(f"{origin}/?bike=benchmark")
    want = [x for x in whipple.boundaries(whipple.benchmark_parameters())["weave"] if x == x]
    _wait(browser, lambda d: _weave_shown(d) == want, "the benchmark's weave speed shown")
    plotted = browser.find_element(By.ID, "plot-eig").text
    assert f"weave {want[0]:.5g} m/s" in plotted                   # the plot's annotation

    # move the trail slider by keys, as a person would: the weave speed follows
    slider = browser.find_element(By.ID, "rng-c")
    slider.click()
    for _ in range(40):
        slider.send_keys(Keys.ARROW_RIGHT)
    c = float(slider.get_attribute("value"))
    assert c != whipple.benchmark_parameters()["c"]
    p = dict(whipple.benchmark_parameters(), c=c)
    moved = [x for x in whipple.boundaries(p)["weave"] if x == x]
    _wait(browser, lambda d: _weave_shown(d) == moved, f"the weave speed for c = {c}")
    assert moved != want
    assert f"p.c={c}" in browser.current_url.replace("%2E", ".")  # the state is in the link

    # the link reproduces the view
    browser.get(browser.current_url)
    _wait(browser, lambda d: _weave_shown(d) == moved, "the weave speed after reloading the link")

    # upload a parameter file
    path = bicycles.path("browser")
    browser.find_element(By.ID, "upload").send_keys(str(path))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        want = [x for x in whipple.boundaries(whipple.load_parameters(path))["weave"] if x == x]
    _wait(browser, lambda d: _weave_shown(d) == want, "the uploaded bicycle's weave speed")
    assert "BrowserBenchmark.txt" in browser.find_element(By.ID, "bike").text

    # an invalid value: the API's own message beside the field
    field = browser.find_element(By.ID, "num-mR")
    field.clear()
    field.send_keys("-1")
    try:
        whipple.parameters(dict(whipple.load_parameters(path), mR=-1.0))
    except ValueError as exc:
        message = str(exc)
    _wait(browser, lambda d: d.find_element(By.ID, "err-mR").text == message,
          "the API's message beside mR")
    assert browser.find_element(By.ID, "message").text == message
    field.clear()
    field.send_keys("3.11")
    _wait(browser, lambda d: d.find_element(By.ID, "err-mR").text == "", "the message cleared")
    _wait(browser, lambda d: "falls" in d.find_element(By.ID, "summary-release").text
          or "upright" in d.find_element(By.ID, "summary-release").text, "the release drawn")
    time.sleep(0.5)

    shot = pathlib.Path(os.environ.get("BIKEGEN_SCREENSHOT") or tmp_path / "explore.png")
    assert browser.save_screenshot(str(shot)) and shot.stat().st_size > 10_000

    # nothing was asked of another host
    urls = _requests(browser)
    assert any(u.startswith(f"{origin}/vendor/plotly.min.js") for u in urls)
    others = [u for u in urls if u.startswith(("http:", "https:", "ws:", "wss:", "ftp:"))
              and not u.startswith(origin + "/")]
    assert others == []


def _select(driver, element_id, value):
    from selenium.webdriver.support.ui import Select
    Select(driver.find_element(By.ID, element_id)).select_by_value(value)


def test_a_person_adds_a_rider_and_solves_the_lane_change(server, browser, tmp_path):  # noqa: F811
    from bikegen import riders
    host, port = server
    origin = f"http://{host}:{port}"
    browser.get(f"{origin}/?bike=browser")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        alone = [x for x in whipple.boundaries(bicycles.load("browser"))["weave"] if x == x]
        ridden = riders.bicycle_with_rider("browser", "jason-browser")
        want = [x for x in whipple.boundaries(ridden)["weave"] if x == x]
    _wait(browser, lambda d: _weave_shown(d) == alone, "the Browser's weave speed")

    # a shipped rider: the weave speed of the bicycle with its rider, the rider in the link
    _select(browser, "rider", "jason-browser")
    _wait(browser, lambda d: _weave_shown(d) == want, "the weave speed with Jason on board")
    assert "rider=jason-browser" in browser.current_url
    browser.get(browser.current_url)
    _wait(browser, lambda d: _weave_shown(d) == want, "the rider after reloading the link")
    assert browser.find_element(By.ID, "rider").get_attribute("value") == "jason-browser"

    # the lane change of the design shown: "solving", then IPOPT's result (without CasADi,
    # the panel says how to install it)
    from bikegen.explore import api
    missing = api.optimal_missing()
    if missing is not None:
        _wait(browser, lambda d: d.find_element(By.ID, "lane-message").text == missing,
              "the install message")
        assert not browser.find_element(By.ID, "lane-solve").is_enabled()
    else:
        from bikegen import optimal
        browser.find_element(By.ID, "lane-solve").click()
        _wait(browser, lambda d: "solving" in d.find_element(By.ID, "lane-message").text
              or d.find_element(By.ID, "summary-lane").get_attribute("data-result"), "solving")
        _wait(browser, lambda d: d.find_element(By.ID, "summary-lane").get_attribute(
            "data-result"), "the lane change solved", timeout=120)
        shown = json.loads(browser.find_element(By.ID, "summary-lane").get_attribute(
            "data-result"))
        r = optimal.lane_change(ridden)
        assert shown == {"cost": r.cost, "iterations": r.iterations, "status": r.status,
                         "success": r.success}
        assert browser.find_element(By.ID, "lane-message").text == ""
        time.sleep(0.5)
        shot = pathlib.Path(os.environ.get("BIKEGEN_SCREENSHOT_LANE") or tmp_path / "lane.png")
        browser.execute_script("document.getElementById('card-lane').scrollIntoView()")
        assert browser.save_screenshot(str(shot)) and shot.stat().st_size > 10_000

    # the benchmark bicycle already has a rider: the riders module's message, inline
    with pytest.raises(ValueError) as exc:
        riders.bicycle_with_rider("benchmark", "jason-browser")
    _select(browser, "bike", "benchmark")
    _wait(browser, lambda d: d.find_element(By.ID, "rider-message").text == str(exc.value),
          "the refusal of a second rider")
    _select(browser, "bike", "browser")
    _wait(browser, lambda d: _weave_shown(d) == want, "the rider back on the Browser")

    # an uploaded rider file with a mistake: the message with the file and line
    bad = tmp_path / "MineBenchmark.txt"
    bad.write_text(riders.path("jason-rigid").read_text().replace("mB = ", "mB = lots", 1))
    with pytest.raises(ValueError) as exc:
        riders.load(bad)
    browser.find_element(By.ID, "rider-upload").send_keys(str(bad))
    _wait(browser, lambda d: d.find_element(By.ID, "rider-message").text == str(exc.value)
          .replace(str(bad), bad.name), "the uploaded rider file's message")
    assert _weave_shown(browser) == want                  # the rider shown stays
