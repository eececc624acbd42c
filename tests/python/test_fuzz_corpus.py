"""The launch-file parser's fuzz corpus and found crashes (tests/fuzz/), replayed without
atheris: every input is parsed or refused with a LaunchFileError."""
import subprocess
import sys

from conftest import ROOT


def test_launch_file_fuzz_inputs_parse_or_fail_cleanly(build_dir):
    harness = ROOT / "tests" / "fuzz" / "launch_file_fuzz.py"
    dirs = [ROOT / "tests" / "fuzz" / d / "launch_file" for d in ("corpus", "crashes")]
    result = subprocess.run([sys.executable, str(harness)] + [str(d) for d in dirs if d.is_dir()],
                            capture_output=True, text=True, timeout=300,
                            env={"PYTHONPATH": str(ROOT / "scripts"), "PATH": "/usr/bin:/bin"})
    assert result.returncode == 0, result.stderr
    assert int(result.stdout.split()[0]) >= 2, result.stdout
