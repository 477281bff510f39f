"""The README's Python example runs and says what its comments claim."""

from __future__ import annotations

from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def test_readme_example_runs_as_documented():
    text = README.read_text()
    code = text.split("```python", 1)[1].split("```", 1)[0]
    ns: dict = {}
    exec(compile(code, "README.md", "exec"), ns)
    assert ns["cs"].allows_arbitrary_com_acceleration() is False
    assert ns["wcm"].W.shape == (16, 6)
    assert ns["wcm"].com_acceleration_feasible(90.0, [0.5, 0, 0])


def test_readme_starts_with_the_two_commands_that_ci_runs():
    text = README.read_text()
    block = text.split("```", 2)[1].splitlines()[1:]
    commands = [line for line in block if line.strip() and not line.lstrip().startswith("#")]
    assert len(commands) == 2 and commands[0].endswith("mcwcm demo")
    ci = (README.parent / ".ci" / "run").read_text()
    assert commands[1] in ci


def test_readme_states_the_input_limits_the_code_enforces():
    from mcwcm import limits

    text = README.read_text()
    for what, allowed in limits.describe():
        assert f"| {what} | {allowed} |" in text, f"README's input limits miss or misstate: {what}"
