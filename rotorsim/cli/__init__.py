"""The ``rotorsim`` command: parses arguments, calls the library, prints.

It is the only place that prints.  Bad input ends with one line on stderr,
``rotorsim: error: <file>: <item>: <what>``, and exit status 2; nothing else
is written.
"""
from __future__ import annotations

import argparse
import io
import os
import signal
import sys

from ..errors import RotorsimError
from ..fmu.errors import FMUCallError
from ..units import SI
from . import (
    bearing_cmds,
    campaign_cmds,
    cosim_cmds,
    eigen_cmds,
    fmu_cmds,
    frf_cmds,
    inspect_cmds,
    modal_cmds,
    motor_cmds,
    response_cmds,
    static_cmds,
    time_cmds,
)
from .common import UsageError
from .messages import reporting
from .units_args import convert_inputs, in_units, unit_of

COMMAND_MODULES = (eigen_cmds, modal_cmds, response_cmds, frf_cmds, static_cmds, bearing_cmds, time_cmds, fmu_cmds,
                   motor_cmds, cosim_cmds, inspect_cmds, campaign_cmds)


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (no usage dump) and exit status 2."""

    def error(self, message):
        raise UsageError(message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="rotorsim", description="Rotordynamics in complex coordinates: whirl speeds, "
                     "Campbell diagrams and critical speeds by the fixed spin/whirl-ratio method.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser, metavar="COMMAND")
    for module in COMMAND_MODULES:
        module.register(sub)
    for command in (parser, *sub.choices.values()):   # before or after the command's name
        command.add_argument("-q", "--quiet", action="store_true", default=argparse.SUPPRESS,
                             help="no warnings or notes on stderr (errors still show)")
    return parser


def _terminate(signum, frame):
    raise KeyboardInterrupt   # SIGTERM ends a run as Ctrl-C does: output files are finalized


def _silence_stdout() -> None:
    """Point stdout at /dev/null, so that Python's final flush into the closed pipe fails no more."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, io.UnsupportedOperation):   # stdout without a descriptor (a test's capture)
        pass


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    previous = signal.signal(signal.SIGTERM, _terminate)
    unit = SI
    try:
        args = parser.parse_args(argv)
        unit = unit_of(args)
        convert_inputs(args)
        with reporting(getattr(args, "quiet", False), unit) as args.messages:
            status = args.run(args) or 0
        sys.stdout.flush()   # here, so that a closed pipe is met inside this try, not at exit
        return status
    except FMUCallError as err:   # the FMU failed while running: not the user's input
        print(f"rotorsim: error: {err}", file=sys.stderr)
        return 1
    except RotorsimError as err:     # the library writes speeds in rad/s: shown in the command's --units
        print(f"rotorsim: error: {in_units(str(err), unit)}", file=sys.stderr)
        return 2
    except BrokenPipeError:   # stdout closed early (| head): what was written is what was asked for
        _silence_stdout()
        return 0
    except OSError as err:   # a file that cannot be written (full disk, permissions)
        name = f"{err.filename}: " if err.filename else ""
        print(f"rotorsim: error: {name}{err.strerror or err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("rotorsim: interrupted", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
