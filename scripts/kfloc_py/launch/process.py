"""One supervised process of a run: start, output capture, restart policy, stop.

Each process runs in its own session (so its own process group): a Ctrl-C on the
terminal reaches only the launcher, which then stops the processes in order, and a
stop signal reaches the whole group (a shell script and what it started).
"""
import errno
import os
import signal
import subprocess
import time

# Back-off between restarts: restart_delay * 2^(consecutive failures - 1), capped, like
# supervisord's and systemd's growing delays so that a process that crashes at start
# does not spin. A process that stayed up this long is considered healthy again.
MAX_RESTART_DELAY = 30.0
HEALTHY_AFTER = 10.0
# kfloc programs exit 2 on bad usage or configuration: at start-up that will not get
# better by restarting, so the process is not restarted and the run stops at once.
CONFIG_ERROR_EXIT = 2
STARTUP_WINDOW = 5.0

STATE_WAITING = "waiting"    # restart scheduled
STATE_RUNNING = "running"
STATE_STOPPING = "stopping"  # stop signal sent
STATE_DONE = "done"          # will not run again


class ManagedProcess:
    def __init__(self, name, argv, env, log_path, *, required=True, restart="never",
                 max_restarts=5, restart_delay=1.0, ends_run=False, on_line=None,
                 on_event=None, clock=time.monotonic, heartbeat_channel=None,
                 heartbeat_timeout=0.0):
        self.name = name
        self.argv = list(argv)
        self.env = dict(env)
        self.log_path = log_path
        self.required = required
        self.restart = restart
        self.max_restarts = max_restarts
        self.restart_delay = restart_delay
        self.ends_run = ends_run
        self.heartbeat_channel = heartbeat_channel
        self.heartbeat_timeout = heartbeat_timeout
        self.hangs = 0               # times killed for a silent heartbeat channel
        self.hang_killed = False     # this start was killed for a hang (once is enough)
        self.on_line = on_line or (lambda name, line: None)
        self.on_event = on_event or (lambda name, message: None)
        self.clock = clock

        self.state = STATE_WAITING
        self.popen = None
        self.restarts = 0
        self.consecutive_failures = 0
        self.exit_codes = []         # every exit, in order (negative: killed by signal)
        self.pids = []
        # Clock times of every start and exit: the summary gives them relative to the first
        # start, so that the restart back-off can be checked from what really happened.
        self.start_times = []
        self.exit_times = []
        self.gave_up = False         # crashed with no restart left
        self.config_error = False    # exited CONFIG_ERROR_EXIT at start-up
        self.killed = False          # needed SIGKILL at stop
        self.stop_requested = False
        self.start_due = 0.0
        self.started_at = None
        self.stop_deadline = None
        self._partial = b""
        self._log = open(log_path, "ab")

    # --- life cycle -------------------------------------------------------------

    def start(self):
        self.hang_killed = False
        self._log_marker("start" if not self.exit_codes else f"restart {self.restarts}")
        try:
            self.popen = subprocess.Popen(
                self.argv, env=self.env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT, start_new_session=True,
                preexec_fn=_stop_with_parent)
        except OSError as error:
            # Not startable (e.g. exec format error): a failed run, like exit code 127.
            self.on_event(self.name, f"cannot start {self.argv[0]}: {error.strerror}")
            self._exited(127)
            return
        self.pids.append(self.popen.pid)
        os.set_blocking(self.popen.stdout.fileno(), False)
        self.state = STATE_RUNNING
        self.started_at = self.clock()
        self.start_times.append(self.started_at)
        self.on_event(self.name, f"started (pid {self.popen.pid})")

    def fileno(self):
        return self.popen.stdout.fileno() if self.popen and self.popen.stdout else None

    def read_output(self):
        """Reads what is available from the pipe; complete lines go to on_line."""
        fd = self.fileno()
        if fd is None:
            return
        while True:
            try:
                chunk = os.read(fd, 65536)
            except OSError as error:
                if error.errno in (errno.EAGAIN, errno.EWOULDBLOCK):
                    return
                raise
            if not chunk:
                self._close_pipe()
                return
            self._log.write(chunk)
            self._log.flush()
            lines = (self._partial + chunk).split(b"\n")
            self._partial = lines.pop()
            for line in lines:
                self.on_line(self.name, line.decode(errors="replace").rstrip("\r"))

    def poll(self, now):
        """Advances the state machine: notices exits, starts due restarts, escalates
        stops that passed their grace period. Returns True when the process just exited."""
        if self.state == STATE_WAITING and not self.stop_requested and now >= self.start_due:
            self.start()
            return False
        if self.state in (STATE_RUNNING, STATE_STOPPING):
            code = self.popen.poll()
            if code is None:
                if self.state == STATE_STOPPING and now >= self.stop_deadline:
                    self.on_event(self.name, "did not stop within the grace period: SIGKILL")
                    self.killed = True
                    self._signal_group(signal.SIGKILL)
                    self.stop_deadline = float("inf")
                return False
            self.read_output()
            self._close_pipe()
            self._flush_partial()
            self._exited(code, now)
            return True
        return False

    def _exited(self, code, now=None):
        now = self.clock() if now is None else now
        self.exit_codes.append(code)
        self.exit_times.append(now)
        ran_for = now - self.started_at if self.started_at is not None else 0.0
        self._log_marker(f"exit {describe_exit(code)}")
        if self.stop_requested:
            self.on_event(self.name, f"stopped ({describe_exit(code)})")
            # What is left of the group (children of a shell) goes with it.
            self._signal_group(signal.SIGKILL)
            self.state = STATE_DONE
            return
        failed = code != 0
        if code == CONFIG_ERROR_EXIT and ran_for < STARTUP_WINDOW:
            self.state = STATE_DONE
            self.config_error = True
            self.gave_up = self.restart != "never"
            self.on_event(self.name, f"exited with a configuration error ({describe_exit(code)} "
                                     f"after {ran_for:.2g} s): not restarted")
            return
        self.consecutive_failures = self.consecutive_failures + 1 if failed else 0
        if ran_for >= HEALTHY_AFTER and failed:
            self.consecutive_failures = 1
        wants_restart = self.restart == "always" or (self.restart == "on-failure" and failed)
        if wants_restart and self.restarts < self.max_restarts:
            delay = min(self.restart_delay * 2 ** max(self.consecutive_failures - 1, 0),
                        MAX_RESTART_DELAY)
            self.restarts += 1
            self.start_due = now + delay
            self.state = STATE_WAITING
            self.on_event(self.name, f"exited ({describe_exit(code)}), restart "
                                     f"{self.restarts}/{self.max_restarts} in {delay:.2g} s")
            return
        self.state = STATE_DONE
        if wants_restart and failed:
            self.gave_up = True
            self.on_event(self.name, f"exited ({describe_exit(code)}), gave up after "
                                     f"{self.restarts} restarts")
        else:
            self.on_event(self.name, f"exited ({describe_exit(code)})")

    def request_stop(self, grace_period, now):
        """SIGINT to the group now, SIGKILL after grace_period; no restart after this."""
        self.stop_requested = True
        if self.state == STATE_WAITING:
            self.state = STATE_DONE
            return
        if self.state == STATE_RUNNING:
            self.state = STATE_STOPPING
            self.stop_deadline = now + grace_period
            self._signal_group(signal.SIGINT)

    def hung(self, now, last_heard):
        """True when the heartbeat channel has been silent for longer than its timeout,
        counted from the later of this start and the channel's last message (a kfloc
        estimator publishes its status every second even without input)."""
        if (self.state != STATE_RUNNING or not self.heartbeat_channel or self.stop_requested
                or self.hang_killed):
            return False
        since = max(self.started_at or now, last_heard or 0.0)
        return now - since > self.heartbeat_timeout

    def kill_hung(self):
        """SIGKILL to a hung process: its exit then goes through the restart policy like
        a crash."""
        self.hangs += 1
        self.hang_killed = True
        self._signal_group(signal.SIGKILL)

    def kill_now(self):
        if self.state == STATE_STOPPING:
            self.stop_deadline = 0.0

    def kill_group(self):
        self.killed = True
        self._signal_group(signal.SIGKILL)

    def _signal_group(self, sig):
        if self.popen is None:
            return
        try:
            os.killpg(self.popen.pid, sig)
        except (ProcessLookupError, PermissionError):
            pass

    # --- results ------------------------------------------------------------------

    @property
    def up(self):
        return self.state in (STATE_RUNNING, STATE_STOPPING)

    @property
    def finished(self):
        return self.state == STATE_DONE

    @property
    def failed(self):
        """Failed: gave up restarting, ended with an error, or had to be killed.
        A stop we asked for may end with 0 or with the SIGINT we sent."""
        if self.gave_up or self.killed or self.config_error:
            return True
        if not self.exit_codes:
            return False
        last = self.exit_codes[-1]
        if self.stop_requested and last == -signal.SIGINT:
            return False
        return last != 0

    def summary(self):
        return {
            "name": self.name,
            "command": self.argv,
            "required": self.required,
            "restart": self.restart,
            "restarts": self.restarts,
            "exit_codes": self.exit_codes,
            "pids": self.pids,
            "start_s": self._relative(self.start_times),
            "exit_s": self._relative(self.exit_times),
            "exit_code": self.exit_codes[-1] if self.exit_codes else None,
            "gave_up": self.gave_up,
            "config_error": self.config_error,
            "hangs": self.hangs,
            "killed": self.killed,
            "stopped_by_launcher": self.stop_requested and bool(self.exit_codes),
            "failed": self.failed,
            "log": os.path.basename(self.log_path),
        }

    def _relative(self, times):
        origin = self.start_times[0] if self.start_times else 0.0
        return [round(t - origin, 4) for t in times]

    def close(self):
        self._close_pipe()
        self._flush_partial()
        self._log.close()

    def _flush_partial(self):
        """A last line without newline still gets shown, and the log marker that
        follows starts on its own line."""
        if self._partial:
            self.on_line(self.name, self._partial.decode(errors="replace"))
            self._partial = b""
            self._log.write(b"\n")

    def _close_pipe(self):
        if self.popen is not None and self.popen.stdout is not None:
            self.popen.stdout.close()
            self.popen.stdout = None

    def _log_marker(self, what):
        stamp = time.strftime("%Y-%m-%d %H:%M:%S")
        self._log.write(f"----- [launch] {stamp} {self.name}: {what} -----\n".encode())
        self._log.flush()


def _stop_with_parent():
    """In the child before exec: SIGTERM when the launcher dies (even by SIGKILL), so
    that no process outlives a launcher that could not stop it (Linux prctl)."""
    try:
        import ctypes
        libc = ctypes.CDLL(None, use_errno=True)
        PR_SET_PDEATHSIG = 1
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
    except (OSError, AttributeError):
        pass


def describe_exit(code):
    if code is None:
        return "running"
    if code < 0:
        try:
            return f"signal {signal.Signals(-code).name}"
        except ValueError:
            return f"signal {-code}"
    return f"code {code}"
