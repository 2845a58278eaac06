"""Where a study's runs execute (mrsgen/study/workers.py): the same results in this process,
in worker processes and on a Dask cluster (a distributed.LocalCluster started here)."""

import json

import pytest
from click.testing import CliRunner
from conftest import EXAMPLES, write_spec

from mrsgen.cli import main
from mrsgen.study.workers import run_tasks


def _square(x: int) -> int:
    return x * x


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as c:
        yield c.scheduler_address


def test_the_same_results_in_task_order_wherever_they_run(cluster):
    tasks = list(range(12))
    expected = [x * x for x in tasks]
    assert run_tasks(_square, tasks, workers=1) == expected
    assert run_tasks(_square, tasks, workers=2) == expected
    assert run_tasks(_square, tasks, scheduler=cluster) == expected


def test_compare_on_a_cluster_gives_the_local_numbers(cluster, tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text((EXAMPLES / "mhe_vs_ekf.yaml").read_text().replace("duration: 20.0",
                                                                        "duration: 3.0"))
    reports = []
    for extra in ([], ["--scheduler", cluster]):
        out = tmp_path / ("cluster" if extra else "local")
        result = CliRunner().invoke(main, ["compare", str(path), "--runs", "2", "--out",
                                           str(out), *extra])
        assert result.exit_code == 0, result.output
        reports.append(json.loads((out / "compare.json").read_text()))
    assert reports[0]["cases"] == reports[1]["cases"]
    assert reports[1]["scheduler"] == cluster


def test_a_campaign_on_a_cluster_gives_the_local_numbers(cluster, tmp_path, small_spec_data):
    small_spec_data["duration"] = 2.0
    path = write_spec(tmp_path / "tiny.yaml", small_spec_data)
    runs = []
    for extra in (["--workers", "1"], ["--scheduler", cluster]):
        out = tmp_path / extra[0].strip("-")
        result = CliRunner().invoke(main, ["simulate", str(path), "--seeds", "3", "--estimator",
                                           "ekf", "--out", str(out), *extra])
        assert result.exit_code == 0, result.output
        report = json.loads((out / "campaign.json").read_text())
        runs.append([{k: v for k, v in r.items() if k != "max_sample_ms"}
                     for r in report["runs"]])
    assert runs[0] == runs[1]
