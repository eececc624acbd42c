"""Generates the message types into the package while building (pyproject.toml has the rest):
lcm-gen --python over lcmtypes/*.lcm, from the lcm wheel the build requires."""
import glob
import os
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildWithMessageTypes(build_py):
    def run(self):
        super().run()
        import lcm
        lcm_gen = os.path.join(lcm.LCM_BIN_DIR, "lcm-gen")
        here = os.path.dirname(os.path.abspath(__file__))
        sources = sorted(glob.glob(os.path.join(here, "lcmtypes", "*.lcm")))
        # Writes <build_lib>/kfloc/<type>.py and the package's __init__.py.
        subprocess.run([lcm_gen, "--python", "--ppath", self.build_lib, *sources], check=True)


# Out of build/ (CMake's tree, whose build/lib holds its libraries) and out of scripts/.
os.makedirs(os.path.join(os.path.dirname(os.path.abspath(__file__)), "build-python"), exist_ok=True)
setup(cmdclass={"build_py": BuildWithMessageTypes},
      options={"build": {"build_base": "build-python"}, "egg_info": {"egg_base": "build-python"}})
