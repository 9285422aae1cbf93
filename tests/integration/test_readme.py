"""The README says what its commands and its example print: run them and compare, so that the
README cannot drift from the product."""
import re
import subprocess
import sys
from pathlib import Path

README = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")


def _blocks(lang: str) -> list[str]:
    """The README's fenced blocks opened with ```lang, in order."""
    blocks, current, opened = [], None, None
    for line in README.splitlines():
        if line.startswith("```"):
            if current is None:
                current, opened = [], line[3:].strip()
            else:
                if opened == lang:
                    blocks.append("\n".join(current) + "\n")
                current = None
        elif current is not None:
            current.append(line)
    return blocks


def test_the_first_lines_are_the_two_commands():
    install, tests = _blocks("bash")[0].strip().splitlines()
    assert install.endswith("pip install . && lumbar-fmu demo")
    assert tests.endswith("pip install '.[test]' && python -m pytest -q")


def test_the_demo_prints_what_the_readme_shows(tmp_path):
    shown = [ln for ln in _blocks("")[0].splitlines() if ln.strip() and ln.strip() != "..."]
    p = subprocess.run([sys.executable, "-m", "lumbar_fmu.cli", "demo", "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    for line in shown:
        assert line in p.stdout.splitlines(), (line, p.stdout)


def test_the_fmpy_example_runs_and_prints_what_the_readme_says(lumbar_fmu_path, tmp_path):
    code = _blocks("python")[0]
    assert len(code.strip().splitlines()) <= 15
    expected = re.search(r"It prints `([^`]+)`", README).group(1)
    (tmp_path / "lumbar_fmu_demo").mkdir()
    (tmp_path / "lumbar_fmu_demo" / "LumbarSpine.fmu").write_bytes(lumbar_fmu_path.read_bytes())
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                       cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == expected
