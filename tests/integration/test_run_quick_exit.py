"""``axlebox run`` as a process ends without the interpreter's module teardown
(cli.main.QUICK_EXIT_COMMANDS), and loses nothing by it: its output is flushed, the exit
handlers run, the exit status is the command's, and the result file is complete."""

import subprocess
import sys

from axlebox.resultfile import read_result

#: The command line of a process: an exit handler registered first, then ``axlebox``.
PROGRAM = """
import atexit, sys
atexit.register(lambda: print("exit handler ran", flush=True))
from axlebox.cli.main import main
sys.argv = ["axlebox", *sys.argv[1:]]
sys.exit(main())
"""


def _axlebox(*args, cwd):
    return subprocess.run([sys.executable, "-c", PROGRAM, *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=900)


def test_a_finished_run_flushes_runs_exit_handlers_and_leaves_a_complete_file(tmp_path):
    proc = _axlebox("run", "-q", "--duration", "0.002", "-o", "out.nc", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("wrote out.nc: 21 samples over 0.002 s simulated")
    assert lines[-2].startswith("next: axlebox summary out.nc")  # printed before exiting
    assert lines[-1] == "exit handler ran"
    with read_result(tmp_path / "out.nc") as ds:
        assert ds.sizes["time"] == 21
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.nc"]  # no temporary file


def test_a_refused_run_keeps_its_exit_status(tmp_path):
    proc = _axlebox("run", "missing.toml", cwd=tmp_path)
    assert proc.returncode == 2
    assert proc.stderr.startswith("axlebox run: error:")
    assert proc.stdout == "exit handler ran\n"


def test_other_commands_and_in_process_calls_return(tmp_path, capsys):
    from axlebox.cli.main import main
    assert main(["citations"]) == 0  # in-process (tests, scripts): returns, no exit
    proc = _axlebox("citations", cwd=tmp_path)
    assert proc.returncode == 0 and proc.stdout.endswith("exit handler ran\n")


#: A process running ``axlebox`` that reports, at its exit, which modules were loaded.
LOADED_PROGRAM = """
import atexit, sys
def loaded():
    dask = sorted(m for m, module in sys.modules.items()
                  if m.partition(".")[0] == "dask" and module is not None)
    print("xarray loaded:", "xarray" in sys.modules, "| dask modules loaded:", len(dask),
          flush=True)
atexit.register(loaded)
from axlebox.cli.main import main
sys.argv = ["axlebox", *sys.argv[1:]]
sys.exit(main())
"""


def test_run_summary_and_plot_processes_never_load_dask_and_in_process_calls_still_can(
        tmp_path):
    """cli.main.NO_DASK_COMMANDS: ``axlebox run``, ``summary`` and ``plot`` hide dask
    (xarray would import dask.array at its first Variable, ~0.15 s); ``summary`` called
    with its arguments given (as scripts and tests call ``main``) does not, and there the
    same probe finds dask loaded by xarray (so the probe can see it)."""
    run = subprocess.run([sys.executable, "-c", LOADED_PROGRAM, "run", "-q", "--duration",
                          "0.002", "-o", "out.nc"], cwd=tmp_path, capture_output=True,
                         text=True, timeout=900)
    assert run.returncode == 0, run.stderr
    assert run.stdout.splitlines()[-1] == "xarray loaded: True | dask modules loaded: 0"
    with read_result(tmp_path / "out.nc") as ds:
        assert ds.sizes["time"] == 21
    for command in (["summary", "out.nc"], ["plot", "out.nc", "--kind", "polar", "-o", "out.png"]):
        proc = subprocess.run([sys.executable, "-c", LOADED_PROGRAM, *command], cwd=tmp_path,
                              capture_output=True, text=True, timeout=900)
        assert proc.returncode == 0, proc.stderr
        assert proc.stdout.splitlines()[-1] == "xarray loaded: True | dask modules loaded: 0"
    assert (tmp_path / "out.png").stat().st_size > 10_000
    in_process = LOADED_PROGRAM.replace("sys.exit(main())", "sys.exit(main(sys.argv[1:]))")
    summary = subprocess.run([sys.executable, "-c", in_process, "summary", "out.nc"],
                             cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert summary.returncode == 0, summary.stderr
    assert summary.stdout.splitlines()[-1].startswith("xarray loaded: True | dask modules")
    assert not summary.stdout.splitlines()[-1].endswith("loaded: 0")


def test_dask_stays_importable_where_xarray_came_first():
    """Hiding dask once xarray is loaded would break xarray (it caches that dask is
    there), so cli.main._hide_dask then leaves the process as it is (in-process calls,
    tests, the sweeps' workers)."""
    import xarray  # noqa: F401
    from axlebox.cli.main import _hide_dask

    before = sys.modules.get("dask", "absent")
    _hide_dask()
    assert sys.modules.get("dask", "absent") is before
    import dask.array  # noqa: F401
