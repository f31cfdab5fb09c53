"""The explorer's web application (Starlette): the page, its scripts and styles (Plotly.js from
the installed ``plotly`` package, the rest from this package's ``static/``; nothing from another
host), and a JSON API over :mod:`bikegen.explore.api`.

    GET  /                        the page
    GET  /static/<file>           its script and style
    GET  /vendor/plotly.min.js    Plotly.js, as the installed plotly package ships it
    GET  /api/models              the linear models of the registry and their parameters
    GET  /api/bike?model=&name=   a named parameter set, with slider ranges
    POST /api/upload?model=&filename=   a parameter file's text as the body (64 KiB at most)
    GET  /api/rider?name=&bike=   a shipped rider (refused on a bicycle that has one)
    POST /api/rider-upload?filename=    a rider file's text as the body (64 KiB at most)
    POST /api/<figure>            figure = eig, map, sensitivity, geometry, release, lane; a
                                  JSON object {model, parameters, rider, ...}; {"format":
                                  "csv"} for CSV
    POST /api/file                the parameters (with the rider) as a BicycleParameters file

Bad requests get 400, 404, 413, 422 or 501 with {"error": message} (422 also "names", the
parameters the message names, and "field", 'parameters' or 'rider'; 501 an analysis whose
optional dependency is missing, saying how to install it), 503 when too many lane changes
wait. The computations run in worker threads: the lane change (a second or more) on a thread
of its own, one solve at a time, so that it never holds up the other figures.
"""

import asyncio
import collections
import concurrent.futures
import contextlib
import functools
import json
import logging
import pathlib
import threading

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.middleware import Middleware
from starlette.middleware.trustedhost import TrustedHostMiddleware
from starlette.responses import HTMLResponse, JSONResponse, PlainTextResponse, Response
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

from . import api

STATIC = pathlib.Path(__file__).resolve().parent / "static"
_log = logging.getLogger("bikegen.explore")


class _TooLarge(Exception):
    pass


class _Busy(Exception):
    pass


class SlowWork:
    """The slow figures (api.SLOW_FIGURES: the lane change): one worker thread of their own,
    one computation at a time, at most api.LIMITS["lane_queue"] queued, the one running
    included (then _Busy), and the
    last few results kept (a CSV download after a solve, or a second client asking for the
    same design, gets the same numbers without solving again)."""

    def __init__(self, keep=8):
        self.executor = concurrent.futures.ThreadPoolExecutor(1, "bikegen-explore-slow")
        self.lock = threading.Lock()
        self.waiting = 0
        self.results = collections.OrderedDict()
        self.keep = keep

    async def run(self, kind, req):
        key = json.dumps([kind, {k: v for k, v in req.items() if k != "format"}],
                         sort_keys=True)
        with self.lock:
            if key in self.results:
                self.results.move_to_end(key)
                return self.results[key]
            if self.waiting >= api.LIMITS["lane_queue"]:
                raise _Busy()
            self.waiting += 1
        try:
            loop = asyncio.get_running_loop()
            result = await loop.run_in_executor(self.executor, api.FIGURES[kind], req)
        finally:
            with self.lock:
                self.waiting -= 1
        with self.lock:
            self.results[key] = result
            while len(self.results) > self.keep:
                self.results.popitem(last=False)
        return result

    def close(self):
        self.executor.shutdown(wait=False, cancel_futures=True)


@functools.lru_cache(maxsize=None)
def plotly_js():
    """Plotly.js as the installed plotly package ships it (bytes)."""
    from plotly.offline import get_plotlyjs
    return get_plotlyjs().encode("utf-8")


async def _body(request, limit):
    """The request body, refused (413) beyond ``limit`` bytes whatever Content-Length says."""
    declared = request.headers.get("content-length")
    if declared is not None and declared.isdigit() and int(declared) > limit:
        raise _TooLarge()
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > limit:
            raise _TooLarge()
        chunks.append(chunk)
    return b"".join(chunks)


def _error(status, message, **extra):
    return JSONResponse({"error": message, **extra}, status_code=status)


async def _guarded(work):
    """Run ``work`` (a coroutine function) and answer its result (a Response, or JSON for
    anything else); the API's errors become 4xx responses."""
    try:
        result = await work()
        return result if isinstance(result, Response) else JSONResponse(result)
    except _TooLarge:
        return _error(413, f"request larger than {api.LIMITS['body_bytes']} bytes "
                           f"(uploads: {api.LIMITS['upload_bytes']} bytes)")
    except _Busy:
        return _error(503, f"busy: {api.LIMITS['lane_queue']} lane changes are waiting to "
                           "be solved; try again in a few seconds")
    except api.ParameterError as exc:
        return _error(422, str(exc), names=exc.names, field=exc.field)
    except (api.RequestError, api.UnknownModel, api.Unavailable) as exc:
        return _error(exc.status, exc.args[0] if exc.args else str(exc))
    except Exception:                                   # a bug: logged, answered briefly
        _log.exception("explore: request failed")
        return _error(500, "internal error (logged by the server)")


async def page(request):
    return HTMLResponse((STATIC / "index.html").read_text(encoding="utf-8"))


async def vendor_plotly(request):
    return Response(plotly_js(), media_type="text/javascript",
                    headers={"Cache-Control": "public, max-age=86400"})


async def models(request):
    return await _guarded(lambda: run_in_threadpool(api.catalogue))


async def bike(request):
    q = request.query_params
    return await _guarded(lambda: run_in_threadpool(api.bike, q.get("model", "whipple"),
                                                    q.get("name", "benchmark")))


async def _uploaded_text(request):
    """The body of an upload request as text (at most LIMITS["upload_bytes"], UTF-8)."""
    raw = await _body(request, api.LIMITS["upload_bytes"])
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        raise api.RequestError("upload: not a UTF-8 text file") from None


async def upload(request):
    async def work():
        text = await _uploaded_text(request)
        q = request.query_params
        return await run_in_threadpool(api.upload, q.get("model", "whipple"), text,
                                       q.get("filename", "upload"))
    return await _guarded(work)


async def rider(request):
    q = request.query_params
    return await _guarded(lambda: run_in_threadpool(api.rider, q.get("name", ""),
                                                    q.get("bike") or None))


async def rider_upload(request):
    async def work():
        text = await _uploaded_text(request)
        return await run_in_threadpool(api.rider_upload, text,
                                       request.query_params.get("filename", "upload"))
    return await _guarded(work)


async def _json_request(request):
    raw = await _body(request, api.LIMITS["body_bytes"])
    try:
        req = json.loads(raw)
    except (ValueError, UnicodeDecodeError) as exc:
        raise api.RequestError(f"request body is not valid JSON: {exc}") from None
    if not isinstance(req, dict):
        raise api.RequestError("request: expected a JSON object")
    return req


def _attachment(text, media_type, filename):
    return PlainTextResponse(text, media_type=media_type,
                             headers={"Content-Disposition": f'attachment; filename="{filename}"'})


async def figure(request):
    kind = request.path_params["kind"]

    async def work():
        if kind not in api.FIGURES:
            raise api.UnknownModel(f"no figure {kind!r}; figures: {', '.join(api.FIGURES)}")
        req = await _json_request(request)
        fmt = req.get("format", "json")
        if fmt not in ("json", "csv"):
            raise api.RequestError(f"format: 'json' or 'csv', got {fmt!r}")
        if kind in api.SLOW_FIGURES:
            result = await request.app.state.slow.run(kind, req)
        else:
            result = await run_in_threadpool(api.FIGURES[kind], req)
        if fmt == "csv":
            text = await run_in_threadpool(api.csv, kind, result)
            return _attachment(text, "text/csv", f"{req.get('model', 'whipple')}-{kind}.csv")
        return JSONResponse(result)
    return await _guarded(work)


async def parameter_file(request):
    async def work():
        req = await _json_request(request)
        text = await run_in_threadpool(api.parameter_file, req)
        name = str(req.get("name") or "Explored")
        name = "".join(ch for ch in name.title() if ch.isalnum()) or "Explored"
        return _attachment(text, "text/plain", f"{name}Benchmark.txt")
    return await _guarded(work)


def allowed_hosts(host):
    """Host headers the server answers: the loopback names when bound to loopback (a page of
    another site cannot reach it through a DNS name pointing at 127.0.0.1), any otherwise."""
    if host in ("127.0.0.1", "localhost"):
        return ["127.0.0.1", "localhost"]
    return ["*"]


def create_app(host="127.0.0.1"):
    """The Starlette application (``host``: the address it is served on, for the Host check)."""
    routes = [
        Route("/", page),
        Route("/vendor/plotly.min.js", vendor_plotly),
        Route("/api/models", models),
        Route("/api/bike", bike),
        Route("/api/upload", upload, methods=["POST"]),
        Route("/api/rider", rider),
        Route("/api/rider-upload", rider_upload, methods=["POST"]),
        Route("/api/file", parameter_file, methods=["POST"]),
        Route("/api/{kind}", figure, methods=["POST"]),
        Mount("/static", StaticFiles(directory=STATIC), name="static"),
    ]
    @contextlib.asynccontextmanager
    async def lifespan(app):
        app.state.slow = SlowWork()
        try:
            yield
        finally:
            app.state.slow.close()

    return Starlette(routes=routes, lifespan=lifespan,
                     middleware=[Middleware(TrustedHostMiddleware,
                                            allowed_hosts=allowed_hosts(host))])
