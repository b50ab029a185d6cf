"""``walkctl reproduce``: every claim of the thesis that walkctl checks, run and judged from one manifest.

The manifest is a directory of YAML files, one per claim or figure (``experiments/thesis/``). Each quotes the
thesis's passage it tests (``where``, ``page``, ``passage``: the sentence as printed), names the experiment it
runs, what it runs (a walk, a Poincaré analysis, a tuning, an identity of :mod:`.reproduce_checks`, the
saturation study), the quantity it reads off, how the quantity is judged, and the verdict expected when the
judgement holds: ``reproduced``, ``reproduced with a correction`` (the claim holds once a misprint of
``docs/thesis-corrections.md`` is corrected), ``differs`` (our number is not the thesis's, and the entry says
why), ``not comparable`` (an absolute number, N m, m or s, where the thesis gives no robot parameters), or
``extension``: a claim of walkctl's own, whose passage reads ``no passage: project claim``, reported in a
table of its own.

A claim whose judgement fails gets the verdict ``CHANGED`` and the run exits with a code of its own
(:data:`walkctl.cli.exit_codes.REPRODUCTION_CHANGED`): walkctl no longer gives the number the manifest
documents. ``--quick`` runs every claim marked ``quick`` at its ``quick_steps``; the report says which. The
full run walks every walk claim under both ``simulation.reference_end`` settings (:mod:`.reproduce_walk`).
"""

from __future__ import annotations

import math
import os
import time
from concurrent.futures import FIRST_COMPLETED, Future, wait
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Literal, Sequence

from pydantic import Field

from ..exceptions import ConfigError, WalkctlError
from ..fields import Strict
from ..numerics import Array

if TYPE_CHECKING:
    from ..io.experiment import LoadedExperiment

VERDICTS = ("reproduced", "reproduced with a correction", "differs", "not comparable", "extension")
CHANGED = "CHANGED"
#: the passage of a claim the thesis does not make: the row is walkctl's own (verdict ``extension``)
NO_PASSAGE = "no passage: project claim"


class Judge(Strict):
    """How a quantity is judged: every bound given must hold."""

    below: float | None = Field(None, description="the quantity is below this")
    above: float | None = Field(None, description="the quantity is above this")
    equals: float | str | None = Field(None, description="the quantity equals this (a number to 1e-12, or text)")
    expect: bool = Field(False, description="walk claims: the experiment's own expect: field (walks N steps, or "
                                            "falls in step k with a status) at the length run")


class Claim(Strict):
    """One entry of the manifest (one YAML file)."""

    claim: str = Field(description="the thesis's claim, in one or two sentences")
    where: str = Field(description="equation, figure or section, e.g. 'Fig. 4.7' or '(3.8)'")
    passage: str = Field(description="the thesis's sentence(s) the row tests, quoted as printed (elisions as "
                                     "'...'), or 'no passage: project claim' for a claim of walkctl's own")
    page: str = Field("", description="the thesis's page(s) of the passage, as printed on the page (e.g. '45' or "
                                      "'45-46'); empty only for a project claim")
    chapter: int = Field(ge=2, le=7)
    experiment: str = Field(description="experiment file, relative to the manifest directory")
    check: Literal["walk", "poincare", "tune", "identity", "saturation_study"]
    identity: str | None = Field(None, description="check: identity: a name of walkctl.studies.reproduce_checks")
    overrides: list[str] = Field(default_factory=list, description="--set overrides for this claim")
    steps: int | None = Field(None, ge=1, le=100000, description="walk or long-walk steps (default: the "
                                                                   "experiment's)")
    quick: bool = Field(True, description="run in --quick")
    quick_steps: int | None = Field(None, ge=1, le=100000, description="steps in --quick (default: steps)")
    quantity: str = Field(description="what is read off: outcome, steps_completed, peak_torque, "
                                      "spectral_radius, ... or a key of the identity's result")
    judge: Judge
    thesis: str = Field(description="what the thesis says or shows, in words and numbers")
    verdict: Literal["reproduced", "reproduced with a correction", "differs", "not comparable", "extension"]
    why: str = Field("", description="why the verdict (required for differs and not comparable)")
    correction: str | None = Field(None, description="the correction of docs/thesis-corrections.md it needs")
    figure: str | None = Field(None, description="a report figure of the run to show beside the claim")
    reference_end: str = Field("", description="walks: which simulation.reference_end the thesis's own runs "
                                              "correspond to, and why (shown where the two settings differ)")


@dataclass
class ClaimResult:
    """A claim, run: its number, the verdict, and where its result file is."""

    id: str
    claim: Claim
    value: object
    text: str
    passed: bool
    verdict: str
    command: str
    seconds: float
    steps: int | None = None
    result_file: str | None = None
    error: str = ""

    def as_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["claim"] = self.claim.model_dump(mode="json")
        return d


@dataclass
class Manifest:
    directory: Path
    claims: dict[str, Claim] = field(default_factory=dict)


def load_manifest(directory: str | Path) -> Manifest:
    """Every ``*.yaml`` of ``directory`` as a :class:`Claim` (its id is the file's stem).

    Raises
    ------
    ConfigError
        A file that is not a valid claim, or a claim whose experiment does not exist.
    """
    from pydantic import ValidationError

    from ..io.yaml_input import read_yaml

    directory = Path(directory)
    if not directory.is_dir():
        raise ConfigError(f"{directory}: no manifest directory (one YAML file per claim).")
    manifest = Manifest(directory)
    for path in sorted(directory.glob("*.yaml")):
        data = read_yaml(path, "claim")
        try:
            claim = Claim.model_validate(data)
        except ValidationError as exc:
            first = exc.errors()[0]
            raise ConfigError(f"{path}: field '{'.'.join(map(str, first['loc']))}': {first['msg']}.") from None
        if not (directory / claim.experiment).is_file():
            raise ConfigError(f"{path}: field 'experiment': {claim.experiment} does not exist beside the manifest.")
        if claim.verdict in ("differs", "not comparable") and not claim.why:
            raise ConfigError(f"{path}: field 'why': a claim whose verdict is {claim.verdict!r} says why.")
        _check_passage(path, claim)
        manifest.claims[path.stem] = claim
    if not manifest.claims:
        raise ConfigError(f"{directory}: the manifest has no claims (*.yaml).")
    return manifest


def _check_passage(path: Path, claim: Claim) -> None:
    """A thesis claim quotes its passage and page; a project claim says so and is an ``extension``."""
    own = claim.passage.strip() == NO_PASSAGE
    if own != (claim.verdict == "extension"):
        raise ConfigError(f"{path}: field 'passage': a claim with the passage {NO_PASSAGE!r} has the verdict "
                          f"'extension', and only such a claim has it (passage {claim.passage[:60]!r}, verdict "
                          f"{claim.verdict!r}).")
    if not own and not claim.page.strip():
        raise ConfigError(f"{path}: field 'page': a claim that quotes the thesis names the page of its passage.")


def _judge(judge: Judge, value: float | str) -> bool:
    if isinstance(value, float) and math.isnan(value):
        return False
    ok = True
    if judge.below is not None:
        ok &= float(value) < judge.below
    if judge.above is not None:
        ok &= float(value) > judge.above
    if judge.equals is not None:
        ok &= (abs(float(value) - judge.equals) <= 1e-12 if isinstance(judge.equals, float)
               else str(value) == str(judge.equals))
    return bool(ok)


def _bounds(judge: Judge) -> str:
    parts = [f"< {judge.below:g}" if judge.below is not None else "", f"> {judge.above:g}" if judge.above is not None
             else "", f"= {judge.equals}" if judge.equals is not None else ""]
    return f" (judged {' and '.join(p for p in parts if p)})" if any(parts) else ""


def _describe(value: object) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def run_claim(directory: str, claim_id: str, claim_data: dict[str, Any], quick: bool, out_dir: str) -> ClaimResult:
    """Run one claim (in a worker process): never raises for a failing claim, whose error is its result."""
    from ..io.experiment import load_experiment

    claim = Claim.model_validate(claim_data)
    steps = _steps(claim, quick)
    exp = Path(os.path.normpath(Path(directory) / claim.experiment))
    shown = os.path.relpath(exp) if not os.path.relpath(exp).startswith("..") else str(exp)
    verb = {"walk": "simulate", "tune": "tune-trajectory", "saturation_study": "saturation-study"}.get(claim.check,
                                                                                                       claim.check)
    command = " ".join(["walkctl", verb, shown, *(f"--set {o}" for o in claim.overrides),
                        *([f"--steps {steps}"] if steps and claim.check in ("walk", "poincare") else [])])
    if claim.check == "identity":
        args = "".join(", " + o for o in claim.overrides)
        command = f"walkctl.studies.reproduce_checks.{claim.identity}({exp.name}{args})"
    t0 = time.perf_counter()
    result_file = None
    try:
        loaded = load_experiment(exp, list(claim.overrides))
        key = _batch_key(claim, quick)
        if key not in _MEASURED:
            _MEASURED[key] = _RUNNERS[claim.check](loaded, claim, steps, Path(out_dir) / claim_id)
        values, text, result_file = _MEASURED[key]
        values = dict(values)
        if claim.check not in _SHARED:
            _MEASURED.pop(key)
        if claim.check == "walk" and not quick:  # the full run walks under both reference_end settings
            from .reproduce_walk import other_reference_end

            setting = loaded.config.simulation.reference_end
            other, outcome = other_reference_end(exp, list(claim.overrides), setting, steps,
                                                 Path(out_dir) / f"{claim_id}_{setting}_other.h5")
            same = outcome.split(",")[0] == str(values["outcome"])
            text += (f"; with simulation.reference_end: {other}: {outcome}"
                     f"{' (the same)' if same else ' (DIFFERENT from ' + setting + ')'}")
            if not same and claim.reference_end:
                text += f"; the thesis's runs: {claim.reference_end}"
        value = values[claim.quantity]
        passed = _judge(claim.judge, value) if not claim.judge.expect else bool(values["as_expected"])
        if claim.check == "identity":  # the judged number first, with its bound
            text = f"{claim.quantity} = {_describe(value)}{_bounds(claim.judge)}; " + ", ".join(
                f"{k} = {_describe(v)}" for k, v in values.items() if k != claim.quantity)
        return ClaimResult(claim_id, claim, value, text or _describe(value), passed,
                           claim.verdict if passed else CHANGED, command, time.perf_counter() - t0, steps,
                           result_file)
    except (WalkctlError, ValueError, ArithmeticError, KeyError) as exc:
        message = f"{type(exc).__name__}: {exc}"[:400]
        return ClaimResult(claim_id, claim, None, message, False, CHANGED, command, time.perf_counter() - t0,
                           steps, result_file, message)


def _walk(loaded: LoadedExperiment, claim: Claim, steps: int | None, stem: Path) -> tuple[dict[str, Any], str, str]:
    from .reproduce_walk import walk_values

    return walk_values(loaded, steps, stem.with_suffix(".h5"))


def _poincare(loaded: LoadedExperiment, claim: Claim, steps: int | None, stem: Path) -> tuple[dict[str, Any], str, str]:
    import numpy as np

    from ..experiment import run_poincare

    run = run_poincare(loaded, steps=steps if steps is not None else None, workers=1,
                       output=stem.with_suffix(".h5"), overwrite=True)
    r = run.result
    rho = float(r.spectral_radius) if r.converged else math.nan
    values = {"spectral_radius": rho, "converged": float(r.converged), "residual": float(r.residual),
              "stable": "stable" if r.converged and rho < 1 else "unstable" if r.converged else "no fixed point",
              "fitted_rate": float(run.fitted_rate), **long_walk_convergence(run.distances)}
    eig = ", ".join(f"{abs(e):.3g}" for e in sorted(np.asarray(r.eigenvalues), key=abs, reverse=True)[:4])
    text = (f"{values['stable']}: spectral radius {rho:.4g} (|eigenvalues| {eig}), fixed-point residual "
            f"{r.residual:.2g}; long walk of {values['long_walk_steps']:.0f} steps from the initial error: distance "
            f"to the fixed point {values['distance_start']:.3g} -> {values['distance_end']:.3g}, below 1 % of its start "
            f"from step {values['steps_to_1_percent']:g}") if r.converged else f"no fixed point: {r.message}"
    return values, text, str(run.path)


def long_walk_convergence(distances: Array) -> dict[str, float]:
    """The long walk's approach to the fixed point (its distances on the section, one per step): the first
    and last distance, and the first step from which it stays below 1 % of the first (inf: never)."""
    import numpy as np

    d = np.asarray(distances, dtype=float)
    if not d.size or not np.isfinite(d).all() or d[0] <= 0:
        return {"long_walk_steps": float(max(d.size - 1, 0)), "distance_start": math.nan, "distance_end": math.nan,
                "steps_to_1_percent": math.inf}
    above = np.flatnonzero(d >= 0.01 * d[0])
    first = int(above[-1]) + 1 if above.size else 0
    return {"long_walk_steps": float(d.size - 1), "distance_start": float(d[0]), "distance_end": float(d[-1]),
            "steps_to_1_percent": float(first) if first < d.size else math.inf}


def _tune(loaded: LoadedExperiment, claim: Claim, steps: int | None, stem: Path) -> tuple[dict[str, Any], str, str]:
    from ..experiment import tune_trajectory

    run = tune_trajectory(loaded, stem.with_name(stem.name + "_reference.h5"), overwrite=True)
    d = run.reference.describe()
    values = {"landing_error": abs(float(d["landing_error"])), "xi2_0": float(d.get("xi2_0", math.nan)),
              "t_max": float(d["t_max"])}
    a, b = d["w_coeffs"]
    text = f"xi2(0) = {values['xi2_0']:.6g}, w_ref = {a:.4g} + {b:.4g} t, landing error {values['landing_error']:.2g} m"
    return values, text, str(run.path)


#: the checks whose measurement several claims judge: run once per batch (:func:`run_manifest` batches them)
_SHARED = ("identity", "poincare")
#: measurements of the running batch, by :func:`_batch_key` (ch3_involutivity and ch3_relative_degree judge
#: two numbers of one; section 7.2's spectrum and convergence rows two numbers of one Poincare run)
_MEASURED: dict[tuple[Any, ...], tuple[dict[str, Any], str, Any]] = {}


def _identity(loaded: LoadedExperiment, claim: Claim, steps: int | None, stem: Path) -> tuple[dict[str, Any], str, None]:
    from .reproduce_checks import CHECKS

    if claim.identity not in CHECKS:
        raise ConfigError(f"identity {claim.identity!r}: accepted: {', '.join(CHECKS)}.")
    values = CHECKS[claim.identity](loaded)
    return values, ", ".join(f"{k} = {_describe(v)}" for k, v in values.items()), None


def _saturation(loaded: LoadedExperiment, claim: Claim, steps: int | None, stem: Path) -> tuple[dict[str, Any], str, None]:
    from .reproduce_order import judge_study

    return judge_study(loaded, steps or 20)


_RUNNERS: dict[str, Callable[..., tuple[dict[str, Any], str, Any]]] = {
    "walk": _walk, "poincare": _poincare, "tune": _tune, "identity": _identity, "saturation_study": _saturation}


def _steps(claim: Claim, quick: bool) -> int | None:
    return (claim.quick_steps or claim.steps) if quick else claim.steps


def _batch_key(claim: Claim, quick: bool) -> tuple[Any, ...]:
    return (claim.check, claim.experiment, str(claim.identity), tuple(claim.overrides), _steps(claim, quick))


def run_claims(directory: str, batch: Sequence[tuple[str, dict[str, Any]]], quick: bool,
               out_dir: str) -> list[ClaimResult]:
    """Run a batch of claims one after the other in one process (:func:`run_claim` for each); an identity is
    measured once per batch, and forgotten after it."""
    try:
        return [run_claim(directory, i, data, quick, out_dir) for i, data in batch]
    finally:
        _MEASURED.clear()


def _init_worker() -> None:
    from ..numerics.threads import single_threaded_blas

    single_threaded_blas()


def run_manifest(manifest: Manifest, out_dir: str | Path, *, quick: bool = False, workers: int = 2,
                 only: Sequence[str] = (), progress: Callable[[ClaimResult], None] | None = None
                 ) -> list[ClaimResult]:
    """Run the manifest's claims (those of ``only`` if given; in ``--quick`` those marked ``quick``) in
    ``workers`` processes, longest-expected first; results in the manifest's order."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    unknown = sorted(set(only) - set(manifest.claims))
    if unknown:
        raise ConfigError(f"--only {', '.join(unknown)}: no such claim; the manifest has "
                          f"{', '.join(manifest.claims)}.")
    ids = [i for i, c in manifest.claims.items() if (not only or i in only) and (c.quick or not quick)]
    cost = {"saturation_study": 4, "poincare": 3, "walk": 2, "tune": 1, "identity": 1}
    # the claims of one shared measurement run as one batch (the measurement once); every other claim alone
    batches: dict[Any, list[str]] = {}
    for i in sorted(ids, key=lambda i: -cost[manifest.claims[i].check]):
        c = manifest.claims[i]
        batches.setdefault(_batch_key(c, quick) if c.check in _SHARED else i, []).append(i)
    args = [(str(manifest.directory), [(i, manifest.claims[i].model_dump(mode="json")) for i in batch], quick,
             str(out_dir)) for batch in batches.values()]
    results: dict[str, ClaimResult] = {}
    if workers <= 1:
        for a in args:
            for r in run_claims(*a):
                results[r.id] = r
                if progress:
                    progress(r)
    else:
        from ..numerics.processes import process_pool, stop_pool

        pool = process_pool(workers, initializer=_init_worker)
        pending: set[Future[list[ClaimResult]]] = {pool.submit(run_claims, *a) for a in args}
        try:
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for fut in done:
                    for r in fut.result():
                        results[r.id] = r
                        if progress:
                            progress(r)
            pool.shutdown()
        except BaseException:
            stop_pool(pool)
            raise
    return [results[i] for i in ids]
