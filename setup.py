"""Build hook: the repository's robots/ and jobs/ folders ship inside the package as ptp_tui/data/.

They stay at the top of the repository (where robot owners and job files find them); a wheel or a
plain `pip install .` gets a copy, which `ptp_tui.robot_path.package_data` finds first.
"""

from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildWithData(build_py):
    """build_py that also copies the bundled robots and jobs into the built package."""

    def run(self) -> None:
        super().run()
        for folder in ("robots", "jobs"):
            self.copy_tree(folder, str(Path(self.build_lib) / "ptp_tui" / "data" / folder))


setup(cmdclass={"build_py": BuildWithData})
