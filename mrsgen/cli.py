"""The `mrsgen` command: thin click wrappers over the library."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from functools import wraps
from pathlib import Path
from typing import TYPE_CHECKING, Any, ParamSpec, TypeVar

import click

from .spec import Spec, SpecError, load_spec

if TYPE_CHECKING:
    from .codegen.targets import Target
    from .loop.faults import Faults

_P = ParamSpec("_P")
_R = TypeVar("_R")
_F = TypeVar("_F", bound=Callable[..., Any])


def _one_line_errors(fn: Callable[_P, _R]) -> Callable[_P, _R]:
    """Spec errors become one line and exit status 2; solver build errors exit 1. No tracebacks."""

    @wraps(fn)
    def run(*args: _P.args, **kwargs: _P.kwargs) -> _R:
        from .codegen import CompileError

        try:
            return fn(*args, **kwargs)
        except SpecError as err:
            click.echo(str(err), err=True)
            sys.exit(2)
        except CompileError as err:
            click.echo(f"mrsgen: {str(err).splitlines()[0]}", err=True)
            sys.exit(1)

    return run


#: the optional dependencies: the module a command imports -> the extra that installs it
EXTRAS = {"cyclonedds": "field", "rosbags": "bag", "distributed": "cluster"}


def require(command: str, module: str) -> None:
    """A missing optional dependency: one line naming the extra, exit status 2."""
    import importlib

    try:
        importlib.import_module(module)
    except ImportError:
        click.echo(f"mrsgen {command}: needs {module}: pip install 'mrsgen[{EXTRAS[module]}]'",
                   err=True)
        sys.exit(2)


def bag_option(fn: _F) -> _F:
    """The --bag option of the commands that can record a run (one definition, one help text)."""
    return click.option("--bag", "bag_dir", type=click.Path(file_okay=False), default=None,
                        help="Also write the run as a rosbag2 (MCAP) in this new directory "
                        "(pip install 'mrsgen[bag]').")(fn)


def _check_bag(command: str, bag_dir: str | None) -> Path | None:
    if bag_dir is None:
        return None
    require(command, "rosbags")
    if Path(bag_dir).exists():
        click.echo(f"mrsgen {command}: --bag {bag_dir}: exists (a recording goes into a new "
                   "directory)", err=True)
        sys.exit(2)
    return Path(bag_dir)


SPEC_ARG = click.argument("spec_path", metavar="SPEC", type=click.Path(dir_okay=False))


class FiniteRange(click.FloatRange):
    """A float range of finite numbers (click's FloatRange lets NaN through, and inf where
    the range is open)."""

    def convert(self, value: Any, param: click.Parameter | None,
                ctx: click.Context | None) -> Any:
        """click's conversion, then refused unless finite."""
        import math

        number = super().convert(value, param, ctx)
        if not math.isfinite(number):
            self.fail(f"{value!r} is not a finite number.", param, ctx)
        return number


PROBABILITY = FiniteRange(0.0, 1.0)
SECONDS = FiniteRange(min=0.0)


def fault_options(fn: _F) -> _F:
    """The faults injected into the estimators' inputs, seeded with the run (loop.faults.Faults):
    per robot and sample --outliers, --dropouts, --odometry-dropouts; once a run, after the
    start-up, --odometry-gap, --measurement-gap, --bias-burst."""
    for name, kind, what in (
            ("bias-burst", click.IntRange(min=0), "N consecutive range readings of one robot "
             "off by the same 2-5 m (seeded robot, amount, sign and start; 0: none)."),
            ("measurement-gap", SECONDS, "Every robot's measurements missing for S seconds "
             "from a seeded time after the start-up (0: none)."),
            ("odometry-gap", SECONDS, "One robot's odometry missing for S seconds from a "
             "seeded time after the start-up (the robot seeded; with --measurement-gap the "
             "same start; 0: none)."),
            ("odometry-dropouts", PROBABILITY, "Fraction of robot odometry samples missing."),
            ("dropouts", PROBABILITY, "Fraction of measurements missing."),
            ("outliers", PROBABILITY, "Fraction of measurements replaced by a gross error "
             "(range 0.5-3 m or an angle 0.3-1.5 rad off).")):
        fn = click.option(f"--{name}", type=kind, default=0, show_default=True, help=what)(fn)
    return fn


def _faults(spec: Spec, estimator: str = "spec", **values: Any) -> Faults:
    """The Faults of the options, checked against the spec's run (a gap that does not fit is a
    bad value of its option: exit 2, nothing written)."""
    from .loop.faults import FaultError, Faults, check_faults

    try:
        faults = Faults(**values)
        check_faults(faults, spec)
    except FaultError as err:
        raise click.BadParameter(err.message, param_hint=f"'{err.option}'") from None
    if faults.any and estimator == "truth":
        raise click.UsageError("the fault options need sensors: --estimator truth has none")
    return faults


@click.group()
@click.version_option(package_name="mrsgen")
def main() -> None:
    """Generate C99 estimators and a collision-avoiding NMPC for a multi-robot team."""


@main.command()
@SPEC_ARG
@_one_line_errors
def check(spec_path: str) -> None:
    """Validate SPEC and print a short summary."""
    spec = load_spec(spec_path)
    click.echo(summary(spec))
    for line in stall_warnings(spec):
        click.echo(f"warning: {line}")


def stall_warnings(spec: Spec) -> list[str]:
    """One line per robot whose path's heading is undefined somewhere within the run (and the
    horizon after it): where its reference's world speed falls below controller.stall_speed
    (a holonomic robot with a heading of its own, reference.phi, has none)."""
    from .model import reference_stalls, team_models

    until = spec.duration + spec.controller.horizon * spec.dt
    v0 = spec.controller.stall_speed
    lines = []
    for robot, model in zip(spec.observed, team_models(spec), strict=True):
        stalls = [] if "phi" in robot.reference else reference_stalls(model, until, v0,
                                                                        spec.dt / 4)
        if not stalls:
            continue
        worst = min(stalls, key=lambda s: s.min_speed)
        others = ", ".join(f"{s.at_s:.1f}" for s in stalls if s is not worst)
        advice = ("it does not follow the tangent there (reference.phi gives it a heading of "
                  "its own)" if robot.holonomic else "it turns there at its limit at most")
        lines.append(worst.line(v0) + (f"; also at t = {others} s" if others else "")
                     + f"; {advice}")
    return lines


def summary(spec: Spec) -> str:
    """What `check` prints of a valid spec: the team, the solvers and the per-sample budget."""
    from .model import team_models
    from .problems.nmpc import sample_budget

    models = team_models(spec)
    m0 = models[0]
    lines = [
        f"{spec.name}: dt {spec.dt} s, {spec.steps} steps ({spec.duration} s)",
        f"  observer: {spec.observer.kind}, speeds {', '.join(m0.observer_speeds)}",
    ]
    for m in models:
        lines.append(f"  {m.name}: {m.kind}, states {m.nx} ({', '.join(m.states)}), speeds "
                     f"{m.nu} ({', '.join(m.speeds)}), measurements {m.ny} "
                     f"({', '.join(m.measurements)})")
    c, e = spec.controller, spec.estimator
    col = c.collision
    lines.append(f"  estimator: {e.kind}, horizon {e.horizon}, weights {e.weights}")
    lines.append(f"  controller: NMPC, horizon {c.horizon}, {len(models)} robots, "
                 + (f"collision {col.mode} (rc {col.robot_radius}, rp {col.observer_radius})"
                    if col else "no collision constraints"))
    lines.append(f"  solver: {spec.solver.integrator}, iterations {spec.solver.iterations}")
    budget = sample_budget(spec, models)
    lines.append(f"  budget: {budget.seconds * 1e3:.3g} ms a sample ({spec.solver.budget:g} of "
                 f"dt), the QP at most {budget.qp_changes} active-set changes a feedback")
    return "\n".join(lines)


@main.command()
@SPEC_ARG
@click.option("-o", "--out", "out_dir", type=click.Path(file_okay=False),
              help="Output directory (default generated/<spec name>).")
@click.option("--target", "target_name", default=None, metavar="TARGET",
              help="Build lib<name>.a and the example program for TARGET with the package's "
              "Makefile: host, aarch64-linux, cortex-m7 or cortex-m4f (Debian's cross "
              "compilers; the boards are QEMU's mps2-an500 and mps2-an386). Without it: the "
              "shared library Python loads.")
@click.option("-v", "--verbose", is_flag=True,
              help="Also a line per written file and the shared library Python loads.")
@_one_line_errors
def build(spec_path: str, out_dir: str | None, target_name: str | None, verbose: bool) -> None:
    """Write the C package of SPEC and compile it."""
    from tqdm import tqdm

    from .codegen import build_shared, generate, write_package
    from .codegen.targets import TargetError, missing_tools, target

    t = None
    if target_name is not None:
        try:
            t = target(target_name)
        except TargetError as err:
            click.echo(f"mrsgen build: {err}", err=True)
            sys.exit(2)
    spec = load_spec(spec_path)
    destination = Path(out_dir) if out_dir else Path("generated") / spec.name
    if t is not None:
        _build_for_target(spec, spec_path, destination, t, missing_tools(t), verbose)
        return
    with tqdm(total=3, desc=f"build {spec.name}", unit="stage", leave=False) as bar:
        files = generate(spec, spec_path)
        bar.update()
        written = write_package(files, destination)
        bar.update()
        library = build_shared(destination, spec.name)
        bar.update()
    if verbose:
        _echo_written(written)
        click.echo(f"compiled {library}")
    click.echo(f"{spec.name}: {len(written)} files in {destination}; link: make -C "
               f"{destination} && cc -std=c99 -I {destination} robot.c "
               f"{destination / f'lib{spec.name}.a'} -lm (CMake: {destination / 'README.md'})")


def _echo_written(written: list[Path]) -> None:
    for path in written:
        click.echo(f"wrote {path}")


def _build_for_target(spec: Spec, spec_path: str, destination: Path, t: Target,
                      missing: str | None,
                      verbose: bool) -> None:
    """The package written and built for t, or (tools missing, a failed build) nothing."""
    from .codegen import generate, write_package
    from .codegen.compiler import build_target

    if missing:
        click.echo(f"mrsgen build: {missing}", err=True)
        sys.exit(1)
    written = write_package(generate(spec, spec_path), destination,
                            before=lambda staging: build_target(staging, t))
    if verbose:
        _echo_written(written)
    library = destination / ("" if t.name == "host" else f"build/{t.name}") / f"lib{spec.name}.a"
    example = destination / t.example(spec.name)
    click.echo(f"built {library} and {example} for {t.name} ({len(written)} files in "
               f"{destination}; link: -I {destination} {library} -lm)")
    if t.name != "host":
        click.echo(f"run: {' '.join(t.run_command(str(example)))}")


@main.command()
@SPEC_ARG
@click.option("--out", "out_dir", type=click.Path(file_okay=False),
              help="Results directory (default results/<spec name>, with --seeds "
              "results/<spec name>_campaign).")
@click.option("--seed", default=0, show_default=True, help="Seed of the sensor noise.")
@click.option("--seeds", type=click.IntRange(min=1), default=None,
              help="Campaign: seeds 0..N-1, in worker processes; writes campaign.json, .csv "
              "and .png.")
@click.option("--headings", type=click.IntRange(min=1), default=None,
              help="Campaign: each seed also from K evenly spaced start headings of all "
              "robots (implies --seeds 1).")
@click.option("--workers", type=click.IntRange(min=1), default=None,
              help="Campaign worker processes (default: the number of CPUs).")
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="Campaign runs on the Dask cluster at ADDRESS (e.g. tcp://host:8786).")
@click.option("--estimator", type=click.Choice(["spec", "truth", "ekf", "mhe"]), default="spec",
              show_default=True, help="State fed back to the controller ('spec': the spec's).")
@click.option("--controller", type=click.Choice(["nmpc", "reference"]), default="nmpc",
              show_default=True, help="NMPC, or the reference speeds without feedback.")
@click.option("--plant", type=click.Choice(["model", "exact"]), default="model",
              show_default=True, help="The robots move by the spec's discrete model (as the "
              "paper's simulations), or by the kinematics integrated finely.")
@fault_options
@bag_option
@click.pass_context
@_one_line_errors
def simulate(ctx: click.Context, /, spec_path: str, out_dir: str | None, seed: int,
             seeds: int | None, headings: int | None, workers: int | None,
             scheduler: str | None, estimator: str, controller: str, plant: str,
             bag_dir: str | None, **fault_values: Any) -> None:
    """Run Algorithm 1 on SPEC; write results.json and plots (or, with --seeds/--headings, a
    campaign of runs)."""
    if seeds is not None or headings is not None:
        if ctx.get_parameter_source("seed") is not click.core.ParameterSource.DEFAULT:
            raise click.UsageError("--seed is for one run; a campaign runs seeds 0..N-1")
        if bag_dir is not None:
            raise click.UsageError("--bag is for one run")
        if scheduler:
            require("simulate", "distributed")
        _campaign(spec_path, out_dir, seeds or 1, headings, workers, estimator, controller,
                  plant, fault_values, scheduler)
        return
    if scheduler:
        raise click.UsageError("--scheduler is for a campaign (--seeds or --headings)")
    from .study.closed_loop import run_closed_loop

    spec = load_spec(spec_path)
    faults = _faults(spec, estimator, **fault_values)
    bag = _check_bag("simulate", bag_dir)
    out = Path(out_dir) if out_dir else Path("results") / spec.name
    name = spec.estimator.kind if estimator == "spec" else estimator
    result, plots = run_closed_loop(spec, name, controller, seed=seed, plant=plant, out=out,
                                    faults=faults, progress=True, bag=bag)
    click.echo(json.dumps({k: result[k] for k in ("spec", "estimator", "controller",
                                                   "solver_failures")}))
    click.echo(f"results: {out / 'results.json'}")
    for p in plots:
        click.echo(f"plot: {p}")
    if bag is not None:
        click.echo(f"bag: {bag}")


def _campaign(spec_path: str, out_dir: str | None, seeds: int, headings: int | None,
              workers: int | None, estimator: str, controller: str, plant: str,
              fault_values: dict[str, Any], scheduler: str | None) -> None:
    from .study.campaign import campaign

    spec = load_spec(spec_path)  # a bad spec stops here, before anything is written
    faults = _faults(spec, estimator, **fault_values)
    out = Path(out_dir) if out_dir else Path("results") / f"{spec.name}_campaign"
    report = campaign(spec_path, seeds, headings=headings, workers=workers,
                      estimator=estimator, controller=controller, plant=plant, out_dir=out,
                      progress=True, faults=faults, scheduler=scheduler)
    click.echo(json.dumps({"spec": report["spec"], "estimator": report["estimator"],
                           **report["summary"]}))
    for name in ("campaign.json", "campaign.csv"):
        click.echo(f"results: {out / name}")
    click.echo(f"plot: {out / 'campaign.png'}")


@main.command()
@SPEC_ARG
@click.option("--runs", default=15, show_default=True, help="Monte-Carlo runs per noise case.")
@click.option("--workers", default=2, show_default=True, help="Worker processes.")
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="Run on the Dask cluster at ADDRESS instead (e.g. tcp://host:8786).")
@click.option("--seed", default=0, show_default=True)
@click.option("--out", "out_dir", type=click.Path(file_okay=False),
              help="Results directory (default results/<spec name>_compare).")
@fault_options
@_one_line_errors
def compare(spec_path: str, runs: int, workers: int, scheduler: str | None, seed: int,
            out_dir: str | None, **fault_values: Any) -> None:
    """Monte-Carlo study of MHE against EKF over the spec's noise cases."""
    if scheduler:
        require("compare", "distributed")
    from .study.compare import compare as run_compare
    from .study.tables import compare_table

    spec = load_spec(spec_path)
    faults = _faults(spec, **fault_values)
    out = Path(out_dir) if out_dir else Path("results") / f"{spec.name}_compare"
    result = run_compare(spec_path, runs=runs, workers=workers, seed=seed, out_dir=out,
                         faults=faults, scheduler=scheduler)
    click.echo(compare_table(result))
    for name in ("compare.json", "compare.csv", "compare.png"):
        click.echo(f"results: {out / name}")


@main.command()
@click.argument("spec_path", metavar="[SPEC]", required=False, type=click.Path(dir_okay=False))
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
@click.option("--runs", type=click.IntRange(min=1), default=5, show_default=True,
              help="Seeded noisy closed loops timed for the total per sample.")
@click.option("--record", is_flag=True,
              help="Also write SPEC's .bench.json beside it: the worst case its headers quote.")
@click.option("--footprint", "footprint_only", is_flag=True,
              help="Only the footprint: code and RAM of the library with one station on every "
              "target (with --record, kept in the record beside the timing).")
@click.option("--sweep", "sweeps", multiple=True, metavar="NAME=V1,V2,...",
              help="Time the NMPC against robots=... or horizon=... (the other at its default); "
                   "teams from SPEC's robots, or generated with crossing paths without SPEC.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False),
              help="Sweep results directory (default results/sweep).")
@_one_line_errors
def bench(spec_path: str | None, as_json: bool, runs: int, record: bool, footprint_only: bool,
          sweeps: tuple[str, ...], out_dir: str | None) -> None:
    """Timing table of the generated solvers (measured inside C) against CasADi+IPOPT; with
    --sweep, the NMPC's cost against the team size and the horizon."""
    from .study.bench import run_bench
    from .study.tables import bench_table

    if sweeps:
        _bench_sweep(spec_path, sweeps, out_dir, as_json)
        return
    if spec_path is None:
        raise click.UsageError("bench needs SPEC (or --sweep)")
    spec = load_spec(spec_path)
    if footprint_only:
        _bench_footprint(spec, spec_path, as_json, record)
        return
    result = run_bench(spec, spec_path, runs=runs)
    click.echo(json.dumps(result, indent=1) if as_json else bench_table(result))
    if record:
        from .codegen.measured import bench_record, write_record

        path = write_record(bench_record(result, spec_path, runs), spec_path)
        click.echo(f"record: {path} (quoted by the headers of the next build)", err=as_json)



def _bench_footprint(spec: Spec, spec_path: str, as_json: bool, record: bool) -> None:
    from .study.footprint import footprint
    from .study.tables import footprint_table

    result = footprint(spec, spec_path)
    click.echo(json.dumps({"footprint": result}, indent=1) if as_json
               else footprint_table(result))
    if record:
        from .codegen.measured import footprint_record, write_record

        path = write_record(footprint_record(result, spec_path), spec_path)
        click.echo(f"record: {path} (the package README of the next build states it)",
                   err=as_json)


def _bench_sweep(spec_path: str | None, sweeps: tuple[str, ...], out_dir: str | None,
                 as_json: bool) -> None:
    import yaml

    from .study import sweep

    try:
        parsed = sweep.parse_sweeps(sweeps)
    except ValueError as err:
        raise click.BadParameter(str(err), param_hint="--sweep") from None
    data = None
    if spec_path is not None:
        load_spec(spec_path)  # one-line errors for a bad spec
        data = yaml.safe_load(Path(spec_path).read_text(encoding="utf-8"))
    report = sweep.run_sweep(parsed, data, progress=not as_json)
    out = Path(out_dir or "results/sweep")
    out.mkdir(parents=True, exist_ok=True)
    paths = [sweep.write_csv(out / "sweep.csv", report["points"]),
             sweep.plot(out / "sweep.png", report)]
    (out / "sweep.json").write_text(json.dumps(report, indent=1), encoding="utf-8")
    if as_json:
        keys = ("points", "exponent_robots", "exponent_horizon")
        click.echo(json.dumps({k: report[k] for k in keys}, indent=1))
        return
    click.echo(f"{'robots':>6} {'horizon':>7} {'median ms':>10} {'p99 ms':>8} {'max ms':>8} "
               f"{'workspace':>11} {'failures':>8}")
    for p in report["points"]:
        click.echo(f"{p['robots']:>6} {p['horizon']:>7} {p['median_ms']:>10.3f} "
                   f"{p['p99_ms']:>8.3f} {p['max_ms']:>8.3f} {p['workspace_bytes']:>11} "
                   f"{p['failures']:>8}")
    for key in ("robots", "horizon"):
        e = report[f"exponent_{key}"]
        click.echo(f"median ~ {key}^{e:.2f}" if e is not None else f"{key}: too few points")
    for path in [*paths, out / "sweep.json"]:
        click.echo(f"results: {path}")


def _silent(ctx: click.Context, param: click.Parameter,
            values: tuple[str, ...]) -> dict[str, float]:
    out: dict[str, float] = {}
    for value in values:
        robot, at, t = value.partition("@")
        try:
            out[robot] = float(t)
        except ValueError:
            raise click.BadParameter(f"expected ROBOT@T (T in team seconds), found {value!r}",
                                     ctx, param) from None
        if not at or not robot or out[robot] < 0:
            raise click.BadParameter(f"expected ROBOT@T with T >= 0, found {value!r}", ctx,
                                     param)
    return out


@main.command()
@SPEC_ARG
@click.option("--speed", type=click.FloatRange(min=0.0, min_open=True), default=1.0,
              show_default=True, help="Team time runs this many times faster than real time (the "
              "sample time shrinks by X; the physics does not change).")
@click.option("--loss", type=PROBABILITY, default=0.0, show_default=True,
              help="Probability that a message is lost (every link).")
@click.option("--delay-ms", type=click.FloatRange(min=0.0), default=0.0, show_default=True,
              help="Delay of every message (team ms).")
@click.option("--jitter-ms", type=click.FloatRange(min=0.0), default=0.0, show_default=True,
              help="Each message's delay is delay + U(-J, J), at least 0 (team ms).")
@click.option("--silent", multiple=True, callback=_silent, metavar="ROBOT@T",
              help="ROBOT stops answering at team time T s (repeatable).")
@click.option("--seed", default=0, show_default=True, help="Seed of the noise and faults.")
@click.option("--window", type=click.FloatRange(0.0, 1.0, min_open=True, max_open=True),
              default=0.5, show_default=True,
              help="Fraction of a sample the station waits for late data before it goes on.")
@click.option("--domain", type=click.IntRange(0, 232), default=None,
              help="DDS domain (default $ROS_DOMAIN_ID or 0).")
@click.option("--station", type=click.Choice(["c", "python"]), default="c", show_default=True,
              help="The station: the package's C node (<name>_node, Cyclone DDS's C library) or "
              "the Python process (the C station through cffi).")
@click.option("--priority", type=click.IntRange(0, 99), default=20, show_default=True,
              help="Real-time priority (SCHED_FIFO) of the station, as a robot's control loop "
              "runs, and of the robot and sensor processes, as the physics they stand for; "
              "0: normal scheduling.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False),
              help="Results directory (default results/<spec name>_field).")
@bag_option
@_one_line_errors
def field(spec_path: str, speed: float, loss: float, delay_ms: float, jitter_ms: float,
          silent: dict[str, float], seed: int, window: float, domain: int | None,
          station: str, priority: int, out_dir: str | None, bag_dir: str | None) -> None:
    """A networked team on this machine: a process per robot, the sensor, the station, over
    DDS (ROS 2 topics); writes results.json and plots."""
    require("field", "cyclonedds")
    from .field import FieldError, FieldOptions, run_field
    from .field.run import check_options

    spec = load_spec(spec_path)
    out = Path(out_dir) if out_dir else Path("results") / f"{spec.name}_field"
    options = FieldOptions(speed=speed, loss=loss, delay_ms=delay_ms, jitter_ms=jitter_ms,
                           silent=silent, seed=seed, window=window, domain=domain,
                           station=station, priority=priority)
    try:
        check_options(spec, options)
    except FieldError as err:
        raise click.UsageError(str(err)) from None
    bag = _check_bag("field", bag_dir)
    if station == "c":
        from .field.node import NodeUnavailableError, build_node
        from .runtime import build as build_package

        try:   # before any process starts: a missing C library is one line
            build_node(build_package(spec).directory, spec.name)
        except NodeUnavailableError as err:
            click.echo(f"mrsgen field: {err}", err=True)
            sys.exit(2)
    try:
        result, plots = run_field(spec_path, options, out=out, progress=True, bag=bag)
    except FieldError as err:
        click.echo(f"mrsgen field: {err}", err=True)
        sys.exit(1)
    except KeyboardInterrupt:
        click.echo("mrsgen field: interrupted; every process it started has ended", err=True)
        sys.exit(130)
    f = result["field"]
    click.echo(json.dumps({"spec": result["spec"], "min_pair_distance_m":
                           result["min_pair_distance_m"], "tracking_error_steady_m":
                           {n: m["tracking_error_steady_m"] for n, m in result["robots"].items()},
                           "deadline_misses": f["station"]["deadline_misses"],
                           "lost_robots": sorted(result["lost_robots"])}))
    click.echo(f"results: {out / 'results.json'}")
    for p in plots:
        click.echo(f"plot: {p}")
    if bag is not None:
        click.echo(f"bag: {bag}")


if __name__ == "__main__":
    main()
