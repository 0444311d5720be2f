"""Parameter studies (axlebox.study, axlebox sweep): sweep files, case expansion, the local
process pool and a real dask.distributed LocalCluster on loopback, resume after a kill,
worker deaths retried, the summary Dataset and its plots.

Cases are tiny (0.01 s simulated, 1 kHz output): the checks are about bookkeeping, plus
two physical cross-checks that can fail: a polygon of amplitude 0 gives the same roller
forces as a round wheel (relative 1e-9), and a 0.1 mm order-19/20 polygon at 300 km/h
raises the maximum roller-outer force above the round wheel's by more than 5 %.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import netCDF4
import numpy as np
import pytest

from axlebox.cli.main import main
from axlebox.errors import InputError
from axlebox.study import compute_case, load_sweep, read_summary, run_sweep, sweep_from_dict

BASE = """
[base]
name = "tiny"
[[base.wheels]]
wheelset = 1
side = "both"
kind = "polygon"
harmonics = [{ order = 20, amplitude = { value = 0.1, unit = "mm" } }]
[base.run]
speed = { value = 300, unit = "km/h" }
duration = 0.01
[base.output]
rate = 1000
channels = ["vehicle", "bearings", "rollers", "contact"]
"""


def write_sweep(tmp_path: Path, body: str, name: str = "sweep.toml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(body) + BASE)
    return path


def error_of(tmp_path, body) -> str:
    with pytest.raises(InputError) as info:
        load_sweep(write_sweep(tmp_path, body))
    message = str(info.value)
    assert "\n" not in message
    return message


# --- sweep files and case expansion (no runs) ---------------------------------------


def test_axis_naming_an_unknown_field_gets_the_closest_name(tmp_path):
    message = error_of(tmp_path, """
        [[axes]]
        field = "run.sped"
        values = [10.0, 20.0]
    """)
    assert "run.sped" in message and "did you mean 'speed'" in message
    message = error_of(tmp_path, """
        [[axes]]
        field = "bearing.parameters.radial_clearence"
        values = [0.0, 1e-5]
    """)
    assert "did you mean 'radial_clearance'" in message
    message = error_of(tmp_path, """
        [[axes]]
        field = "wheels[2].harmonics[1].order"
        values = [1, 2]
    """)
    assert "wheels" in message and "1 entry" in message and "[2]" in message


def test_every_case_is_validated_up_front(tmp_path):
    message = error_of(tmp_path, """
        [[axes]]
        field = "run.speed"
        values = [{ value = 300, unit = "km/h" }, { value = -5, unit = "km/h" }]
    """)
    assert "case" in message and "'run.speed'" in message and "greater than 0" in message
    message = error_of(tmp_path, """
        [[axes]]
        field = "run.speed"
        values = [{ value = 300, unit = "mph" }]
    """)
    assert "mph" in message and "km/h" in message
    message = error_of(tmp_path, """
        [[axis]]
        field = "run.speed"
        values = [10.0]
    """)
    assert "did you mean 'axes'" in message


def test_grid_expansion_si_coordinates_and_identity(tmp_path):
    sweep = load_sweep(write_sweep(tmp_path, """
        name = "grid"
        [[axes]]
        field = "wheels[1].harmonics[1].amplitude"
        grid = { start = 0, stop = 0.1, num = 3, unit = "mm" }
        [[axes]]
        field = "run.speed"
        grid = { start = 100, stop = 300, step = 100, unit = "km/h" }
        [[axes]]
        field = "wheels[1].harmonics[1].order"
        values = [19, 20]
    """))
    assert sweep.shape == (3, 3, 2)
    assert [a.dimension for a in sweep.axes] == ["amplitude", "speed", "order"]
    assert np.allclose(sweep.axes[0].coordinates, [0.0, 5e-5, 1e-4], rtol=0, atol=1e-15)
    assert np.allclose(sweep.axes[1].coordinates, [100 / 3.6, 200 / 3.6, 300 / 3.6])
    assert sweep.axes[2].coordinates == [19, 20] and sweep.axes[1].display_unit == "km/h"
    case = sweep.cases[1 * 6 + 2 * 2 + 1]  # C order: amplitude 2nd, speed 3rd, order 2nd
    assert case.index == (1, 2, 1)
    assert case.scenario.run.speed == pytest.approx(300 / 3.6)
    assert case.scenario.wheels[0].harmonics[0].amplitude == pytest.approx(5e-5)
    assert case.scenario.wheels[0].harmonics[0].order == 20
    assert len({c.key for c in sweep.cases}) == 18
    # the same grid point in another sweep (other name, other axis order) is the same case
    again = load_sweep(write_sweep(tmp_path, """
        name = "other"
        [[axes]]
        field = "run.speed"
        values = [{ value = 300, unit = "km/h" }]
        [[axes]]
        field = "wheels[1].harmonics[1].amplitude"
        values = [5e-5]
    """, "other.toml"))
    assert again.cases[0].key == case.key


# --- running ----------------------------------------------------------------------------

SMALL_SWEEP = """
    name = "small"
    channels = ["bearings"]
    [[axes]]
    field = "wheels[1].harmonics[1].order"
    values = [19, 20]
    [[axes]]
    field = "run.speed"
    values = [{ value = 100, unit = "km/h" }, { value = 300, unit = "km/h" }]
    [[references]]
    name = "round"
    fields = { wheels = [] }
"""


@pytest.fixture(scope="module")
def cluster():
    """A real dask.distributed LocalCluster on loopback (threads in this process)."""
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, host="127.0.0.1",
                      protocol="tcp", dashboard_address=":0") as local:
        assert local.scheduler_address.startswith("tcp://127.0.0.1:")
        yield local


def test_sweep_on_a_local_cluster_summary_and_plots(tmp_path, cluster):
    sweep = load_sweep(write_sweep(tmp_path, SMALL_SWEEP))
    out = tmp_path / "out"
    events = []
    report = run_sweep(sweep, out, scheduler=cluster.scheduler_address, progress=events.append)
    assert report.computed == 5 and report.failed == 0 and "dask cluster" in report.runner
    assert sorted(e.kind for e in events if e.kind == "done") == ["done"] * 5
    running = [e for e in events if e.kind == "running"]  # progress inside the cases
    assert {e.case.key for e in running} == {c.key for c in sweep.cases}
    assert all(0 <= e.simulated_s <= e.total_s for e in running)
    summary = read_summary(out)
    assert summary.attrs["complete"] == 1 and summary.attrs["cases_done"] == 5
    assert dict(summary["max_roller_outer_force_N"].sizes) == {"order": 2, "speed": 2}
    assert (summary["status"].values == "done").all()
    force = summary["max_roller_outer_force_N"]
    round_wheel = float(summary["reference_max_roller_outer_force_N"].sel(reference="round"))
    assert np.isfinite(force.values).all()
    assert (force.sel(speed=300 / 3.6, method="nearest") > 1.05 * round_wheel).all()
    # each case file: complete, its scenario embedded, only the kept channels
    for name in summary["case_file"].values.ravel():
        with netCDF4.Dataset(out / name) as nc:
            assert nc.complete == 1 and "bearing_force" in nc.variables
            assert "roller_outer_force" not in nc.variables
    # rerun: nothing computed; with one case file gone, through a scheduler file (as
    # dask-jobqueue or 'dask scheduler --scheduler-file' write it): that case only
    again = run_sweep(sweep, out, scheduler=cluster.scheduler_address)
    assert again.computed == 0 and again.skipped == 5 and again.runner == "nothing to run"
    (out / summary["case_file"].values[0, 0]).unlink()
    (tmp_path / "scheduler.json").write_text(json.dumps({"address": cluster.scheduler_address}))
    again = run_sweep(sweep, out, scheduler=str(tmp_path / "scheduler.json"))
    assert again.computed == 1 and again.skipped == 4
    assert read_summary(out)["max_roller_outer_force_N"].equals(force)  # deterministic
    # plots through the command line
    for kind in ("speed", "surface"):
        png = tmp_path / f"{kind}.png"
        assert main(["sweep-plot", str(out), "--kind", kind, "-o", str(png)]) == 0
        assert png.stat().st_size > 10_000
    from axlebox.plotting.study import plot_against_order

    assert plot_against_order(summary.isel(speed=[1]), tmp_path / "order.png").is_file()


def test_amplitude_zero_polygon_equals_the_round_wheel(tmp_path, cluster):
    sweep = load_sweep(write_sweep(tmp_path, """
        name = "zero"
        [[axes]]
        field = "wheels[1].harmonics[1].amplitude"
        values = [0.0]
        [[references]]
        name = "round"
        fields = { wheels = [] }
    """))
    report = run_sweep(sweep, tmp_path / "out", scheduler=cluster.scheduler_address)
    zero = report.summary["max_roller_outer_force_per_axlebox_N"].isel(amplitude=0).values
    round_wheel = report.summary["reference_max_roller_outer_force_per_axlebox_N"].isel(
        reference=0).values
    np.testing.assert_allclose(zero, round_wheel, rtol=1e-9)


def test_a_failing_case_is_recorded_with_its_error_without_retry(tmp_path, cluster):
    sweep = load_sweep(write_sweep(tmp_path, """
        name = "short"
        [[axes]]
        field = "run.duration"
        values = [0.01, 0.002]   # 0.002 s at 1 kHz: 3 samples, too few for a summary
    """))
    report = run_sweep(sweep, tmp_path / "out", scheduler=cluster.scheduler_address)
    summary = report.summary
    assert list(summary["status"].values) == ["done", "failed"] and report.retried == 0
    assert list(summary["attempts"].values) == [1, 1]
    assert "InputError" in str(summary["error"].values[1]) and "at least 4" in str(
        summary["error"].values[1])
    assert summary.attrs["complete"] == 0 and "1 failed" in summary.attrs["incomplete_reason"]
    assert np.isfinite(float(summary["max_roller_outer_force_N"].values[0]))
    retried = run_sweep(sweep, tmp_path / "out", scheduler=cluster.scheduler_address,
                        retry_failed=True)
    assert retried.computed == 0 and retried.failed == 1 and retried.skipped == 1


def test_resume_after_a_kill_computes_every_case_exactly_once(tmp_path, cluster):
    sweep_file = write_sweep(tmp_path, """
        name = "resume"
        [[axes]]
        field = "run.speed"
        values = [{ value = 100, unit = "km/h" }, { value = 150, unit = "km/h" },
                  { value = 200, unit = "km/h" }, { value = 250, unit = "km/h" }]
    """)
    out = tmp_path / "out"
    process = subprocess.Popen(
        [sys.executable, "-m", "axlebox.cli.main", "sweep", str(sweep_file), "-o", str(out),
         "--workers", "1"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
        start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while not list((out / "cases").glob("case-*.nc")):
            assert process.poll() is None, process.stderr.read().decode()
            assert time.monotonic() < deadline, "no case finished within 60 s"
            time.sleep(0.05)
    finally:
        os.killpg(process.pid, signal.SIGKILL)  # the sweep and its pool worker
        process.wait()
    first = {p.name: p.stat().st_mtime_ns for p in (out / "cases").glob("case-*.nc")}
    assert 1 <= len(first) < 4
    report = run_sweep(load_sweep(sweep_file), out, scheduler=cluster.scheduler_address)
    assert report.skipped == len(first) and report.computed == 4 - len(first)
    journal = [json.loads(line) for line in (out / "journal.jsonl").read_text().splitlines()]
    done = [e["key"] for e in journal if e["event"] == "done"]
    assert sorted(done) == sorted({c.key for c in load_sweep(sweep_file).cases})  # once each
    assert {p: (out / "cases" / p).stat().st_mtime_ns for p in first} == first  # untouched
    summary = read_summary(out)
    assert summary.attrs["complete"] == 1 and np.isfinite(summary["max_roller_outer_force_N"]).all()
    assert not list((out / "cases").glob(".*tmp*"))


def crashing_case(scenario_toml: str, channels: list[str], progress=None):
    """Runs in a pool worker: kills the worker at 150 km/h on the first attempt, at
    200 km/h always; otherwise the real case."""
    marker = Path(os.environ["AXLEBOX_TEST_MARKERS"])
    speed = round(sweep_speed(scenario_toml) * 3.6)
    if speed == 200 or (speed == 150 and not (marker / "150").exists()):
        (marker / str(speed)).touch()
        os._exit(7)
    return compute_case(scenario_toml, channels, progress)


def sweep_speed(scenario_toml: str) -> float:
    import tomllib

    return tomllib.loads(scenario_toml)["run"]["speed"]


def test_local_pool_retries_a_dead_worker_then_records_the_failure(tmp_path, monkeypatch):
    monkeypatch.setenv("AXLEBOX_TEST_MARKERS", str(tmp_path))
    sweep = load_sweep(write_sweep(tmp_path, """
        name = "crash"
        retries = 1
        [[axes]]
        field = "run.speed"
        values = [{ value = 100, unit = "km/h" }, { value = 150, unit = "km/h" },
                  { value = 200, unit = "km/h" }]
    """))
    events = []
    report = run_sweep(sweep, tmp_path / "out", workers=1, case_function=crashing_case,
                       progress=events.append)
    assert any(e.kind == "running" and e.case.label == "speed=100 km/h" for e in events)
    summary = report.summary
    assert report.failed == 1 and report.computed == 2 and report.retried == 2
    assert list(summary["status"].values) == ["done", "done", "failed"]
    assert list(summary["attempts"].values) == [1, 2, 2]
    assert "worker died" in str(summary["error"].values[2])
    assert summary.attrs["complete"] == 0 and summary.attrs["cases_failed"] == 1
    assert np.isfinite(summary["max_roller_outer_force_N"].values[:2]).all()
    assert np.isnan(summary["max_roller_outer_force_N"].values[2])
    # a rerun skips the failed case unless asked to retry it
    again = run_sweep(sweep, tmp_path / "out", workers=1, case_function=crashing_case)
    assert again.computed == 0 and again.failed == 1


def test_dask_worker_death_is_retried_then_recorded(tmp_path, monkeypatch):
    """A LocalCluster of worker processes (nanny-restarted after a death); dask's own
    retries are off (allowed-failures 0), so each death reaches the sweep as KilledWorker."""
    import dask
    from distributed import LocalCluster

    monkeypatch.setenv("AXLEBOX_TEST_MARKERS", str(tmp_path))
    sweep = load_sweep(write_sweep(tmp_path, """
        name = "crash-dask"
        [[axes]]
        field = "run.speed"
        values = [{ value = 100, unit = "km/h" }, { value = 150, unit = "km/h" },
                  { value = 200, unit = "km/h" }]
    """))
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}), \
            LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                         dashboard_address=":0") as local:
        report = run_sweep(sweep, tmp_path / "out", scheduler=local.scheduler_address,
                           case_function=crashing_case)
    summary = report.summary
    assert list(summary["status"].values) == ["done", "done", "failed"]
    assert summary["attempts"].values[1:].tolist() == [2, 2]
    assert "KilledWorker" in str(summary["error"].values[2])


def test_cli_errors_are_one_line(tmp_path, capsys):
    bad = write_sweep(tmp_path, """
        [[axes]]
        field = "wheels[1].harmonics[1].ampltude"
        values = [0.0]
    """)
    assert main(["sweep", str(bad), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "did you mean 'amplitude'" in err
    good = write_sweep(tmp_path, SMALL_SWEEP, "good.toml")
    assert main(["sweep", str(good), "-o", str(tmp_path / "o2"), "--workers", "2",
                 "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert "--workers and --scheduler" in capsys.readouterr().err
    assert main(["sweep", str(good), "-o", str(tmp_path / "o3"), "--dry-run"]) == 0
    assert "5 cases, all validated" in capsys.readouterr().out


def test_study_example_files_expand(tmp_path):
    examples = Path(__file__).resolve().parents[2] / "examples"
    study4 = load_sweep(examples / "study4_amplitude_speed.toml")
    assert study4.shape == (6, 7) and len(study4.unique_cases()) == 42
    assert study4.axes[1].coordinates[0] == pytest.approx(50 / 3.6)
    assert study4.axes[1].coordinates[-1] == pytest.approx(350 / 3.6)
    assert study4.axes[0].coordinates[-1] == pytest.approx(1e-4)
    study5 = load_sweep(examples / "study5_orders.toml")
    assert study5.axes[0].coordinates == [1, 2, 3, 4, 17, 18, 19, 20, 21]
    assert study5.reference_cases[0].scenario.wheels == []
    assert sweep_from_dict({"base": {}, "axes": [{"field": "run.speed", "values": [50.0]}]})


def test_a_case_written_but_not_journaled_is_journaled_done_on_resume(tmp_path):
    """A sweep killed between a case's atomic file write and its journal line (or in the
    middle of a journal line) leaves a complete case file that the journal does not call
    done; the resume records it done once, as recovered, and skips it."""
    sweep = load_sweep(write_sweep(tmp_path, """
        name = "recover"
        [[axes]]
        field = "run.speed"
        values = [{ value = 100, unit = "km/h" }]
    """))
    out = tmp_path / "out"
    assert run_sweep(sweep, out, workers=1).computed == 1
    journal = out / "journal.jsonl"
    kept = [line for line in journal.read_text().splitlines()
            if json.loads(line)["event"] != "done"]
    journal.write_text("\n".join(kept) + '\n{"utc": "2026-12-21T20:3')  # torn by a kill
    again = run_sweep(sweep, out, workers=1)
    assert again.computed == 0 and again.skipped == 1
    events = [json.loads(line) for line in journal.read_text().splitlines()[len(kept) + 1:]]
    assert [e["event"] for e in events] == ["done", "skipped"]
    assert "recovered" in events[0] and events[0]["key"] == sweep.unique_cases()[0].key
    third = run_sweep(sweep, out, workers=1)  # now journaled: no second "done"
    assert third.skipped == 1
    assert journal.read_text().splitlines()[-1].count('"event": "skipped"') == 1
    assert sum('"event": "done"' in line for line in journal.read_text().splitlines()) == 1
