"""The design explorer: a local web page that redraws a bicycle's stability as its parameters
move (``bikegen explore``; needs the ``explore`` extra: ``pip install 'bikegen[explore]'``).

The page (``static/``) draws with Plotly.js served from the installed ``plotly`` package, so it
works offline; :mod:`bikegen.explore.app` is the Starlette application, run by uvicorn, and
:mod:`bikegen.explore.api` computes every figure through bikegen's public API.
"""

import signal
import socket
import sys
import threading

#: The address served unless ``--host`` says otherwise: this machine only.
DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8050
HELP = "the design explorer in the browser (needs: pip install 'bikegen[explore]')"


def add_arguments(parser):
    """The ``bikegen explore`` options, on an argparse (sub)parser."""
    parser.add_argument("--port", type=int, default=DEFAULT_PORT,
                        help=f"TCP port (default {DEFAULT_PORT}; 0: any free port)")
    parser.add_argument("--host", default=DEFAULT_HOST,
                        help=f"address to listen on (default {DEFAULT_HOST}, this machine only)")
    parser.add_argument("--no-browser", action="store_true",
                        help="do not open a browser (default: open the page in one)")


def _missing():
    """Names of the explore extra's modules that are not installed."""
    import importlib.util
    return [m for m in ("starlette", "uvicorn", "plotly") if importlib.util.find_spec(m) is None]


def bind(host, port):
    """A listening TCP socket on (host, port); ValueError with a one-line reason otherwise."""
    if not 0 <= port <= 65535:
        raise ValueError(f"--port must be between 0 and 65535, got {port}")
    try:
        info = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)[0]
    except socket.gaierror as exc:
        raise ValueError(f"--host {host!r}: {exc.strerror}") from None
    # proto IPPROTO_TCP: asyncio then sets TCP_NODELAY on the accepted connections (without
    # it, Nagle's algorithm and delayed ACKs add 40 ms to every small response)
    sock = socket.socket(info[0], socket.SOCK_STREAM, info[2] or socket.IPPROTO_TCP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind(info[4])
    except OSError as exc:
        sock.close()
        raise ValueError(f"cannot listen on {host}:{port}: {exc.strerror}"
                         + (" (choose another --port)" if port else "")) from None
    sock.listen(128)
    return sock


def url_of(sock):
    host, port = sock.getsockname()[:2]
    return f"http://{f'[{host}]' if ':' in host else host}:{port}/"


def serve(host=DEFAULT_HOST, port=DEFAULT_PORT, open_browser=True, ready=None):
    """Serve the explorer until Ctrl-C or SIGTERM (uvicorn stops cleanly on both). ``ready``:
    called with the page's URL once the socket listens."""
    missing = _missing()
    if missing:
        raise ValueError(f"bikegen explore needs {', '.join(missing)}: "
                         "pip install 'bikegen[explore]'")
    import uvicorn
    from .app import create_app
    sock = bind(host, port)
    url = url_of(sock)
    config = uvicorn.Config(create_app(host), log_level="warning", timeout_graceful_shutdown=5)
    server = uvicorn.Server(config)
    print(f"bikegen explore: {url} (Ctrl-C to stop)", flush=True)
    if ready is not None:
        ready(url)
    if open_browser:
        import webbrowser
        threading.Timer(0.5, webbrowser.open, [url]).start()
    # uvicorn shuts down gracefully on SIGINT and SIGTERM, then re-raises the signal to the
    # handlers it found: these end serve() normally instead of a traceback or a kill
    previous = _stop_on_signals() if threading.current_thread() is threading.main_thread() \
        else {}
    try:
        server.run(sockets=[sock])
    except _Stopped:
        pass
    finally:
        sock.close()
        for sig, handler in previous.items():
            signal.signal(sig, handler)


class _Stopped(Exception):
    pass


def _stop_on_signals():
    def stop(sig, frame):
        raise _Stopped()
    return {sig: signal.signal(sig, stop) for sig in (signal.SIGINT, signal.SIGTERM)}


def command(args):
    """``bikegen explore``: the command line's entry point."""
    serve(args.host, args.port, open_browser=not args.no_browser)
    print("bikegen explore: stopped", file=sys.stderr)
