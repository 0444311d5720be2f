"""``simulate(scenario) -> xarray.Dataset``: the coupled run from static equilibrium.

The compiled loop (:func:`axlebox.simulation.kernel.advance`) runs in chunks of steps;
between chunks Python reports progress and lets Ctrl-C (KeyboardInterrupt) through.
No Python runs per step.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import xarray as xr

from axlebox import __version__
from axlebox.citations import citation_lines
from axlebox.errors import InputError
from axlebox.resultfile import ResultWriter
from axlebox.results import buffer_sizes as results_buffer_sizes
from axlebox.results import (bytes_per_sample, buffer_shapes, make_dataset,
                             non_finite_variables)
from axlebox.scenario import OUTPUT_CHANNELS, ResolvedScenario, Scenario, resolve
from axlebox.simulation import kernel as ck
from axlebox.simulation.equilibrium import static_equilibrium
from axlebox.simulation.model import CoupledModel, assemble
from axlebox.simulation.threads import Stepper, advance_two_threads, resolve_threads
import axlebox.solver.integrate as time_loop
from axlebox.solver.integrate import SaveAt, Zhai, integrate
from axlebox.solver.output import RunPlan, check_disk_space, check_memory, output_stride
from axlebox.track import kernel as tk
from axlebox.wheelrail import kernel as wk

_SIDES = ("left", "right")


class SimulationError(RuntimeError):
    """The run could not go on (a wheel left its contact table, the state blew up)."""


@dataclasses.dataclass
class RunState:
    """The integrator's state between chunks."""

    X: np.ndarray
    V: np.ndarray
    A: np.ndarray
    A_prev: np.ndarray
    clock: np.ndarray  # float64[8], kernel.T_* indices


def initial_state(model: CoupledModel) -> tuple[RunState, ck.Workspace, object]:
    """Static equilibrium, its accelerations (about zero) and a fresh clock."""
    eq = static_equilibrium(model)
    w = model.workspace()
    A, _ = model.accelerations(eq.X, eq.V, workspace=w)
    clock = time_loop.new_clock()
    return RunState(eq.X.copy(), eq.V.copy(), A, np.zeros_like(A), clock), w, eq


def buffer_sizes(model: CoupledModel) -> dict[str, int]:
    """The size symbols of :data:`axlebox.results.OUTPUT_BUFFERS` for this model."""
    return results_buffer_sizes(model.n_vehicle, model.bearing.rollers_per_row)


def output_channels(model: CoupledModel) -> tuple[str, ...]:
    """The requested channel groups that this model has (no bearings in the rigid model)."""
    return tuple(c for c in model.scenario.output.channels
                 if model.vehicle.bearing_model or c not in ("bearings", "rollers"))


def output_bytes_per_sample(model: CoupledModel) -> int:
    """Memory of one output sample in the buffers of :func:`allocate_outputs` [bytes]."""
    return bytes_per_sample(output_channels(model), buffer_sizes(model))


def allocate_outputs(model: CoupledModel, n: int) -> ck.OutputBuffers:
    """Buffers for n samples; those no requested channel group needs get zero rows (with
    the declared number of dimensions, by which the compiled kernel is typed)."""
    sizes = buffer_sizes(model)
    needed = buffer_shapes(output_channels(model), sizes)
    every = buffer_shapes(OUTPUT_CHANNELS, sizes)
    return ck.OutputBuffers(**{
        name: np.zeros((n, *shape) if shape is not None else (0, *every[name]))
        for name, shape in needed.items()})


def simulate(scenario: Scenario | ResolvedScenario,
             progress: Callable[[float, float], None] | None = None,
             base_dir: str | Path = ".", model: CoupledModel | None = None,
             threads: int | str | None = None) -> xr.Dataset:
    """Run the scenario from static equilibrium; return the result Dataset (in memory).

    ``scenario``: a Scenario (resolved here, once: :func:`axlebox.scenario.resolve`) or a
    resolution.  ``progress(simulated_s, total_s)`` is called between chunks of steps.
    Raises :class:`SimulationError` if a wheel leaves its contact table or the state
    becomes non-finite, KeyboardInterrupt on Ctrl-C (between chunks).  ``threads``: 1, 2
    or "auto" (None: $AXLEBOX_THREADS, else "auto"; :mod:`axlebox.simulation.threads`),
    the same numbers either way.  For long runs use :func:`simulate_to_file`, whose
    memory does not grow with the run length."""
    resolved = resolve(scenario, base_dir)
    plan = resolved.run_plan()
    check_memory(resolved.record_bytes(), "the whole record, held in memory by simulate() "
                 "(simulate_to_file and 'axlebox run' stream it to the file instead)")
    model = assemble(resolved) if model is None else model
    pieces: list[xr.Dataset] = []
    attrs = run_loop(model, plan, plan.n_samples, progress,
                     lambda out, n: pieces.append(_chunk_dataset(model, out, n, plan.stride)),
                     threads)
    ds = pieces[0]
    ds.attrs.update(attrs)
    return ds


def simulate_to_file(scenario: Scenario | ResolvedScenario, path: str | Path,
                     progress: Callable[[float, float], None] | None = None,
                     base_dir: str | Path = ".", model: CoupledModel | None = None,
                     title: str = "", attrs: dict | None = None,
                     resolved: ResolvedScenario | None = None,
                     threads: int | str | None = None) -> Path:
    """Run the scenario and stream its outputs to the NetCDF result file ``path``.

    Outputs go to the file in pieces of :func:`flush_samples` samples as the run goes
    (memory flat in run length), by :func:`stream_to_file`.  The scenario is resolved
    once (:func:`axlebox.scenario.resolve`), unless it is a resolution or ``resolved``
    gives the scenario's (e.g. from :meth:`Scenario.check_inputs`).  ``threads`` as in
    :func:`simulate`.  Returns ``path``."""
    resolved = resolve(scenario if resolved is None else resolved, base_dir)
    plan = resolved.run_plan()
    check_disk_space(path, resolved.record_bytes(resolved.output.precision))
    model = assemble(resolved) if model is None else model
    capacity = flush_samples(model, plan)

    def produce(write_piece: Callable[[xr.Dataset], None]) -> dict:
        return run_loop(model, plan, capacity, progress, lambda out, n: write_piece(
            _chunk_dataset(model, out, n, plan.stride)), threads)

    return stream_to_file(resolved, path, produce, title, attrs)


def stream_to_file(scenario: Scenario | ResolvedScenario, path: str | Path,
                   produce: Callable[[Callable[[xr.Dataset], None]], dict],
                   title: str = "", attrs: dict | None = None) -> Path:
    """Write the pieces a run hands to ``write_piece`` to the result file ``path``.

    ``produce(write_piece)`` runs and returns the global attributes.  The file is written
    under a temporary name and renamed to ``path`` with ``complete`` = 1 only at the end
    (:class:`ResultWriter`); an exception or Ctrl-C leaves nothing.  A piece holding
    non-finite values ends the run: the file is kept as ``NAME.partial.nc``, marked
    partial, and :class:`NonFiniteResult` is raised."""
    output = scenario.output
    with ResultWriter(path, scenario, title, output.precision, output.compression) as writer:
        def write_piece(piece: xr.Dataset) -> None:
            bad = non_finite_variables(piece)
            writer.append(piece)
            if bad:
                partial = partial_path(Path(path))
                writer.finish(complete=False, note=f"non-finite values in {', '.join(bad)}",
                              attrs=attrs, path=partial)
                raise NonFiniteResult(partial, bad)

        run_attrs = produce(write_piece)
        return writer.finish(attrs={**run_attrs, **(attrs or {})})


class NonFiniteResult(SimulationError):
    """The run produced non-finite values; what was computed is in a partial file."""

    def __init__(self, partial: Path, variables: list[str]):
        self.partial = partial
        self.variables = variables
        super().__init__(f"non-finite values in {', '.join(variables)}; written only as "
                         f"{partial}, marked partial")


def partial_path(output: Path) -> Path:
    """Where a result with non-finite values is kept: OUT.partial.nc."""
    return output.with_name(f"{output.stem}.partial{output.suffix or '.nc'}")


#: Target memory of the output buffers of a streamed run [bytes]: one piece of the file.
FLUSH_BYTES = 16 * 2**20


def flush_samples(model: CoupledModel, plan: RunPlan) -> int:
    """Samples per piece written to the file: about :data:`FLUSH_BYTES` of buffers, at
    least one chunk of steps' worth."""
    per_chunk = time_loop.CHUNK_STEPS // plan.stride + 1
    target = max(per_chunk, FLUSH_BYTES // max(output_bytes_per_sample(model), 1))
    return min(target, plan.n_samples)


@dataclasses.dataclass
class CoupledSystem:
    """The coupled vehicle-bearing-contact-track model as a system of
    :func:`axlebox.solver.integrate.integrate`: it starts from the static equilibrium and
    advances with the compiled :func:`axlebox.simulation.kernel.advance`."""

    model: CoupledModel
    workspace: ck.Workspace | None = None
    equilibrium_residual: float = math.nan
    threads: int | str = 1  # 1, 2 or "auto" (axlebox.simulation.threads)
    stepper: Stepper | None = None

    def allocate(self, saveat: SaveAt, n_samples: int) -> ck.OutputBuffers:
        return allocate_outputs(self.model, n_samples)

    def start(self) -> RunState:
        state, self.workspace, eq = initial_state(self.model)
        self.equilibrium_residual = eq.residual
        return state

    def record_initial(self, state: RunState, out: ck.OutputBuffers) -> None:
        ck.record_sample(self.model.arrays, self.workspace, state.X, state.V, state.A, 0.0,
                         0.0, out, 0)

    def advance(self, state: RunState, scheme: Zhai, dt: float, n_steps: int, stride: int,
                record_from: float, out: ck.OutputBuffers, out_index: np.ndarray) -> int:
        def args(n):
            return (self.model.arrays, self.workspace, state.X, state.V, state.A,
                    state.A_prev, state.clock, dt, scheme.psi, scheme.phi, n, stride,
                    record_from, out, out_index)
        if self.stepper is None:
            threads = self.threads if ck.pair_possible(self.model.arrays) else 1
            self.stepper = Stepper(threads, lambda n: ck.advance(*args(n)),
                                   lambda n: advance_two_threads(args(n)))
        return self.stepper.advance(n_steps)

    def failure(self, state: RunState, status: int) -> Exception:
        if status == ck.STATUS_PARTNER_LOST:
            return SimulationError("the two-thread step lost its partner thread (no answer "
                                   "for several seconds); run with threads = 1")
        return SimulationError(_failure(self.model, status, state.clock))

    def attributes(self, state: RunState) -> dict:
        stride = output_stride(self.model.scenario.run.dt, self.model.scenario.output.rate)
        attrs = run_attributes(self.model, self.equilibrium_residual, stride)
        if self.stepper is not None:
            attrs["stepping_threads"] = self.stepper.used
        return attrs


def run_loop(model: CoupledModel, plan: RunPlan, capacity: int,
             progress: Callable[[float, float], None] | None,
             flush: Callable[[ck.OutputBuffers, int], None],
             threads: int | str | None = None) -> dict:
    """The coupled run of ``plan`` by :func:`axlebox.solver.integrate.integrate` (Zhai's
    scheme, outputs at the scenario's rate after the settle time); buffers of
    ``capacity`` samples go to ``flush(out, n)``; ``threads`` as in :func:`simulate`.
    Returns the run's global attributes."""
    run = model.scenario.run
    saveat = SaveAt(output_channels(model), model.scenario.output.rate, run.settle_time)
    system = CoupledSystem(model, threads=resolve_threads(threads))
    _, attrs = integrate(system, Zhai(), run.dt, plan.total_steps, saveat,
                         flush, progress, capacity)
    return attrs


def _failure(model: CoupledModel, status: int, clock: np.ndarray) -> str:
    t = clock[ck.T_STATUS_T]
    if status == ck.STATUS_OUT_OF_TABLE:
        wheel = int(clock[ck.T_STATUS_WHEEL]) - 1
        lo, hi = model.contact.lateral_range
        return (f"wheelset {wheel // 2 + 1} {_SIDES[wheel % 2]} wheel left the contact table "
                f"({lo * 1e3:.0f} .. {hi * 1e3:.0f} mm lateral) at t = {t:.5f} s: flange "
                "climbing, derailment or a numerical instability")
    return (f"the state became non-finite at t = {t:.5f} s: numerical instability (reduce dt "
            f"below {model.scenario.run.dt:g} s, or check extreme parameter values)")


def _per_wheel(values: np.ndarray) -> np.ndarray:
    """(n, 8, ...) in wheel order k = 2 (wheelset - 1) + side -> (n, 4, 2, ...)."""
    return values.reshape(values.shape[0], 4, 2, *values.shape[2:])


def _chunk_dataset(model: CoupledModel, out: ck.OutputBuffers, n: int,
                   stride: int) -> xr.Dataset:
    """The result Dataset (schema of :mod:`axlebox.results`) of the first n rows of the
    buffers: the requested channel groups only (copies: the buffers are reused)."""
    names = list(model.vehicle.dof_names)
    units = ["m" if name.rsplit(".", 1)[1] in ("X", "Y", "Z") else "rad" for name in names]
    channels = output_channels(model)
    data: dict[str, np.ndarray] = {}
    if "vehicle" in channels:
        translation = np.array([u == "m" for u in units])
        acc = out.acceleration[:n]
        data.update({
            "displacement": out.displacement[:n], "velocity": out.velocity[:n],
            "acceleration": acc,
            "acceleration_g": np.where(translation[None, :],
                                       acc / model.vehicle.params.gravity, np.nan)})
    if "contact" in channels:
        # the contact output's slots as the result variables they feed (wk.CONTACT_OUTPUT)
        contact = _per_wheel(out.contact[:n])
        data.update({variable: contact[..., wk.CONTACT_OUTPUT.where(variable)]
                     for variable in wk.CONTACT_OUTPUT.keyed()})
        data["radius_deviation"] = _per_wheel(out.delta_r[:n])
    if "track" in channels:
        data.update({
            "rail_displacement": np.stack([np.zeros((n, 4, 2)),
                                           _per_wheel(out.rail_kin[:n, :, tk.V]),
                                           _per_wheel(out.rail_kin[:n, :, tk.W])], axis=-1),
            "fastener_force": _per_wheel(out.fastener_force[:n]),
            "slab_displacement": _per_wheel(out.slab_disp[:n])})
    if "bearings" in channels:
        data.update({"bearing_force": _per_wheel(out.bearing_force[:n]),
                     "bearing_displacement": _per_wheel(out.bearing_disp[:n]),
                     "cage_angle": _per_wheel(out.cage_angle[:n])})
    if "rollers" in channels:
        z = model.bearing.rollers_per_row
        cage = _per_wheel(out.cage_angle[:n])
        data.update({
            "roller_outer_force": _per_wheel(out.q_outer[:n]),
            "roller_inner_force": _per_wheel(out.q_inner[:n]),
            "roller_flange_force": _per_wheel(out.q_flange[:n]),
            "roller_azimuth": np.mod(cage[..., None] + 2 * np.pi * np.arange(z) / z,
                                     2 * np.pi)})
    data = {k: np.array(v, copy=True, order="C") for k, v in data.items()}
    return make_dataset(out.time[:n].copy(), names, units, model.bearing.rollers_per_row, data)


def run_attributes(model: CoupledModel, equilibrium_residual: float, stride: int) -> dict:
    """The global attributes of a run's result."""
    scenario = model.scenario
    return {
        "title": f"axlebox run '{scenario.name}'",
        "axlebox_version": __version__,
        "speed_m_per_s": scenario.run.speed,
        "time_step_s": scenario.run.dt,
        "output_rate_Hz": 1.0 / (stride * scenario.run.dt),
        "settle_time_s": scenario.run.settle_time,
        "bearing_model": scenario.bearing.model,
        "rolling_radius_m": model.rolling_radius,
        "spin_speed_rad_per_s": model.arrays.spin_speed,
        "track_length_m": model.track.length,
        "track_moving_window": int(model.plan.window),
        "track_dof": model.track.n_dof,
        **model.margin_attributes(),
        "stability_limit_dt_s": model.dt_critical,
        "static_equilibrium_residual_m_per_s2": equilibrium_residual,
        "references": "; ".join(citation_lines()),
    }
