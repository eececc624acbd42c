"""scripts/units: systemd service units for the processes of a launch file, for a vehicle
computer where systemd (not scripts/launch) starts and supervises them.

    scripts/units LAUNCH.yaml --out DIR [--host NAME] [--prefix /opt/kfloc] [--user kfloc]

One kfloc-<name>.service per process (of --host, as scripts/launch selects them), one for
lcm-logger, and kfloc.target that wants them all (`systemctl enable --now kfloc.target`).
Restart policies map to Restart= with RestartSec= the first back-off and StartLimitBurst= the
launch file's max_restarts; an estimator's --rt-priority / --cpu / --mlock become
CPUSchedulingPolicy=fifo and CPUSchedulingPriority=, CPUAffinity=, LimitMEMLOCK=infinity, with
the capabilities they need. ${config_dir} is the installed configuration
(PREFIX/share/kfloc/config); executables are looked up in PREFIX/bin first.
"""
import argparse
import os
import pathlib
import shlex
import sys

from . import file as launch_file
from .launcher import DEFAULT_LCM_URL, find_lcm_logger

RESTART = {"never": "no", "on-failure": "on-failure", "always": "always"}


def _option_values(args, name):
    """The values of `--name V` and `--name=V` in args, in order."""
    values = []
    for i, a in enumerate(args):
        if a == name and i + 1 < len(args):
            values.append(args[i + 1])
        elif a.startswith(name + "="):
            values.append(a.split("=", 1)[1])
    return values


def realtime_options(command):
    """systemd settings for an estimator's real-time options on its command line."""
    out, caps = [], []
    args = list(command)
    priorities = _option_values(args, "--rt-priority")
    if priorities:
        priority = priorities[-1]
        if priority != "0":
            out += ["CPUSchedulingPolicy=fifo", f"CPUSchedulingPriority={priority}",
                    "LimitRTPRIO=99"]
            caps.append("CAP_SYS_NICE")
    cpus = _option_values(args, "--cpu")
    if cpus:
        out.append("CPUAffinity=" + " ".join(cpus))
    if "--mlock" in args:
        out.append("LimitMEMLOCK=infinity")
        caps.append("CAP_IPC_LOCK")
    if caps:
        out.append("AmbientCapabilities=" + " ".join(caps))
    return out


def _escaped(text):
    """systemd expands %-specifiers and $VARIABLES in ExecStart= (and % in Environment=):
    a literal % is %%, a literal $ is $$."""
    return text.replace("%", "%%").replace("$", "$$")


def service(description, argv, user, environment, restart="on-failure", restart_delay=1.0,
            max_restarts=5, extra=()):
    lines = ["[Unit]", f"Description={description}", "PartOf=kfloc.target",
             "After=network-online.target", "Wants=network-online.target",
             # max_restarts within ten minutes, then systemd gives up (the launcher's limit);
             # systemd counts the first start too.
             "StartLimitIntervalSec=600", f"StartLimitBurst={max_restarts + 1}", "",
             "[Service]", "Type=simple", f"ExecStart={_escaped(' '.join(shlex.quote(a) for a in argv))}",
             f"Restart={restart}", f"RestartSec={restart_delay:g}",
             # kfloc's exit code 2 is a configuration error: retrying does not mend it.
             "RestartPreventExitStatus=2", "KillSignal=SIGINT", "TimeoutStopSec=5"]
    if user:
        lines.append(f"User={user}")
    lines += [f"Environment={_escaped(shlex.quote(f'{k}={v}'))}" for k, v in sorted(environment.items())]
    lines += list(extra)
    lines += ["", "[Install]", "WantedBy=kfloc.target", ""]
    return "\n".join(lines)


def generate(launch_path, out, host=None, prefix="/opt/kfloc", user=None):
    """Writes the units into `out`; returns their file names."""
    prefix = pathlib.Path(prefix)
    config_dir = prefix / "share" / "kfloc" / "config"
    variables = {"speed": "1", "duration": "0", "out": "/var/lib/kfloc", "config_dir": str(config_dir),
                 "root": str(prefix), "python": sys.executable}
    spec = launch_file.load(launch_path, variables)
    processes = launch_file.select(spec, host)
    environment = {"LCM_DEFAULT_URL": DEFAULT_LCM_URL, **spec.environment}
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    names = []
    for p in processes:
        exe = launch_file.resolve_executable(p.command[0], str(prefix / "bin"),
                                             os.environ.get("PATH", os.defpath))
        if exe is None:
            raise launch_file.LaunchFileError(f"{launch_path}:{p.line}", None,
                                              f"processes ({p.name}).command[0]",
                                              f"'{p.command[0]}' not found in {prefix / 'bin'} or PATH")
        unit = f"kfloc-{p.name}.service"
        (out / unit).write_text(service(
            f"kfloc {p.name} ({pathlib.Path(p.command[0]).name})", [exe] + p.command[1:], user,
            {**environment, **p.environment}, RESTART[p.restart], p.restart_delay,
            p.max_restarts, realtime_options(p.command)))
        names.append(unit)
    logger = "kfloc-lcm-logger.service"
    installed_logger = prefix / "bin" / "lcm-logger"  # cmake --install puts the wheel's there
    logger_exe = str(installed_logger) if installed_logger.is_file() else find_lcm_logger()
    (out / logger).write_text(service(
        "kfloc lcm-logger: records every channel", [logger_exe, "--flush-interval=100",
                                                   "--invert-channels", "--channel=LCM_SELF_TEST"],
        user, environment, "always", 1.0, 5,
        ["StateDirectory=kfloc", "WorkingDirectory=/var/lib/kfloc"]))
    names.append(logger)
    (out / "kfloc.target").write_text("\n".join([
        "[Unit]", f"Description=kfloc ({pathlib.Path(launch_path).name}"
        + (f", host {host}" if host else "") + ")",
        "Wants=" + " ".join(names), "", "[Install]", "WantedBy=multi-user.target", ""]))
    return names + ["kfloc.target"]


def main(argv=None):
    parser = argparse.ArgumentParser(prog="scripts/units", description=__doc__.split("\n")[0])
    parser.add_argument("launch_file", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, required=True, help="folder for the unit files")
    parser.add_argument("--host", help="the processes of this host only (as scripts/launch --host)")
    parser.add_argument("--prefix", default="/opt/kfloc", help="where kfloc is installed (cmake --install)")
    parser.add_argument("--user", help="User= of every unit (default: root)")
    args = parser.parse_args(argv)
    try:
        names = generate(args.launch_file, args.out, args.host, args.prefix, args.user)
    except launch_file.LaunchFileError as error:
        print(f"scripts/units: error: {error}", file=sys.stderr)
        return 2
    for n in names:
        print(args.out / n)
    return 0


if __name__ == "__main__":
    sys.exit(main())
