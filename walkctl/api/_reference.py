"""A tuned reference step: :class:`Reference` and :func:`tune` (``walkctl tune-trajectory``), and the file of a
reference that :func:`~walkctl.api.simulate` and :func:`~walkctl.api.poincare` reuse."""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..io.experiment import LoadedExperiment
from ..io.files.dataset_units import MU_COMPONENT_UNITS, MU_UNITS
from ..io.files.layout import layout_image, write_image, write_layout_file
from ..io.files.reference import reference_layout
from ..io.files.walk import WalkData
from ._common import _attrs, _file_attrs, _optional, _Result
from ._experiment import ExperimentLike, _output, load_experiment

if TYPE_CHECKING:
    import pandas
    import xarray
    from matplotlib.figure import Figure

    from ..trajectories.reference_step import ReferenceStep


class Reference(_Result):
    """A tuned reference step: what ``walkctl tune-trajectory`` writes.

    Attributes
    ----------
    step : ReferenceStep or None
        The reference itself (q, qd, xi, w, tau_ref, mu as functions of time), when tuned in this process.
    """

    kind = "reference"
    data: WalkData

    def __init__(self, data: WalkData, *, path: str | os.PathLike[str] | None = None,
                 image: bytes | Callable[[], bytes] | None = None, loaded: LoadedExperiment | None = None,
                 step: ReferenceStep | None = None) -> None:
        super().__init__(data, path=path, image=image)
        self.loaded = loaded
        self.step = step

    @property
    def period(self) -> float:
        """The step time T [s]."""
        return float(self.data.step_time or math.nan)

    @property
    def step_length(self) -> float:
        """The step length D [m]."""
        return float(self.data.design.get("step_length", math.nan))

    @property
    def xi2_0(self) -> float:
        """The tuned xi2(0) = sigma(0)."""
        return float(self.data.design.get("xi2_0", math.nan))

    @property
    def t(self) -> np.ndarray:
        """Reference times over [0, T] [s]."""
        return self.data.reference["t"]

    @property
    def q(self) -> np.ndarray:
        """Reference joint angles [rad], shape (N, n) (constrained joints on their constraints)."""
        return self.data.reference["q"]

    @property
    def qd(self) -> np.ndarray:
        """Reference joint rates [rad/s], shape (N, n)."""
        return self.data.reference["qd"]

    @property
    def tau(self) -> np.ndarray:
        """The reference input u of the generalized Acrobot [N m]."""
        return self.data.reference["tau"]

    _repr_figure = "reference"

    def _key_numbers(self) -> list[tuple[str, str]]:
        tau = self.tau
        return [("kind", str(self.data.design.get("kind", "?"))), ("step length", f"{self.step_length:.4g} m"),
                ("step time", f"{self.period:.4g} s"), ("xi2(0)", f"{self.xi2_0:.6g}"),
                ("tau_ref", f"[{tau.min():.4g}, {tau.max():.4g}] N m" if tau.size else "-")]

    def _summary(self) -> str:
        tau = self.tau
        span = f", tau_ref in [{tau.min():.3g}, {tau.max():.3g}] N m" if tau.size else ""
        kind = self.data.design.get("kind", "?")
        return f"{kind}, step {self.step_length:.3g} m in {self.period:.3g} s, xi2(0) = {self.xi2_0:.6g}{span}"

    def _figure_functions(self) -> dict[str, Callable[[Any], Figure]]:
        from ..report import figures as F
        from ..report.walk import mu_figures

        def title(what: str) -> str:
            return f"{self.name}: {what}" if self.name else what

        def positions(data: WalkData) -> Figure:
            ref = data.reference
            return F.plot_positions_velocities(ref["t"], ref["q"], ref["qd"], ref["q"], ref["qd"], np.zeros(0),
                                               title=title("reference step"), joint_names=self.reference_joints)

        def torque(data: WalkData) -> Figure:
            ref = data.reference
            return F.plot_torque(ref["t"], ref["tau"], ref["tau"], np.zeros(0),
                                 title=title("reference input u of the generalized Acrobot"))

        return {"reference": positions, "reference_torque": torque, **mu_figures(self.data)}

    @property
    def reference_joints(self) -> list[str]:
        """The joints of the reference's robot, in coordinate order."""
        n = self.q.shape[1] if self.q.ndim == 2 else 0
        return list(self.data.geometry.get("joints") or [f"q{j + 1}" for j in range(n)])

    def to_dataframe(self) -> pandas.DataFrame:
        """The reference sampled over [0, T], one row per sample (index ``time``): ``q_<joint>``, ``qd_<joint>``,
        the input ``u_<i>`` and ``mu1`` .. ``mu3``; ``df.attrs["units"]`` gives the units.

        Returns
        -------
        pandas.DataFrame
        """
        pd = _optional("pandas", "to_dataframe()")
        ref = self.data.reference
        data: dict[str, Any] = {}
        units: dict[str, str] = {}
        for j, name in enumerate(self.reference_joints):
            data[f"q_{name}"], units[f"q_{name}"] = ref["q"][:, j], "rad"
            data[f"qd_{name}"], units[f"qd_{name}"] = ref["qd"][:, j], "rad/s"
        for j in range(ref["tau"].shape[1] if ref["tau"].ndim == 2 else 0):
            data[f"u_{j + 1}"], units[f"u_{j + 1}"] = ref["tau"][:, j], "N m"
        mu = self.data.mu
        if mu is not None and mu.mu.shape == (len(ref["t"]), 3):
            for i in range(3):
                data[f"mu{i + 1}"], units[f"mu{i + 1}"] = mu.mu[:, i], MU_COMPONENT_UNITS[i]
        df = pd.DataFrame(data, index=pd.Index(ref["t"], name="time"))
        df.attrs["units"] = units
        df.attrs["name"] = self.name
        return df

    def to_xarray(self) -> xarray.Dataset:
        """The reference as an xarray Dataset: dimensions ``time`` (over [0, T]), ``joint``, ``input``,
        ``mu_component``;
        variables ``q``, ``qd``, ``u`` and ``mu`` with ``units`` attributes, the design in the attributes.

        Returns
        -------
        xarray.Dataset
        """
        xr = _optional("xarray", "to_xarray()")
        ref = self.data.reference
        data_vars: dict[str, Any] = {
            "q": (("time", "joint"), ref["q"], _attrs("rad", "reference joint angles")),
            "qd": (("time", "joint"), ref["qd"], _attrs("rad/s", "reference joint rates")),
            "u": (("time", "input"), ref["tau"].reshape(len(ref["t"]), -1),
                  _attrs("N m", "reference input u of the generalized Acrobot")),
        }
        mu = self.data.mu
        if mu is not None and mu.mu.shape == (len(ref["t"]), 3):
            data_vars["mu"] = (("time", "mu_component"), mu.mu, _attrs(MU_UNITS, "the functions mu1, mu2, mu3 of "
                                                                              "(5.5)-(5.7)"))
        attrs = _file_attrs(self.data, self.name)
        attrs.update({k: v for k, v in self.data.design.items() if isinstance(v, (str, int, float))})
        coords = {"time": ("time", ref["t"], _attrs("s", "time within the step")),
                  "joint": ("joint", self.reference_joints),
                  "mu_component": ("mu_component", ["mu1", "mu2", "mu3"])}
        return xr.Dataset(data_vars, coords=coords, attrs=attrs)


@contextmanager
def _reference_file(reference: str | os.PathLike[str] | Reference | None) -> Iterator[Path | None]:
    """A file holding ``reference`` for :func:`walkctl.experiment.build` (a temporary one for an in-memory
    :class:`Reference`, removed afterwards)."""
    if reference is None:
        yield None
    elif isinstance(reference, Reference):
        if reference.path is not None and reference.path.is_file():
            yield reference.path
        else:
            with tempfile.TemporaryDirectory(prefix="walkctl-") as tmp:
                yield write_image(Path(tmp) / "reference.h5", reference.image())
    else:
        yield Path(reference)


def tune(experiment: ExperimentLike, *, overrides: Sequence[str] = (),
         output: str | os.PathLike[str] | bool | None = None, overwrite: bool = False) -> Reference:
    """Tune the experiment's reference step: ``walkctl tune-trajectory``.

    Parameters
    ----------
    experiment : str, Path, mapping or LoadedExperiment
        See :func:`load_experiment`.
    overrides : sequence of str
        ``section.field=value`` overrides.
    output : str, Path or bool, optional
        None: write nothing; a path, or True for ``output.path`` with ``_reference``.
    overwrite : bool
        Replace an existing output that holds another result.

    Returns
    -------
    Reference
        ``period``, ``step_length``, ``xi2_0``, the sampled step, and ``.step`` (the
        :class:`~walkctl.trajectories.reference_step.ReferenceStep`); :func:`simulate` takes it as ``reference=``.

    Raises
    ------
    TuningError
        No reference step lands at t = T.

    Examples
    --------
    >>> ref = walkctl.tune("experiments/acrobot_multi_step.yaml")
    >>> walkctl.simulate("experiments/acrobot_multi_step.yaml", reference=ref, steps=3).status
    'completed'
    """
    from ..experiment import build_robot, specs_used
    from ..experiment.build import reference_step

    loaded = load_experiment(experiment, overrides)
    path = _output(loaded, output, "_reference", overwrite)
    reference = reference_step(loaded, build_robot(loaded))
    layout = reference_layout(loaded, reference, specs_used(loaded)[:2])
    if path is not None:
        write_layout_file(path, layout)
    # the file's content as it reads, without writing and reading it back; its bytes made only if saved
    return Reference(WalkData.from_layout(layout, str(path or loaded.config.name)), path=path,
                     image=None if path is not None else lambda: layout_image(layout),
                     loaded=loaded, step=reference)
