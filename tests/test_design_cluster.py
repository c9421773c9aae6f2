"""design, repair and sweep on a real Dask cluster (distributed.LocalCluster, two worker
processes): the same answers as in this process. All slow: a cluster takes seconds to start."""

from __future__ import annotations

from pathlib import Path

import pytest

import dexgroup
from dask_cluster import cluster  # noqa: F401  (the fixture)
from dexgroup.design.cluster import executor
from dexgroup.design.family import parse_family
from dexgroup.design.repair import repair
from dexgroup.design.search import Problem, design
from dexgroup.design.space import Vocabulary
from dexgroup.design.sweep import sweep, table

pytestmark = pytest.mark.slow


def test_the_designs_are_the_same_on_a_local_cluster(cluster):  # noqa: F811
    voc = Vocabulary(kinds=("R", "P"), contacts=("point-with-friction", "line-with-friction"), max_joints=2)
    problem = Problem("G(z)", (3, 3), voc, limit=4)
    here = design(problem)
    with executor(scheduler=cluster.scheduler_address) as ex:
        there = design(problem, ex)
    assert [(d.hash, d.key, d.scheme) for d in there.designs] == [(d.hash, d.key, d.scheme) for d in here.designs]
    assert len(here.designs) == 4 and (there.stats.candidates, there.stats.pruned) == (here.stats.candidates,
                                                                                       here.stats.pruned)
    assert "2 workers" in there.where




def test_the_repairs_are_the_same_on_a_local_cluster(cluster):  # noqa: F811
    hand = dexgroup.load("2F-2RR")
    here = repair(hand, limit=3)
    with executor(scheduler=cluster.scheduler_address) as ex:
        there = repair(hand, limit=3, executor=ex)
    assert [(r.edits, r.text) for r in there.repairs] == [(r.edits, r.text) for r in here.repairs]
    assert len(here.repairs) == 3 and (there.tried, there.screened) == (here.tried, here.screened)


def test_a_sweep_gives_the_same_table_on_a_local_cluster(cluster, tmp_path):  # noqa: F811
    spec = Path("catalogs/families/planar-fingers.family")
    family = parse_family(spec.read_text(), str(spec))
    here = sweep(family, tmp_path / "here.sqlite")
    with executor(scheduler=cluster.scheduler_address) as ex:
        there = sweep(family, tmp_path / "there.sqlite", ex)
    assert there.complete and there.analysed == here.analysed == 8 and "2 workers" in there.where
    assert table(tmp_path / "there.sqlite") == table(tmp_path / "here.sqlite")
    assert [r["params"] for r in there.rows] == [r["params"] for r in here.rows]


def test_a_sweep_of_a_folder_of_models_gives_the_same_table_on_a_local_cluster(cluster, tmp_path):  # noqa: F811
    from dexgroup.design.models import model_family
    from test_sweep import models_folder

    family = model_family(str(models_folder(tmp_path)), postures=("reference", "random:1"))
    here = sweep(family, tmp_path / "here.sqlite")
    with executor(scheduler=cluster.scheduler_address) as ex:
        there = sweep(family, tmp_path / "there.sqlite", ex)
    assert there.complete and there.analysed == here.analysed == 4 and there.invalid == 2
    assert table(tmp_path / "there.sqlite") == table(tmp_path / "here.sqlite")
