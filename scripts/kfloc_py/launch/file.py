"""Launch files: the YAML that says which processes one run starts (docs/launch.md).

The file is read through PyYAML's node tree rather than `safe_load`, so that every
error can name the file, the key path and the line, and duplicate keys (which
`safe_load` silently merges) are rejected.
"""
import dataclasses
import os
import pathlib
import re
import shutil
from typing import Dict, List, Optional

import yaml

RESTART_POLICIES = ("never", "on-failure", "always")
# Names the launcher uses itself: its own log and the logger's log live beside the
# process logs in the run folder.
RESERVED_NAMES = ("launch", "logger", "lcm-logger")
NAME_PATTERN = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
SUBSTITUTION = re.compile(r"\$\$|\$\{([^}]*)\}")


class LaunchFileError(Exception):
    """A launch file that cannot be run: file, line and key path are in the message."""

    def __init__(self, path, node, key, message):
        line = f":{node.start_mark.line + 1}" if node is not None else ""
        where = f"{key}: " if key else ""
        super().__init__(f"{path}{line}: {where}{message}")


@dataclasses.dataclass
class Defaults:
    speed: float = 1.0
    duration: float = 0.0      # wall seconds, 0 = until stopped
    grace_period: float = 5.0  # wall seconds between SIGINT and SIGKILL


@dataclasses.dataclass
class ProcessSpec:
    name: str
    command: List[str]         # after substitution, command[0] not yet resolved
    environment: Dict[str, str]
    required: bool = True
    restart: str = "never"
    max_restarts: int = 5
    restart_delay: float = 1.0  # first back-off, doubles per consecutive failure
    ends_run: bool = False
    heartbeat_channel: Optional[str] = None  # silence on it longer than the timeout: hung
    heartbeat_timeout: float = 0.0           # wall seconds
    host: Optional[str] = None  # the host it runs on in a multi-host run (None: every host)
    line: int = 0               # where the entry starts in the file, for messages


@dataclasses.dataclass
class LaunchFile:
    path: pathlib.Path
    defaults: Defaults
    environment: Dict[str, str]
    processes: List[ProcessSpec]


# --- typed access to the node tree -------------------------------------------------

_constructor = yaml.constructor.SafeConstructor()


def _value(node):
    try:
        return _constructor.construct_object(node, deep=True)
    except yaml.YAMLError:  # found by fuzzing: a scalar with no safe type ('=') is its text
        return node.value if isinstance(node, yaml.ScalarNode) else None


class _Reader:
    """Walks the composed YAML tree; every check reports through `fail`."""

    def __init__(self, path):
        self.path = path

    def fail(self, node, key, message):
        raise LaunchFileError(self.path, node, key, message)

    def mapping(self, node, key, allowed, required=()):
        if not isinstance(node, yaml.MappingNode):
            self.fail(node, key, f"must be a mapping, got {_kind(node)}")
        entries = {}
        for knode, vnode in node.value:
            name = _value(knode) if isinstance(knode, yaml.ScalarNode) else None
            if not isinstance(name, str):
                self.fail(knode, key, "keys must be strings")
            sub = f"{key}.{name}" if key else name
            if name in entries:
                self.fail(knode, sub, "duplicate key")
            if allowed is not None and name not in allowed:
                self.fail(knode, sub, "unknown key (allowed: " + ", ".join(allowed) + ")")
            entries[name] = vnode
        for name in required:
            if name not in entries:
                self.fail(node, key, f"missing key '{name}'")
        return entries

    def sequence(self, node, key):
        if not isinstance(node, yaml.SequenceNode):
            self.fail(node, key, f"must be a list, got {_kind(node)}")
        return node.value

    def scalar(self, node, key, types, what):
        value = _value(node) if isinstance(node, yaml.ScalarNode) else None
        # bool is an int in Python; a YAML 'true' is not a number here.
        if value is None or not isinstance(value, types) or \
                (isinstance(value, bool) and bool not in types):
            self.fail(node, key, f"must be {what}, got {_describe(node)}")
        return value

    def number(self, node, key, minimum, inclusive=True):
        value = float(self.scalar(node, key, (int, float), "a number"))
        if not (value >= minimum if inclusive else value > minimum) or value != value \
                or value == float("inf"):
            bound = ">=" if inclusive else ">"
            self.fail(node, key, f"must be a finite number {bound} {minimum:g}, got {value:g}")
        return value

    def string(self, node, key):
        return self.scalar(node, key, (str,), "a string")

    def boolean(self, node, key):
        return self.scalar(node, key, (bool,), "true or false")

    def word(self, node, key):
        """A command argument, environment value or name: the scalar's text as written,
        so that `yes`, `off` or `1.50` reach the process unchanged (YAML would make
        booleans and numbers of them)."""
        if not isinstance(node, yaml.ScalarNode) or node.tag == "tag:yaml.org,2002:null":
            self.fail(node, key, f"must be a string or number, got {_describe(node)}")
        return node.value


def _kind(node):
    if isinstance(node, yaml.MappingNode):
        return "a mapping"
    if isinstance(node, yaml.SequenceNode):
        return "a list"
    return _describe(node)


def _describe(node):
    if not isinstance(node, yaml.ScalarNode):
        return _kind(node)
    value = _value(node)
    if value is None:
        return "nothing (null)"
    return f"{type(value).__name__} {node.value!r}"


def _peek_name(node):
    if isinstance(node, yaml.MappingNode):
        for knode, vnode in node.value:
            if isinstance(knode, yaml.ScalarNode) and knode.value == "name" \
                    and isinstance(vnode, yaml.ScalarNode):
                return vnode.value
    return None


# --- substitution -----------------------------------------------------------------

def substitute(text, variables, fail):
    """Replaces ${name} by variables[name] and $$ by $; unknown names call fail(msg)."""

    def one(match):
        if match.group(0) == "$$":
            return "$"
        name = match.group(1)
        if name not in variables:
            fail(f"unknown substitution ${{{name}}} (known: "
                 + ", ".join("${" + k + "}" for k in sorted(variables)) + ")")
        return variables[name]

    return SUBSTITUTION.sub(one, text)


def format_number(value):
    """1.0 -> '1', 2.5 -> '2.5': what a command line expects."""
    return f"{value:g}"


def config_dir_of(path):
    """The folder holding 'launch/' (config/ for config/launch/x.yaml)."""
    return pathlib.Path(path).resolve().parent.parent


# --- the file -----------------------------------------------------------------

TOP_KEYS = ("defaults", "environment", "processes")
DEFAULT_KEYS = ("speed", "duration", "grace_period")
PROCESS_KEYS = ("name", "command", "args_extra", "environment", "required", "restart",
                "max_restarts", "restart_delay", "ends_run", "enabled", "heartbeat", "host")
HEARTBEAT_KEYS = ("channel", "timeout")


def read_defaults(path):
    """Just the `defaults:` block, so that the command line can override it before
    the substitutions (${speed}, ${duration}) are made."""
    reader, root = _compose(path)
    top = reader.mapping(root, "", TOP_KEYS, required=("processes",))
    defaults = Defaults()
    if "defaults" in top:
        d = reader.mapping(top["defaults"], "defaults", DEFAULT_KEYS)
        if "speed" in d:
            defaults.speed = reader.number(d["speed"], "defaults.speed", 0.0, inclusive=False)
        if "duration" in d:
            defaults.duration = reader.number(d["duration"], "defaults.duration", 0.0)
        if "grace_period" in d:
            defaults.grace_period = reader.number(d["grace_period"], "defaults.grace_period", 0.0)
    return defaults


def load(path, variables, extra_args=None):
    """Reads and validates a launch file.

    variables: the substitution values (speed, duration, out, config_dir, root, python),
    already as strings. extra_args: {process name: [args]} from the command line,
    appended after the file's own arguments.
    """
    path = pathlib.Path(path)
    reader, root = _compose(path)
    top = reader.mapping(root, "", TOP_KEYS, required=("processes",))
    defaults = read_defaults(path)

    def words_with_substitution(node, key):
        return substitute(reader.word(node, key), variables,
                          lambda msg: reader.fail(node, key, msg))

    def environment(node, key):
        env = {}
        for name, vnode in reader.mapping(node, key, None).items():
            if not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", name):
                reader.fail(vnode, f"{key}.{name}", "not a valid environment variable name")
            env[name] = words_with_substitution(vnode, f"{key}.{name}")
        return env

    common_env = environment(top["environment"], "environment") if "environment" in top else {}

    processes = []
    seen = {}
    items = reader.sequence(top["processes"], "processes")
    if not items:
        reader.fail(top["processes"], "processes", "lists no process")
    for index, pnode in enumerate(items):
        key = f"processes[{index}]"
        name = _peek_name(pnode)
        if name:  # named in every message about it
            key += f" ({name})"
        entries = reader.mapping(pnode, key, PROCESS_KEYS, required=("name", "command"))
        name = reader.word(entries["name"], f"{key}.name")
        if not NAME_PATTERN.match(name):
            reader.fail(entries["name"], f"{key}.name",
                        "use letters, digits, '_', '.', '-' (it names the log file)")
        if name in RESERVED_NAMES:
            reader.fail(entries["name"], f"{key}.name", f"'{name}' is used by the launcher itself")
        if name in seen:
            reader.fail(entries["name"], f"{key}.name",
                        f"duplicate process name (first on line {seen[name]})")
        seen[name] = entries["name"].start_mark.line + 1

        command = [words_with_substitution(n, f"{key}.command[{i}]")
                   for i, n in enumerate(reader.sequence(entries["command"], f"{key}.command"))]
        if not command:
            reader.fail(entries["command"], f"{key}.command", "is empty")
        if "args_extra" in entries:
            command += [words_with_substitution(n, f"{key}.args_extra[{i}]") for i, n in
                        enumerate(reader.sequence(entries["args_extra"], f"{key}.args_extra"))]
        command += list((extra_args or {}).get(name, []))

        spec = ProcessSpec(name=name, command=command, line=pnode.start_mark.line + 1,
                           environment=environment(entries["environment"], f"{key}.environment")
                           if "environment" in entries else {})
        if "required" in entries:
            spec.required = reader.boolean(entries["required"], f"{key}.required")
        if "restart" in entries:
            spec.restart = reader.string(entries["restart"], f"{key}.restart")
            if spec.restart not in RESTART_POLICIES:
                reader.fail(entries["restart"], f"{key}.restart",
                            "must be one of " + ", ".join(RESTART_POLICIES)
                            + f", got {spec.restart!r}")
        if "max_restarts" in entries:
            spec.max_restarts = reader.scalar(entries["max_restarts"], f"{key}.max_restarts",
                                              (int,), "an integer")
            if spec.max_restarts < 0:
                reader.fail(entries["max_restarts"], f"{key}.max_restarts", "must be >= 0")
        if "restart_delay" in entries:
            spec.restart_delay = reader.number(entries["restart_delay"], f"{key}.restart_delay",
                                               0.0, inclusive=False)
        if "ends_run" in entries:
            spec.ends_run = reader.boolean(entries["ends_run"], f"{key}.ends_run")
        if "heartbeat" in entries:
            hb = reader.mapping(entries["heartbeat"], f"{key}.heartbeat", HEARTBEAT_KEYS,
                                required=HEARTBEAT_KEYS)
            spec.heartbeat_channel = reader.word(hb["channel"], f"{key}.heartbeat.channel")
            spec.heartbeat_timeout = reader.number(hb["timeout"], f"{key}.heartbeat.timeout",
                                                   0.0, inclusive=False)
        if "host" in entries:
            spec.host = reader.word(entries["host"], f"{key}.host")
            if not NAME_PATTERN.match(spec.host):
                reader.fail(entries["host"], f"{key}.host", "use letters, digits, '_', '.', '-'")
        enabled = reader.boolean(entries["enabled"], f"{key}.enabled") \
            if "enabled" in entries else True
        if enabled:
            processes.append(spec)

    unknown = set(extra_args or {}) - set(seen)
    if unknown:
        raise LaunchFileError(path, None, None, "--args names no process of this file: "
                              + ", ".join(sorted(unknown)))
    if not processes:
        reader.fail(top["processes"], "processes", "every process is disabled")
    return LaunchFile(path=path, defaults=defaults, environment=common_env,
                      processes=processes)


def select(launch, host=None, only=(), skip=()):
    """The processes this launcher runs in a multi-host run (docs/launch.md): with `host`,
    those whose `host:` is it and those without a `host:` (they run on every host); then
    only those named in `only` (when given), without those named in `skip`."""
    names = {p.name for p in launch.processes}
    for option, listed in (("--only", only), ("--skip", skip)):
        unknown = sorted(set(listed) - names)
        if unknown:
            raise LaunchFileError(launch.path, None, None,
                                  f"{option} names no (enabled) process of this file: "
                                  + ", ".join(unknown))
    hosts = sorted({p.host for p in launch.processes if p.host})
    if host is not None and host not in hosts:
        raise LaunchFileError(launch.path, None, None,
                              f"--host {host}: no process has host: {host} (hosts: "
                              + (", ".join(hosts) or "none") + ")")
    chosen = [p for p in launch.processes
              if (host is None or p.host in (None, host))
              and (not only or p.name in only) and p.name not in skip]
    if not chosen:
        raise LaunchFileError(launch.path, None, None, "the selection leaves no process to run")
    return chosen


def _compose(path):
    reader = _Reader(path)
    try:
        text = pathlib.Path(path).read_text(encoding="utf-8")
    except OSError as error:
        raise LaunchFileError(path, None, None, f"cannot read: {error.strerror}") from None
    except UnicodeDecodeError as error:  # found by fuzzing: a binary file
        raise LaunchFileError(path, None, None,
                              f"not UTF-8 text (byte {error.start}): not a launch file") from None
    try:
        root = yaml.compose(text)
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        line = f":{mark.line + 1}" if mark else ""
        problem = getattr(error, "problem", None) or str(error)
        raise LaunchFileError(f"{path}{line}", None, None,
                              f"not valid YAML: {problem}") from None
    if root is None:
        raise LaunchFileError(path, None, None, "is empty")
    return reader, root


def resolve_executable(command0, build_bin, search_path) -> Optional[str]:
    """build/bin first (our processes), then PATH; a name with '/' is taken as is."""
    if "/" in command0:
        return command0 if os.access(command0, os.X_OK) and os.path.isfile(command0) else None
    candidate = os.path.join(build_bin, command0)
    if os.path.isfile(candidate) and os.access(candidate, os.X_OK):
        return candidate
    return shutil.which(command0, path=search_path)
