"""Fuzz harness (atheris, libFuzzer for Python): any text as a launch file. The parser
either returns a launch file or raises LaunchFileError naming file, line and key; any other
exception is a finding. Run by scripts/fuzz; `python launch_file_fuzz.py DIR...` replays
inputs without atheris (the normal test run does, over the committed corpus)."""
import pathlib
import sys
import tempfile

from kfloc_py.launch import file as launch_file

TMP = pathlib.Path(tempfile.mkdtemp(prefix="kfloc-fuzz-")) / "config" / "launch"
TMP.mkdir(parents=True)
PATH = TMP / "fuzz.yaml"


def one_input(data: bytes):
    PATH.write_bytes(data)
    try:
        launch_file.load(PATH, {"speed": "1", "duration": "0"})
    except launch_file.LaunchFileError:
        pass


def replay(paths):
    count = 0
    for arg in map(pathlib.Path, paths):
        for f in sorted(arg.rglob("*")) if arg.is_dir() else [arg]:
            if f.is_file():
                one_input(f.read_bytes())
                count += 1
    print(f"{count} inputs ran without a finding")
    return 0 if count else 1


if __name__ == "__main__":
    if sys.argv[1:2] == ["--fuzz"]:
        import atheris
        atheris.Setup([sys.argv[0]] + sys.argv[2:], one_input)
        atheris.Fuzz()
    else:
        sys.exit(replay(sys.argv[1:]))
