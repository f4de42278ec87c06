"""``afsmc-pin viz``: replay a logged run in meshcat, or export it as one HTML file."""

from __future__ import annotations

import argparse
import signal
import socket
import sys
import time
from pathlib import Path
from typing import Any

from afsmc_pin.commands.common import output_path, positive_number
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.viz.frames import DEFAULT_FPS, MAX_FRAMES

DESCRIPTION = f"""\
Replay a run directory written by 'afsmc-pin run' (log.npz and config.yaml) in meshcat: the
robot with its URDF visuals (meshes included), the contact surface, an arrow of the contact
force scaled with |F|, the desired (green) and actual (red) task-frame paths, and a marker at
the desired position, time-synced with the log. Without --html a local meshcat server is
started and its URL printed; it serves until Ctrl-C (or --hold seconds).

Frames: the log holds one row per control step (5000 per simulated second for the paper's
0.2 ms period); the replay keeps the row nearest to every 1/FPS s of simulated time plus the
last row, so a 10 s run at the default {DEFAULT_FPS:g} FPS has 301 frames. A replay holds at
most {MAX_FRAMES} frames: runs longer than {(MAX_FRAMES - 1) / DEFAULT_FPS:g} s get a lower
frame rate.

Size: an export holds meshcat's viewer script (0.85 MB), the robot's meshes (about 14 MB
for the panda, none for the paper's arm, drawn with primitives) and about 2 kB per frame:
a 10 s run exports to 1.4 MB (paper's arm) or 15.7 MB (panda), and no run to more than
about 7 MB beyond its meshes. Lower --fps for a smaller file.
"""


def speed_argument(text: str) -> float | None:
    """A playback speed: a number > 0 [simulated s per s], or ``max`` (None: no pacing)."""
    if text.strip().lower() == "max":
        return None
    try:
        return positive_number(text)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(
            f"invalid value '{text}': give a number > 0 (1 = real time) or 'max'"
        ) from None


def listen_host(text: str) -> str:
    """An address the meshcat web server can listen on, checked before it starts.

    ``''`` (every interface, silently) and names or numbers this machine cannot bind
    (``999.1.1.1``; meshcat would try port after port forever) are refused.
    """
    if not text.strip():
        raise argparse.ArgumentTypeError(
            "is empty: give an address such as 127.0.0.1 (this machine only) or 0.0.0.0 "
            "(every interface: the network sees the viewer)"
        )
    try:
        family, kind, _, _, address = socket.getaddrinfo(
            text, 0, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE
        )[0]
        with socket.socket(family, kind) as probe:
            probe.bind(address)
    except (OSError, UnicodeError) as error:
        reason = getattr(error, "strerror", None) or str(error)
        raise argparse.ArgumentTypeError(
            f"cannot listen on '{text}' ({reason}): give an address of this machine such as "
            "127.0.0.1 or 0.0.0.0"
        ) from None
    return text


def add_host_argument(parser: argparse.ArgumentParser, flag: str) -> None:
    """``--host ADDR``: address the meshcat web server listens on (default 127.0.0.1)."""
    parser.add_argument(
        flag,
        type=listen_host,
        default="127.0.0.1",
        metavar="ADDR",
        help="address the meshcat server listens on (default 127.0.0.1: this machine only; "
        "0.0.0.0 exposes the viewer to the network)",
    )


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``viz``."""
    parser = subparsers.add_parser(
        "viz",
        help="replay a run in meshcat, or export it as a self-contained HTML file",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a run directory")
    parser.add_argument(
        "--html",
        type=output_path,
        default=None,
        metavar="FILE",
        help="write one self-contained animated HTML file (plays offline) instead of serving",
    )
    parser.add_argument(
        "--speed",
        type=positive_number,
        default=1.0,
        metavar="X",
        help="playback speed, simulated seconds per second (default 1: real time)",
    )
    parser.add_argument(
        "--fps",
        type=positive_number,
        default=DEFAULT_FPS,
        help=f"frames per simulated second (default {DEFAULT_FPS:g}; see Frames above)",
    )
    add_host_argument(parser, "--host")
    parser.add_argument(
        "--no-meshes",
        action="store_true",
        help="draw the robot without its URDF meshes (joints as spheres, links as rods): "
        "for meshes that are missing or that meshcat cannot draw",
    )
    parser.add_argument(
        "--trust-plugins",
        action="store_true",
        help="allow the run's config.yaml to import the 'package.module:Class' plugins it "
        "names (this runs their code: only for run directories you trust)",
    )
    parser.add_argument(
        "--hold",
        type=positive_number,
        default=None,
        metavar="S",
        help="serve for S seconds, then exit (default: until Ctrl-C)",
    )
    return parser


def main(args: argparse.Namespace) -> int:
    """Export or serve the replay."""
    from afsmc_pin.viz.meshcat_server import meshcat_viewer
    from afsmc_pin.viz.replay import show_run
    from afsmc_pin.viz.run_data import load_run

    if args.html is not None and args.hold is not None:
        raise ConfigError("--hold", "only applies when serving; with --html nothing is served")
    if args.html is not None:
        return _export(args)
    run = load_run(args.run_dir, trust_plugins=args.trust_plugins)
    # A terminated server command stops its meshcat server too (the finally blocks run).
    signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))
    with meshcat_viewer(args.host) as viewer:
        replay = show_run(viewer, run, args.fps, args.speed, meshes=not args.no_meshes)
        print(
            f"replay of {args.run_dir} at {viewer.url()} ({len(replay.frames.indices)} frames, "
            f"{replay.clip_duration:g} s of playback; meshcat's Animations panel replays)",
            flush=True,
        )
        try:
            if args.hold is None:
                print("Ctrl-C stops the server", flush=True)
                while True:
                    time.sleep(3600)
            time.sleep(args.hold)
        except KeyboardInterrupt:
            print("viewer stopped")
    return 0


def _export(args: argparse.Namespace) -> int:
    """``--html FILE``: the replay as one file, written atomically into a locked directory."""
    from afsmc_pin.output_files import locked_output_dir
    from afsmc_pin.viz.html_export import export_html
    from afsmc_pin.viz.run_data import load_run

    if args.html.is_dir():
        raise ConfigError(
            "--html", f"'{args.html}' is a directory: give a file such as replay.html"
        )
    run = load_run(args.run_dir, trust_plugins=args.trust_plugins)
    with locked_output_dir(args.html.parent, "--html"):
        export = export_html(run, args.html, args.fps, args.speed, meshes=not args.no_meshes)
    frames = export.replay.frames
    print(
        f"wrote {export.path} ({export.size_bytes / 1e6:.1f} MB): {len(frames.indices)} "
        f"frames at {frames.fps:g} per simulated second, "
        f"{export.replay.clip_duration:g} s of playback"
    )
    return 0
