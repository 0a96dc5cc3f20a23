"""The README's Python example runs as written (a newcomer copies it first)."""

import pathlib
import re

README = pathlib.Path(__file__).resolve().parents[1] / "README.md"


def test_the_readme_python_example_runs(tmp_path, monkeypatch, capsys):
    text = README.read_text(encoding="utf-8")
    blocks = re.findall(r"From Python:\s*```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) == 1, "the README has one Python example after 'From Python:'"
    monkeypatch.chdir(tmp_path)
    exec(compile(blocks[0], "README.md", "exec"), {})
    lines = capsys.readouterr().out.splitlines()
    status, rms = lines[0].split()
    assert status in ("complete", "incomplete") and 0.0 <= float(rms) < 5.0
    assert lines[1].endswith("runs/s") and float(lines[1].split()[0]) > 0
    assert sorted(path.name for path in (tmp_path / "figures").iterdir())[0].endswith(".png")
