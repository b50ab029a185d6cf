"""Bad and hostile YAML input: every case is a ConfigError (exit 2) of one bounded paragraph naming the file.

Nothing here simulates: a bad file must be refused while it is read, before any compute.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from walkctl import registry
from walkctl.cli import exit_codes
from walkctl.cli.main import app
from walkctl.exceptions import ConfigError
from walkctl.fields import Strict
from walkctl.io.experiment import load_experiment
from walkctl.io.yaml_input import MAX_BYTES, loads
from walkctl.studies.sweep_spec import load_sweep

from .conftest import ROOT

runner = CliRunner()

BASE = "robot: acrobot\ntrajectory: pseudo_passive\ncontroller: analytical\n"
#: a bound on every message, far above a useful one and far below an echo of the input
MAX_MESSAGE = 2000


@pytest.fixture(autouse=True)
def _config_path(monkeypatch):
    monkeypatch.setenv("WALKCTL_CONFIG_PATH", str(ROOT / "configs"))


def _write(path: Path, content: str | bytes) -> Path:
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


def _refused(*args: str | Path, names: str | Path, says: str) -> str:
    """Run ``walkctl *args``; it must exit 2 with one short paragraph naming ``names`` and saying ``says``."""
    result = runner.invoke(app, [str(a) for a in args])
    out = result.output
    assert result.exit_code == exit_codes.CONFIG_ERROR, out[:3000]
    assert "Traceback" not in out and (result.exception is None or isinstance(result.exception, SystemExit))
    assert len(out) < MAX_MESSAGE, f"{len(out)} characters: {out[:300]}..."
    assert out.count("\n") == 1, out  # one paragraph
    assert str(names) in out and says in out, out
    return out


def _config_dir(tmp_path: Path, monkeypatch, section: str, name: str, content: str | bytes) -> Path:
    """A configs directory with one block, searched before the shipped one."""
    block = tmp_path / "configs" / section / f"{name}.yaml"
    block.parent.mkdir(parents=True)
    _write(block, content)
    monkeypatch.setenv("WALKCTL_CONFIG_PATH", os.pathsep.join([str(tmp_path / "configs"), str(ROOT / "configs")]))
    return block


def _sweep(tmp_path: Path, body: str) -> Path:
    return _write(tmp_path / "sweep.yaml", f"base: {ROOT / 'experiments' / 'acrobot_pseudo_passive.yaml'}\n{body}")


# ---------------------------------------------------------------- 1. not UTF-8
BINARY = b"\x89HDF\r\n\x1a\n\x00\x00\xff\xfe" + bytes(range(256))


@pytest.mark.parametrize("where", ["experiment", "block", "sweep"])
def test_a_file_that_is_not_utf8_text_is_refused(tmp_path, monkeypatch, where):
    if where == "experiment":
        bad = _write(tmp_path / "exp.yaml", BINARY)
        _refused("simulate", bad, names=bad, says="not UTF-8 text")
    elif where == "block":
        bad = _config_dir(tmp_path, monkeypatch, "robots", "binary", BINARY)
        exp = _write(tmp_path / "exp.yaml", BASE.replace("robot: acrobot", "robot: binary"))
        _refused("simulate", exp, names=bad, says="not UTF-8 text")
    else:
        bad = _write(tmp_path / "sweep.yaml", "name: s\n".encode() + "é".encode("latin-1"))
        _refused("sweep", bad, names=bad, says="not UTF-8 text")
    # valid UTF-8 but control characters (a file of zeros): not text either
    zeros = _write(tmp_path / "zeros.yaml", b"a: \x00\x00\x00\n")
    _refused("simulate", zeros, names=zeros, says="control character")


def test_utf8_text_loads_whatever_the_locale(tmp_path):
    exp = _write(tmp_path / "exp.yaml", BASE + "description: Schrittlänge 0,25 m – µ\n")
    assert load_experiment(exp).config.description == "Schrittlänge 0,25 m – µ"
    # under the C locale the default encoding is ASCII: the readers must say UTF-8 themselves
    env = {**os.environ, "LC_ALL": "C", "PYTHONUTF8": "0", "PYTHONIOENCODING": "utf-8"}
    code = ("import sys; from pathlib import Path; from walkctl.io.yaml_input import read_yaml; "
            "print(ascii(read_yaml(Path(sys.argv[1]), 'the experiment file')['description']))")
    out = subprocess.run([sys.executable, "-c", code, str(exp)], env=env, capture_output=True, text=True, timeout=30)
    assert out.returncode == 0 and out.stdout.strip() == ascii("Schrittlänge 0,25 m – µ"), out.stderr


# ---------------------------------------------------------------- 2. size
@pytest.mark.parametrize("what", ["dev_zero", "large_file"])
def test_a_huge_file_is_refused_with_the_limit(tmp_path, what):
    if what == "dev_zero":
        if not Path("/dev/zero").exists():
            pytest.skip("no /dev/zero")
        bad = Path("/dev/zero")
    else:
        bad = _write(tmp_path / "exp.yaml", b"#" * (MAX_BYTES + 1))  # a comment: valid YAML, only too large
    start = time.perf_counter()
    _refused("simulate", bad, names=bad, says="larger than 1 MiB")
    assert time.perf_counter() - start < 0.5
    sweep = _write(tmp_path / "sweep.yaml", b"#" * (MAX_BYTES + 1))
    _refused("sweep", sweep, names=sweep, says="larger than 1 MiB")


# ---------------------------------------------------------------- 3. nesting
@pytest.mark.parametrize("text", ["[" * 10000 + "]" * 10000, "a: " + "{b: " * 10000 + "1" + "}" * 10000,
                                  "a:\n" + "".join(" " * i + "- \n" for i in range(1, 300))],
                         ids=["flow_lists", "flow_mappings", "block_lists"])
def test_deep_nesting_is_refused_not_a_recursion_error(tmp_path, text):
    bad = _write(tmp_path / "exp.yaml", text)
    _refused("simulate", bad, names=bad, says="nest deeper than 100 levels")
    with pytest.raises(ConfigError, match="nest deeper"):
        load_experiment(bad)


# ---------------------------------------------------------------- 4. aliases
def _bomb(levels: int) -> str:
    lines = ['a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    lines += [f"a{i}: &a{i} [{','.join([f'*a{i - 1}'] * 9)}]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("text", [_bomb(9), _bomb(6), BASE + _bomb(9)], ids=["9_levels", "6_levels", "in_an_experiment"])
def test_an_alias_bomb_is_refused_at_once(tmp_path, text):
    # 9 levels: 9**9 strings in 432 bytes, which used to take minutes and all memory; 6 levels: a 4 MB message
    bad = _write(tmp_path / "exp.yaml", text)
    start = time.perf_counter()
    with pytest.raises(ConfigError, match="expand to more than 10000 values") as err:
        load_experiment(bad)
    assert time.perf_counter() - start < 0.5 and len(str(err.value)) < MAX_MESSAGE
    _refused("simulate", bad, names=bad, says="aliases (*name) expand to more than 10000 values")
    sweep = _sweep(tmp_path, "axes: [{path: controller.theta, values: [1]}]\n" + text.replace(BASE, ""))
    _refused("sweep", sweep, names=sweep, says="expand to more than 10000 values")


def test_recursive_aliases_are_refused_and_small_ones_still_work(tmp_path):
    bad = _write(tmp_path / "exp.yaml", BASE + "plant: &p {x: [*p]}\n")
    _refused("simulate", bad, names=bad, says="refers to a node that contains it")
    ok = _write(tmp_path / "ok.yaml", "robot: &r acrobot\ntrajectory: pseudo_passive\n"
                                     "controller: {kind: analytical, gains: &g [-9, -6, -12, -8]}\n")
    assert load_experiment(ok).config.controller.gains == (-9, -6, -12, -8)


def test_messages_quoting_input_are_bounded(tmp_path):
    many = BASE + "".join(f"unknown_{i}: {'x' * 50}\n" for i in range(5000))
    bad = _write(tmp_path / "exp.yaml", many)
    _refused("simulate", bad, names=bad, says="more errors.)")
    huge = _write(tmp_path / "huge.yaml", BASE.replace("controller: analytical", f"controller: {'y' * 200000}"))
    _refused("simulate", huge, names=huge, says="is not a block name")
    value = _write(tmp_path / "value.yaml", BASE + f"simulation: {{steps: [{', '.join(['1'] * 50000)}]}}\n")
    _refused("simulate", value, names=value, says="simulation.steps")


# ---------------------------------------------------------------- 5. tags
@pytest.mark.parametrize("tag", ["!!python/object/apply:os.system", "!!python/name:os.system",
                                 "!!python/object/new:subprocess.Popen", "!custom"])
def test_a_python_or_custom_tag_is_not_allowed(tmp_path, tag):
    marker = tmp_path / "pwned"
    bad = _write(tmp_path / "exp.yaml", BASE + f"description: {tag} [\"touch {marker}\"]\n")
    _refused("simulate", bad, names=bad, says=f"the tag '{tag}' is not allowed")
    sweep = _sweep(tmp_path, f"name: {tag} [\"touch {marker}\"]\naxes: [{{path: controller.theta, values: [1]}}]\n")
    _refused("sweep", sweep, names=sweep, says="is not allowed")
    assert not marker.exists()


# ---------------------------------------------------------------- 6. non-finite floats
@pytest.mark.parametrize("override", [
    "controller.gains=[.nan, -6, -12, -8]", "controller.gains=[1e300, -6, -12, -8]",
    "controller.normalized_poles=[-.inf, -2, -3]", "controller.normalized_poles=[-1e300, -2, -3]",
    "trajectory.xi2_bracket=[1e300, 1e301]", "simulation.initial_state={q: [.nan, 0], qd: [0, 0]}",
    "simulation.pushes=[{step: 0, impulse: [.inf, 0]}]", "poincare.guess=[.nan, 0, 0, 0]",
    "controller.theta=.nan", "plant={segments: {stance_leg: {mass: .nan}}}",
    "simulation.initial_error.offsets={q_pivot: 1e300}",
])
def test_every_float_must_be_finite_and_bounded(tmp_path, override):
    exp = _write(tmp_path / "exp.yaml", BASE)
    field = override.partition("=")[0]
    out = _refused("simulate", exp, "--set", override, names=exp, says=f"field '{field}")
    assert "finite number" in out


@pytest.mark.parametrize("axis", ["{path: controller.theta, values: [.nan]}",
                                  "{path: controller.theta, grid: {start: 1e300, stop: 1, num: 3}}",
                                  "{path: controller.theta, distribution: uniform, low: -.inf, high: 1, samples: 3}"])
def test_sweep_values_must_be_finite(tmp_path, axis):
    sweep = _sweep(tmp_path, f"axes: [{axis}]\n")
    _refused("sweep", sweep, names=sweep, says="finite number")


def test_every_config_model_checks_its_floats():
    for spec in registry.list_plugins():
        model = spec.config_model()
        assert model is None or issubclass(model, Strict), spec.id


# ---------------------------------------------------------------- 7. YAML 1.2 floats
def test_exponent_numbers_without_a_dot_are_floats(tmp_path):
    assert loads("[1e-8, 2E5, -3e+2, 1.5e3, .5e-1, 1, 1_000, '1e-8', 1e, e5]") == [
        1e-8, 2e5, -300.0, 1500.0, 0.05, 1, 1000, "1e-8", "1e", "e5"]
    sweep = _sweep(tmp_path, "axes: [{path: simulation.atol, values: [1e-8, 2E-9]}]\n")
    loaded = load_sweep(sweep)
    assert loaded.axis_values == [[1e-8, 2e-9]] and all(type(v) is float for v in loaded.axis_values[0])
    assert loaded.overrides_for((1e-8,)) == ("simulation.atol=1e-08",)
    exp = _write(tmp_path / "exp.yaml", BASE + "simulation: {atol: 1e-8}\nplant: {slope: 2E-2}\n")
    config = load_experiment(exp, ["simulation.rtol=1e-7"]).config
    assert config.simulation.atol == 1e-8 and config.simulation.rtol == 1e-7 and config.plant == {"slope": 0.02}


# ---------------------------------------------------------------- 8. block names
@pytest.mark.parametrize("value", ["../../etc/passwd", "/etc/passwd", "{use: ../robots/acrobot}", ".hidden",
                                   "'robots\\\\acrobot'", "{use: [acrobot]}"])
def test_a_block_name_is_no_path(tmp_path, value):
    bad = _write(tmp_path / "exp.yaml", BASE.replace("robot: acrobot", f"robot: {value}"))
    out = _refused("simulate", bad, names=bad, says="is not a block name")
    assert "letters, digits" in out and "WALKCTL_CONFIG_PATH" in out


def test_a_block_given_as_a_path_on_the_command_line_is_refused(tmp_path):
    (tmp_path / "elsewhere").mkdir()
    outside = _write(tmp_path / "elsewhere" / "robot.yaml", "kind: planar_biped\n")
    exp = _write(tmp_path / "exp.yaml", BASE)
    _refused("simulate", exp, "--set", f"robot={outside.with_suffix('')}", names=exp, says="is not a block name")
