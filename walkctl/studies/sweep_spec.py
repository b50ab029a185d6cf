"""The sweep file: a base experiment, axes over config fields, and metrics.

::

    name: mass_mismatch
    base: ../acrobot_multi_step.yaml      # relative to this file
    overrides: ["simulation.steps=20"]
    seed: 2026
    combine: product                      # or zip
    axes:
      - {path: plant.leg_mass, distribution: uniform, low: 4.5, high: 5.5, samples: 200}
      - {path: controller.theta, values: [5, 10, 20]}
      - {path: simulation.initial_error.dq1, grid: {start: -0.05, stop: 0.05, num: 41}}
    metrics: [steps_walked, peak_torque, rms_tracking_error]

Monte Carlo samples are drawn from ``SeedSequence([seed, axis index])``, so the
runs and their parameters depend on the file alone, never on the order or the
number of workers.
"""

from __future__ import annotations

import itertools
import json
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal, Sequence, Union

import numpy as np
from pydantic import Discriminator, Field, Tag, ValidationError, model_validator

from ..analysis.metrics import METRICS
from ..exceptions import ConfigError
from ..fields import Strict
from ..io.yaml_input import clip, parse, read_text

if TYPE_CHECKING:
    MetricName = str  # one of METRICS: a Literal built at run time, which a type checker cannot see
else:
    MetricName = Literal[tuple(METRICS)]


class GridSpec(Strict):
    start: float
    stop: float
    num: int = Field(..., ge=1, le=100000)


class GridAxis(Strict):
    """Evenly spaced values of a config field (``numpy.linspace``)."""

    path: str
    grid: GridSpec

    def values(self, seed: int, index: int) -> list[Any]:
        return np.linspace(self.grid.start, self.grid.stop, self.grid.num).tolist()


class ListAxis(Strict):
    """Given values of a config field."""

    path: str
    values_: list[Any] = Field(..., alias="values", min_length=1)

    def values(self, seed: int, index: int) -> list[Any]:
        return list(self.values_)


class RandomAxis(Strict):
    """Monte Carlo samples of a config field."""

    path: str
    distribution: Literal["uniform", "normal", "log_uniform"]
    samples: int = Field(..., ge=1, le=1_000_000)
    low: float | None = None
    high: float | None = None
    mean: float | None = None
    std: float | None = Field(None, ge=0)

    @model_validator(mode="after")
    def _parameters(self) -> "RandomAxis":
        if self.distribution == "normal":
            if self.mean is None or self.std is None:
                raise ValueError("a normal axis needs mean and std")
        elif self.low is None or self.high is None or not self.low < self.high:
            raise ValueError(f"a {self.distribution} axis needs low < high")
        elif self.distribution == "log_uniform" and self.low <= 0:
            raise ValueError("a log_uniform axis needs low > 0")
        return self

    def values(self, seed: int, index: int) -> list[Any]:
        rng = np.random.default_rng(np.random.SeedSequence([seed, index]))
        # _parameters makes sure that the distribution's parameters are given
        if self.distribution == "uniform":
            assert self.low is not None and self.high is not None
            v = rng.uniform(self.low, self.high, self.samples)
        elif self.distribution == "normal":
            assert self.mean is not None and self.std is not None
            v = rng.normal(self.mean, self.std, self.samples)
        else:
            assert self.low is not None and self.high is not None
            v = np.exp(rng.uniform(np.log(self.low), np.log(self.high), self.samples))
        return v.tolist()


def _axis_tag(v: object) -> str:
    if isinstance(v, dict):
        return "grid" if "grid" in v else "list" if "values" in v else "random"
    return "grid" if isinstance(v, GridAxis) else "list" if isinstance(v, ListAxis) else "random"


Axis = Annotated[Union[Annotated[GridAxis, Tag("grid")], Annotated[ListAxis, Tag("list")],
                       Annotated[RandomAxis, Tag("random")]], Discriminator(_axis_tag)]


class SweepSpec(Strict):
    name: str = "sweep"
    description: str = ""
    base: str = Field(..., description="base experiment file, relative to the sweep file")
    overrides: list[str] = Field(default_factory=list, description="--set overrides applied to the base first")
    axes: list[Axis] = Field(..., min_length=1)
    combine: Literal["product", "zip"] = "product"
    seed: int = Field(0, ge=0)
    metrics: list[MetricName] = Field(default_factory=lambda: ["steps_walked", "walked", "peak_torque",
                                                               "rms_tracking_error"])
    keep_trajectories: bool = False
    output: str = Field("results/sweeps/{name}.h5", description="result file; {name} is the sweep's name")


@dataclass(frozen=True)
class Sweep:
    """A validated sweep and its expanded runs."""

    spec: SweepSpec
    source: Path
    base_path: Path
    text: str
    #: ``walkctl sweep --set`` overrides, applied after the file's ``overrides`` and before the axes'
    extra_overrides: tuple[str, ...] = ()

    @property
    def overrides(self) -> tuple[str, ...]:
        """Every override of the base experiment: the file's ``overrides``, then ``--set``'s."""
        return tuple(self.spec.overrides) + self.extra_overrides

    @property
    def axis_values(self) -> list[list[Any]]:
        return [ax.values(self.spec.seed, i) for i, ax in enumerate(self.spec.axes)]

    def runs(self) -> list[tuple[Any, ...]]:
        vals = self.axis_values
        if self.spec.combine == "zip":
            return list(zip(*vals))
        return list(itertools.product(*vals))

    def overrides_for(self, params: tuple[Any, ...]) -> tuple[str, ...]:
        own = tuple(f"{ax.path}={json.dumps(v)}" for ax, v in zip(self.spec.axes, params))
        return self.overrides + own


def load_sweep(path: str | Path, overrides: Sequence[str] = ()) -> Sweep:
    """Read and validate a sweep file; errors name the file and the field.

    ``overrides`` (``walkctl sweep --set``) change the base experiment of every run, after the file's own
    ``overrides``; they are part of the sweep's fingerprint (through the resolved base), so a resumed sweep must
    be given the same ones.
    """
    source = Path(path)
    # bounded, UTF-8 and plain data only (walkctl.io.yaml_input); the text is kept for the fingerprint
    text = read_text(source, "the sweep file")
    data = parse(text, source)
    try:
        spec = SweepSpec.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors()
        parts = [f"field '{clip('.'.join(map(str, e['loc'])))}': {clip(e['msg'], 300)}" for e in errors[:5]]
        more = f" ({len(errors) - 5} more errors)" if len(errors) > 5 else ""
        raise ConfigError(f"{source}: " + "; ".join(parts) + f"{more}. See walkctl/studies/sweep_spec.py for the "
                          f"format.") from None
    base = (source.parent / spec.base).resolve()
    if not base.is_file():
        raise ConfigError(f"{source}: field 'base': no experiment file {base}.")
    sweep = Sweep(spec, source, base, text, tuple(overrides))
    if spec.combine == "zip" and len({len(v) for v in sweep.axis_values}) > 1:
        raise ConfigError(f"{source}: field 'combine': zip needs axes of equal length, got "
                          f"{[len(v) for v in sweep.axis_values]}.")
    return sweep
