"""scripts/launch: starts the processes of a launch file, logs and supervises the run.

    scripts/launch LAUNCH.yaml [--duration S] [--out DIR] [--speed X]

See docs/launch.md. The pieces: file (the launch-file format, validation,
substitution), process (one supervised process), rates (channel rates), console
(terminal output). This module wires them into one select() loop:
process pipes, the LCM socket and a signal wake-up pipe, no threads.
"""
import argparse
import datetime
import json
import os
import pathlib
import selectors
import shlex
import shutil
import signal
import sys
import time

from . import file as launch_file
from .console import Console
from .process import ManagedProcess, describe_exit
from .rates import SELF_TEST_CHANNEL, LcmListener, LcmUrlError, RateCounter

LOGGER_NAME = "logger"
LOG_FILE = "run.lcmlog"
TICK = 0.1                # loop period when nothing happens, s
TTY_STATUS_PERIOD = 0.5   # redraw of the in-place status line, s
LOGGER_READY_TIMEOUT = 3.0


DEFAULT_LCM_URL = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"


def parse_args(argv):
    parser = argparse.ArgumentParser(
        prog="scripts/launch",
        description="Start every process of a launch file plus a logger, supervise "
                    "them (restart, stop) and keep the run's logs in one folder.")
    parser.add_argument("launch_file", type=pathlib.Path, help="the launch YAML file")
    parser.add_argument("--duration", type=float, metavar="S",
                        help="stop after S wall-clock seconds (0: run until stopped; "
                             "default: the file's defaults.duration)")
    parser.add_argument("--out", type=pathlib.Path, metavar="DIR",
                        help="run folder (default: runs/<date-time>/ under the project)")
    parser.add_argument("--speed", type=float, metavar="X",
                        help="speed factor, passed to processes as ${speed} "
                             "(default: the file's defaults.speed)")
    parser.add_argument("--grace-period", type=float, metavar="S",
                        help="seconds between SIGINT and SIGKILL at stop "
                             "(default: the file's defaults.grace_period)")
    parser.add_argument("--lcm-url", metavar="URL",
                        help="LCM URL for every process, the logger and the launcher "
                             "(sets LCM_DEFAULT_URL)")
    parser.add_argument("--args", action="append", default=[], metavar="NAME=ARGS",
                        help="extra arguments appended to process NAME's command "
                             "(shell-quoted, repeatable)")
    parser.add_argument("--host", metavar="NAME",
                        help="multi-host run: start the processes with host: NAME (and those "
                             "without a host: key) only")
    parser.add_argument("--only", metavar="NAME,...", type=_names, default=[],
                        help="start only these processes (comma-separated)")
    parser.add_argument("--skip", metavar="NAME,...", type=_names, default=[],
                        help="do not start these processes (comma-separated)")
    parser.add_argument("--no-logger", action="store_true",
                        help="no logger here (another host's launcher logs the run)")
    parser.add_argument("--logger", choices=("kfloc", "lcm"), default="kfloc",
                        help="kfloc-logger (default), or the lcm wheel's lcm-logger, which "
                             "drops messages silently when it falls 30 behind (docs/launch.md)")
    parser.add_argument("--status-interval", type=float, default=5.0, metavar="S",
                        help="period of the status line when the output is not a "
                             "terminal (default 5)")
    args = parser.parse_args(argv)
    for name, value in (("--duration", args.duration), ("--grace-period", args.grace_period),
                        ("--status-interval", args.status_interval)):
        if value is not None and not (0 <= value < float("inf")):
            parser.error(f"{name} must be a finite number >= 0")
    if args.speed is not None and not (0 < args.speed < float("inf")):
        parser.error("--speed must be a finite number > 0")
    extra = {}
    for item in args.args:
        name, sep, rest = item.partition("=")
        if not sep or not name:
            parser.error(f"--args wants NAME=ARGS, got {item!r}")
        extra.setdefault(name, []).extend(shlex.split(rest))
    args.extra = extra
    return args


def _names(text):
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise argparse.ArgumentTypeError("wants NAME[,NAME...]")
    return names


def project_root():
    return pathlib.Path(os.environ.get("KFLOC_ROOT") or pathlib.Path(__file__).resolve().parents[3])


def default_out_dir(root):
    base = root / "runs" / datetime.datetime.now().strftime("%Y-%m-%d_%H-%M-%S")
    out, n = base, 1
    while out.exists():
        n += 1
        out = base.with_name(f"{base.name}-{n}")
    return out


def find_lcm_logger():
    """The wheel's lcm-logger binary itself: the .venv/bin/lcm-logger entry point is a
    Python wrapper that returns on Ctrl-C without waiting for the logger it started,
    so stopping through it would not tell when the log is complete."""
    try:
        import lcm
        candidate = pathlib.Path(lcm.LCM_BIN_DIR) / "lcm-logger"
        if candidate.is_file():
            return str(candidate.resolve())
    except ImportError:
        pass
    found = shutil.which("lcm-logger")
    if not found:
        raise launch_file.LaunchFileError("lcm-logger", None, None,
                                          "not found (run scripts/setup: it comes with the lcm wheel)")
    return found


def logger_argv(kind, build, log_path):
    """The logger's command: kfloc-logger from build/bin (or PATH), or lcm-logger. Both skip
    LCM_SELF_TEST, the message every new UDP LCM instance sends to itself."""
    if kind == "lcm":
        return [find_lcm_logger(), "--flush-interval=100", "--invert-channels",
                f"--channel={SELF_TEST_CHANNEL}", "-f", str(log_path)]
    exe = launch_file.resolve_executable("kfloc-logger", str(build / "bin"),
                                         os.environ.get("PATH", os.defpath))
    if exe is None:
        raise launch_file.LaunchFileError("kfloc-logger", None, None,
                                          f"not found in {build / 'bin'} or PATH (build the project)")
    return [exe, "--skip", SELF_TEST_CHANNEL, "--flush-interval", "0.1", str(log_path)]


class Run:
    """Everything a run needs, decided before anything starts (so errors come first)."""

    def __init__(self, args):
        self.root = project_root()
        self.build = pathlib.Path(os.environ.get("KFLOC_BUILD") or self.root / "build")
        self.path = args.launch_file
        defaults = launch_file.read_defaults(self.path)
        self.speed = args.speed if args.speed is not None else defaults.speed
        self.duration = args.duration if args.duration is not None else defaults.duration
        self.grace = args.grace_period if args.grace_period is not None else defaults.grace_period
        self.status_interval = args.status_interval
        self.out = (args.out or default_out_dir(self.root)).resolve()
        if (self.out / "launch.json").exists():
            raise launch_file.LaunchFileError(self.out, None, None,
                                              "already holds a run (launch.json); choose another --out")
        variables = {
            "speed": launch_file.format_number(self.speed),
            "duration": launch_file.format_number(self.duration),
            "out": str(self.out),
            "config_dir": str(launch_file.config_dir_of(self.path)),
            "root": str(self.root),
            "python": sys.executable,
        }
        self.spec = launch_file.load(self.path, variables, args.extra)
        self.host = args.host
        self.spec.processes = launch_file.select(self.spec, args.host, args.only, args.skip)
        self.with_logger = not args.no_logger

        base_env = dict(os.environ)
        base_env.update(self.spec.environment)
        if args.lcm_url:
            base_env["LCM_DEFAULT_URL"] = args.lcm_url
        # The logger and the Python processes get kfloc's default too (lcm_io.hpp): LCM's
        # own with a 4 MiB receive buffer, so that a busy moment loses no packet.
        base_env.setdefault("LCM_DEFAULT_URL", DEFAULT_LCM_URL)
        # Python processes would otherwise buffer a pipe's output for kilobytes.
        base_env.setdefault("PYTHONUNBUFFERED", "1")
        self.lcm_url = base_env.get("LCM_DEFAULT_URL")
        self.logger_env = base_env
        self.logger_argv = (logger_argv(args.logger, self.build, self.out / LOG_FILE)
                            if self.with_logger else None)

        self.processes = []
        for p in self.spec.processes:
            env = dict(base_env)
            env.update(p.environment)
            exe = launch_file.resolve_executable(p.command[0], str(self.build / "bin"),
                                                 env.get("PATH", os.defpath))
            if exe is None:
                raise launch_file.LaunchFileError(
                    f"{self.path}:{p.line}", None, f"processes ({p.name}).command[0]",
                    f"'{p.command[0]}' not found in {self.build / 'bin'} or PATH")
            self.processes.append((p, [exe] + p.command[1:], env))


class Launcher:
    def __init__(self, run, console=None):
        self.run = run
        self.console = console or Console()
        run.out.mkdir(parents=True, exist_ok=True)
        self.launch_log = open(run.out / "launch.log", "a")
        names = ([LOGGER_NAME] if run.with_logger else []) + [p.name for p, _, _ in run.processes]
        self.console.register(names)
        self.rates = RateCounter()
        self.stop_reason = None
        self.stop_signals = 0
        self.pending_signal = None
        self.logger_stopping = False
        self.logger_lost = False  # exited on its own: whatever its code, the log is cut

        def make(name, argv, env, **policy):
            return ManagedProcess(name, argv, env, str(run.out / f"{name}.log"),
                                  on_line=self.console.line, on_event=self.say, **policy)

        self.logger = None
        if run.with_logger:
            self.logger = make(LOGGER_NAME, run.logger_argv, run.logger_env, required=True)
            # Its periodic summary stays in logger.log; the status line has the rates.
            self.logger.on_line = lambda name, line: (
                None if not line.strip() or line.startswith("Summary:") or "summary:" in line
                else self.console.line(name, line))
        self.procs = [make(p.name, argv, env, required=p.required, restart=p.restart,
                           max_restarts=p.max_restarts, restart_delay=p.restart_delay,
                           ends_run=p.ends_run, heartbeat_channel=p.heartbeat_channel,
                           heartbeat_timeout=p.heartbeat_timeout)
                      for p, argv, env in run.processes]

    def supervised(self):
        return self.procs + ([self.logger] if self.logger is not None else [])

    # --- messages -------------------------------------------------------------------

    def say(self, name, message=None):
        """A launcher message about process `name` (or about the run)."""
        text = message if message is not None else name
        if message is not None:
            text = f"{name}: {message}"
        self.console.line("launch", text)
        self.launch_log.write(f"{time.strftime('%H:%M:%S')} {text}\n")
        self.launch_log.flush()

    def status_text(self, now):
        procs = self.supervised()
        up = sum(p.up for p in procs)
        restarts = sum(p.restarts for p in procs)
        elapsed = now - self.t0
        clock = (f"{elapsed:.1f}/{self.run.duration:g} s" if self.run.duration
                 else f"{elapsed:.1f} s")
        rates = sorted(self.rates.rates().items(), key=lambda kv: (-kv[1], kv[0]))
        total = sum(r for _, r in rates)
        # "missed", not "lost": the count is of the launcher's own subscription, which falls
        # behind on a loaded computer while the logger's (a process of its own) keeps up.
        missed = self.rates.gaps.lost
        channels = " ".join(f"{ch} {_rate(r)}" + (f" (missed {missed[ch]})" if missed[ch] else "")
                            for ch, r in rates if r > 0)
        state = "stopping  " if self.stop_reason else ""
        host = f"host {self.run.host}  " if self.run.host else ""
        return (f"{host}{state}{clock}  up {up}/{len(procs)}  restarts {restarts}  "
                f"{_rate(total)} msg/s  monitor missed {sum(missed.values())}  {channels}").rstrip()

    # --- the run ----------------------------------------------------------------------

    def execute(self):
        self.say(f"run folder {self.run.out}")
        self.say(f"LCM URL {self.run.lcm_url or 'default (LCM_DEFAULT_URL unset)'}; "
                 f"speed {self.run.speed:g}"
                 + (f"; duration {self.run.duration:g} s" if self.run.duration else ""))
        self.say(("host " + self.run.host + ": " if self.run.host else "") + "starting "
                 + ", ".join(p.name for p in self.procs)
                 + ("" if self.logger is not None else " (no logger here)"))
        self.started_at = datetime.datetime.now().astimezone()
        self.t0 = time.monotonic()
        wake_r, wake_w = os.pipe()
        os.set_blocking(wake_r, False)
        os.set_blocking(wake_w, False)
        previous = {s: signal.signal(s, self._on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
        old_wakeup = signal.set_wakeup_fd(wake_w)
        try:
            self.listener = LcmListener(self.run.lcm_url, self.rates)
            if self.logger is not None:
                self._start_logger()
            self._loop(wake_r)
        finally:
            # Only reached with processes up when something went wrong in the loop.
            for p in self.supervised():
                if p.up:
                    p.kill_group()
            signal.set_wakeup_fd(old_wakeup)
            for s, handler in previous.items():
                signal.signal(s, handler)
            os.close(wake_r)
            os.close(wake_w)
            self.console.clear_status()
            for p in self.supervised():
                p.close()
        return self._finish()

    def _on_signal(self, signum, frame):
        self.stop_signals += 1
        self.pending_signal = signal.Signals(signum).name

    def _start_logger(self):
        # Start the others only once the logger listens, or their first messages are lost.
        log_path = self.run.out / LOG_FILE
        self.logger.start()
        deadline = time.monotonic() + LOGGER_READY_TIMEOUT
        while not log_path.exists() and time.monotonic() < deadline and self.logger.up:
            time.sleep(0.01)
            self.logger.poll(time.monotonic())
        time.sleep(0.05)  # it opens the file just before subscribing

    def _loop(self, wake_r):
        selector = selectors.DefaultSelector()
        selector.register(wake_r, selectors.EVENT_READ, "wake")
        selector.register(self.listener.fileno(), selectors.EVENT_READ, "lcm")
        registered = {}
        handled_signals = 0
        next_sample = next_status = self.t0 + TTY_STATUS_PERIOD
        status_period = TTY_STATUS_PERIOD if self.console.tty else self.run.status_interval
        while True:
            now = time.monotonic()
            # Signals: the first one stops the run, a second one kills what is left.
            if self.stop_signals > handled_signals:
                handled_signals = self.stop_signals
                if self.stop_reason is None:
                    self._begin_stop(f"{self.pending_signal} received", now)
                else:
                    self.say(f"{self.pending_signal} again: SIGKILL to what is still running")
                    for p in self.supervised():
                        p.kill_now()
            if self.run.duration and self.stop_reason is None and now - self.t0 >= self.run.duration:
                self._begin_stop(f"duration of {self.run.duration:g} s over", now)

            for p in self.supervised():
                if p.poll(now):
                    self._on_exit(p, now)
            for p in self.procs:
                if p.hung(now, self.rates.last_seen.get(p.heartbeat_channel)):
                    self.say(p.name, f"no {p.heartbeat_channel} for more than "
                                     f"{p.heartbeat_timeout:g} s: hung, killed")
                    p.kill_hung()
            if self.stop_reason is None and self.logger is not None and self.logger.finished:
                self.logger_lost = True
                self._begin_stop("the logger exited: the log is incomplete", now)
            if self.stop_reason is None and all(p.finished for p in self.procs):
                self._begin_stop("every process has exited", now)
            if self.stop_reason is not None:
                if self.logger is None:
                    if all(p.finished for p in self.procs):
                        break
                elif not self.logger_stopping and all(p.finished for p in self.procs):
                    # Last, so that the log holds everything the others sent while stopping.
                    self.logger_stopping = True
                    self.logger.request_stop(self.run.grace, now)
                if self.logger is not None and self.logger.finished:
                    break

            # Pipes come and go with (re)starts.
            for p in self.supervised():
                fd = p.fileno()
                if registered.get(p.name) != fd:
                    if registered.get(p.name) is not None:
                        selector.unregister(registered[p.name])
                    if fd is not None:
                        selector.register(fd, selectors.EVENT_READ, p)
                    registered[p.name] = fd

            # Rates are sampled at the terminal's redraw period even when the plain
            # status line is printed less often, so the window stays a few seconds.
            if now >= next_sample:
                self.rates.sample(now)
                next_sample = now + TTY_STATUS_PERIOD
            if status_period > 0 and now >= next_status:
                self.console.status(self.status_text(now))
                next_status = now + status_period

            for key, _ in selector.select(timeout=TICK):
                if key.data == "wake":
                    try:
                        os.read(wake_r, 512)
                    except BlockingIOError:
                        pass
                elif key.data == "lcm":
                    self.listener.handle()
                else:
                    key.data.read_output()
        selector.close()
        self.listener.close()

    def _on_exit(self, p, now):
        if not p.finished or self.stop_reason is not None:
            return
        if p.config_error:
            self._begin_stop(f"{p.name}: configuration error", now)
        elif p.ends_run and not p.failed:
            self._begin_stop(f"{p.name} finished (ends_run)", now)
        elif p.required and p.failed:
            self._begin_stop(f"required process {p.name} failed", now)

    def _begin_stop(self, reason, now):
        self.stop_reason = reason
        self.say(f"stopping: {reason}")
        for p in self.procs:
            p.request_stop(self.run.grace, now)

    def _finish(self):
        wall = time.monotonic() - self.t0
        procs = self.supervised()
        failed = [p.name for p in procs if p.config_error or
                  (p.required and (p.failed or (p is self.logger and self.logger_lost)))]
        code = 1 if failed else 0
        for p in procs:
            exits = ", ".join(describe_exit(c) for c in p.exit_codes) or "never ran"
            flags = [f for f, on in (("FAILED", p.name in failed), ("killed", p.killed),
                                     ("gave up", p.gave_up),
                                     ("configuration error", p.config_error)) if on]
            self.say(f"{p.name}: exits {exits}; restarts {p.restarts}"
                     + (f"; {', '.join(flags)}" if flags else ""))
        summary = {
            "launch_file": str(pathlib.Path(self.run.path).resolve()),
            "out": str(self.run.out),
            "started": self.started_at.isoformat(timespec="seconds"),
            "duration_s": round(wall, 3),
            "requested_duration_s": self.run.duration,
            "speed": self.run.speed,
            "grace_period_s": self.run.grace,
            "lcm_url": self.run.lcm_url,
            "host": self.run.host,
            "log": LOG_FILE if self.logger is not None else None,
            "stop_reason": self.stop_reason,
            "exit_code": code,
            "failed": failed,
            "processes": [p.summary() for p in procs],
            "messages": dict(sorted(self.rates.counts.items())),
            "lost": dict(sorted(self.rates.gaps.lost.items())),
        }
        (self.run.out / "launch.json").write_text(json.dumps(summary, indent=2) + "\n")
        lost = sum(self.rates.gaps.lost.values())
        self.say(f"{'FAILED: ' + ', '.join(failed) if failed else 'done'} after {wall:.1f} s; "
                 f"{self.rates.total()} messages, {lost} missed by the launcher's monitor "
                 f"(by seq; the log has its own count); {self.run.out}")
        self.launch_log.close()
        return code


def _rate(r):
    return f"{r:.0f}" if r >= 10 else f"{r:.1f}"


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        run = Run(args)
    except launch_file.LaunchFileError as error:
        print(f"scripts/launch: error: {error}", file=sys.stderr)
        return 2
    try:
        return Launcher(run).execute()
    except LcmUrlError as error:
        print(f"scripts/launch: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
