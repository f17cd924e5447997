"""The README's Python example runs as written."""

import re

from conftest import ROOT


def test_readme_python_example_runs(tmp_path, monkeypatch):
    text = (ROOT / "README.md").read_text()
    code = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    monkeypatch.chdir(tmp_path)
    (tmp_path / "jobs").mkdir()
    (tmp_path / "jobs" / "table6.csv").write_text((ROOT / "jobs" / "table6.csv").read_text())
    exec(compile(code, "README.md", "exec"), {})
    assert (tmp_path / "samples.parquet").is_file() and (tmp_path / "segments.parquet").is_file()
