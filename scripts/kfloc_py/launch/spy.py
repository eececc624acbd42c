"""scripts/spy: lcm-spy with the kfloc types jar, so that every channel decodes by name.

    scripts/spy [lcm-spy options, e.g. --lcm-url URL]
    python -m kfloc_py.launch.spy --screenshot docs/lcm-spy.png   (the picture in docs/launch.md)

lcm-spy finds a channel's type by the fingerprint in each message among the classes
on its class path; the wheel's lcm-spy script appends $CLASSPATH to its own jars, so
the jar built from lcmtypes/ (build/java/kfloc-types.jar) goes there.
"""
import math
import os
import pathlib
import shutil
import subprocess
import sys
import time
import zipfile

ROOT = pathlib.Path(os.environ.get("KFLOC_ROOT") or pathlib.Path(__file__).resolve().parents[3])


def build_dir():
    return pathlib.Path(os.environ.get("KFLOC_BUILD") or ROOT / "build")


def types_jar(build=None):
    return (build or build_dir()) / "java" / "kfloc-types.jar"


def lcm_spy_script():
    """The wheel's shell script itself (the .venv/bin entry point is a Python wrapper
    around it that would stand between Ctrl-C and java)."""
    import lcm
    script = pathlib.Path(lcm.LCM_BIN_DIR).resolve() / "lcm-spy"
    if not script.is_file():
        raise FileNotFoundError(f"{script} missing: the lcm wheel has no lcm-spy")
    return str(script)


def message_types(root=ROOT):
    """The kfloc types defined in lcmtypes/*.lcm (struct names)."""
    names = []
    for path in sorted((root / "lcmtypes").glob("*.lcm")):
        for line in path.read_text().splitlines():
            words = line.split()
            if len(words) >= 2 and words[0] == "struct":
                names.append(words[1].rstrip("{"))
    return names


def jar_types(jar):
    """The kfloc classes a jar holds, e.g. ['dvl_t', 'truth_t', ...]."""
    with zipfile.ZipFile(jar) as archive:
        return sorted(n[len("kfloc/"):-len(".class")] for n in archive.namelist()
                      if n.startswith("kfloc/") and n.endswith(".class") and "$" not in n)


def missing_types(jar, root=ROOT):
    return sorted(set(message_types(root)) - set(jar_types(jar)))


def spy_environment(jar, env=None):
    env = dict(os.environ if env is None else env)
    env["CLASSPATH"] = str(jar) + (":" + env["CLASSPATH"] if env.get("CLASSPATH") else "")
    return env


def run_spy(args):
    jar = types_jar()
    if not jar.is_file():
        sys.exit(f"scripts/spy: error: {jar} missing (the build makes it when a Java "
                 "compiler is installed; scripts/setup installs one)")
    missing = missing_types(jar)
    if missing:
        # Stale jar: those channels would show without a type. Say so, still start.
        print(f"scripts/spy: warning: {jar} lacks {', '.join(missing)}; rebuild",
              file=sys.stderr)
    return run_until_stopped([lcm_spy_script()] + list(args), spy_environment(jar))


_STOPPING, _CHILDREN = [], []


def _forward(signum, frame):
    _STOPPING.append(signum)
    for c in _CHILDREN:
        c.send_signal(signum)


def catch_stop_signals():
    """From the first moment of main(): a stop that comes while we start (a launcher's
    short run on a loaded machine) is a clean stop, not a KeyboardInterrupt."""
    import signal
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _forward)


def run_until_stopped(argv, env):
    """Runs lcm-spy as a child and exits 0 when it ends because we were told to stop:
    the JVM itself answers SIGINT with code 1, and a launcher (scripts/launch) would
    count that as a failure."""
    stopping, children = _STOPPING, _CHILDREN  # main() installed the handlers first thing
    if stopping:
        return 0
    children.append(subprocess.Popen(argv, env=env))
    if stopping:
        children[0].send_signal(stopping[0])
    code = children[0].wait()
    # The stop that ended the child reached us in the same instant, but the interpreter
    # runs our handler only between bytecodes, possibly after wait() returned: give it a
    # moment before taking the child's code (the JVM's 1) as a failure.
    deadline = time.monotonic() + 0.2
    while not stopping and time.monotonic() < deadline:
        time.sleep(0.01)
    return 0 if stopping else code


# --- the documentation screenshot ----------------------------------------------------

def publish_demo(lc, seconds):
    """Publishes a few seconds of plausible underwater traffic with the kfloc types, at
    the rates of docs/messages.md, so that lcm-spy shows real channels and rates."""
    import kfloc
    start = time.monotonic()
    step = 0
    beacons = [(0.0, 0.0, 20.0), (100.0, 0.0, 20.0), (100.0, 100.0, 20.0), (0.0, 100.0, 20.0)]
    while time.monotonic() - start < seconds:
        t = step * 0.01
        utime = int(t * 1e6)
        yaw = 0.05 * t
        x, y, z = 50 + 30 * math.cos(yaw), 50 + 30 * math.sin(yaw), 10.0
        truth = kfloc.truth_t()
        truth.utime, truth.seq, truth.vehicle = utime, step, "underwater"
        truth.position = [x, y, z]
        truth.attitude = [0.0, 0.0, math.atan2(math.sin(yaw + math.pi / 2),
                                                math.cos(yaw + math.pi / 2))]
        truth.velocity_world = [-1.5 * math.sin(yaw), 1.5 * math.cos(yaw), 0.0]
        truth.velocity_body = [1.5, 0.0, 0.0]
        truth.angular_rate = [0.0, 0.0, 0.05]
        lc.publish("SIM_TRUTH", truth.encode())
        ahrs = kfloc.ahrs_t()
        ahrs.utime, ahrs.seq = utime, step
        ahrs.attitude, ahrs.angular_rate = truth.attitude, truth.angular_rate
        lc.publish("SENSOR_AHRS", ahrs.encode())
        if step % 2 == 0:
            depth = kfloc.depth_t()
            depth.utime, depth.seq, depth.depth = utime, step // 2, z
            lc.publish("SENSOR_DEPTH", depth.encode())
        if step % 10 == 0:
            for i, (bx, by, bz) in enumerate(beacons, start=1):
                r = kfloc.range_t()
                r.utime, r.seq, r.beacon_id = utime, step // 10, i
                r.range = math.dist((x, y, z), (bx, by, bz))
                lc.publish(f"SENSOR_RANGE{i}", r.encode())
        if step % 20 == 0:
            dvl = kfloc.dvl_t()
            dvl.utime, dvl.seq, dvl.velocity, dvl.bottom_lock = utime, step // 20, \
                [1.5, 0.0, 0.0], True
            lc.publish("SENSOR_DVL", dvl.encode())
            est = kfloc.estimate_t()
            est.utime, est.seq = utime, step // 20
            est.filter, est.algorithm, est.model = "ekf", "EKF", "underwater"
            est.position = [x + 0.3, y - 0.2, z]
            est.position_covariance = [[0.25, 0, 0], [0, 0.25, 0], [0, 0, 0.01]]
            lc.publish("EST_EKF", est.encode())
        step += 1
        time.sleep(max(0.0, start + step * 0.01 - time.monotonic()))


def screenshot_inside(png, seconds=8.0):
    """Run inside a private network namespace: Xvfb, lcm-spy, the publisher, a shot
    taken while the messages flow. With xdotool installed, SIM_TRUTH's decoded view
    is opened beside the channel table (a double click on its row)."""
    import threading

    import lcm
    display = ":73"
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "1360x560x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    spy = None
    env = dict(os.environ, DISPLAY=display)
    try:
        time.sleep(1.0)
        spy = subprocess.Popen([lcm_spy_script()], env=spy_environment(types_jar(), env),
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               start_new_session=True)
        time.sleep(3.0)  # the JVM and Swing come up
        publisher = threading.Thread(target=publish_demo, args=(lcm.LCM(), seconds))
        publisher.start()
        time.sleep(2.0)  # every channel has been seen, the table is sorted by name
        if shutil.which("xdotool"):
            # Rows are 16 px from y = 19; SIM_TRUTH is the 9th of the demo's channels.
            xdo = ["xdotool", "mousemove", "60", str(19 + 8 * 16 + 8), "click",
                   "--repeat", "2", "--delay", "80", "1"]
            subprocess.run(xdo, env=env, check=False)
            time.sleep(1.5)
            found = subprocess.run(["xdotool", "search", "--name", "SIM_TRUTH"], env=env,
                                   capture_output=True, text=True).stdout.split()
            for window in found[:1]:
                subprocess.run(["xdotool", "windowmove", window, "805", "0"], env=env)
                subprocess.run(["xdotool", "windowsize", window, "555", "560"], env=env)
            subprocess.run(["xdotool", "mousemove", "1359", "559"], env=env)
        time.sleep(2.0)
        subprocess.run(["import", "-display", display, "-window", "root", str(png)], check=True)
        publisher.join()
    finally:
        if spy:
            os.killpg(spy.pid, 9)
            spy.wait()
        xvfb.terminate()
        xvfb.wait()


def main(argv):
    catch_stop_signals()
    if argv[:1] == ["--screenshot"] and len(argv) == 2:
        from . import netns
        for tool in ("Xvfb", "import"):
            if not shutil.which(tool):
                sys.exit(f"--screenshot needs {tool} (apt-get install xvfb imagemagick)")
        png = pathlib.Path(argv[1]).resolve()
        inner = [sys.executable, "-m", "kfloc_py.launch.spy", "--screenshot-inside", str(png)]
        return subprocess.call(netns.wrap(inner))
    if argv[:1] == ["--screenshot-inside"] and len(argv) == 2:
        screenshot_inside(argv[1])
        return 0
    return run_spy(argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
