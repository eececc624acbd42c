"""Private network namespaces for LCM tests and tools.

A process started through `wrap()` runs in a new network namespace whose only
interface is loopback with multicast routed to it, so LCM's UDP multicast never
leaves the machine and parallel runs do not hear each other (docs/launch.md, "Tests").
"""
import shlex
import shutil

SETUP = ("ip link set lo up && ip link set lo multicast on && "
         "ip route add 224.0.0.0/4 dev lo")


def available() -> bool:
    """True when `unshare` and `ip` exist (running them needs root or user namespaces)."""
    return shutil.which("unshare") is not None and shutil.which("ip") is not None


def wrap(argv):
    """Returns an argv that runs `argv` inside a fresh private network namespace."""
    inner = SETUP + " && exec " + " ".join(shlex.quote(str(a)) for a in argv)
    if shutil.which("id") and _is_root():
        return ["unshare", "--net", "bash", "-c", inner]
    # Unprivileged: map ourselves to root in a user namespace first.
    return ["unshare", "--user", "--map-root-user", "--net", "bash", "-c", inner]


def _is_root() -> bool:
    import os
    return os.geteuid() == 0
