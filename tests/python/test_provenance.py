"""What made a results file is recorded with it: revision, command, date, machine and P's speed there."""

import numpy as np
import pytest

import zpm
from zpm.experiments.provenance import describe, provenance, rows_made, sweep_machine


def test_provenance_names_code_command_date_and_machine():
    head = provenance("zpm demo")
    assert head["command"] == "zpm demo" and head["git_revision"] and head["date"].endswith("+00:00")
    machine = head["machine"]
    assert machine["cores"] >= 1 and machine["cpu"] and machine["p13_ns"] > 0
    sentence = describe(head)
    assert "`zpm demo`" in sentence and head["git_revision"] in sentence and "P at 13 links" in sentence


def test_sweep_rows_without_a_machine_say_so():
    assert "do not record" in sweep_machine({"git_revision": "abc1234"})
    assert "P at 13 links 650 ns" in sweep_machine({"cpu": "x", "cores": 2, "p13_ns": 650.0})


@pytest.mark.timing
def test_timing_of_p_grows_with_the_links():
    # P is linear in the link count (one pass over the links): 51 links cost several times 5 links. A timer
    # that timed nothing, or divided by the wrong count, would not see it.
    def seconds(n_links):
        chain = zpm.ViscousChain(n_links)
        return chain._core.time_selected_rows(np.full(chain.n_joints, 0.3), 2000, 5)

    small, large = seconds(5), seconds(51)
    assert 0 < small and 2.0 < large / small < 50.0


def test_timing_of_p_refuses_bad_counts():
    chain = zpm.ViscousChain(5)
    with pytest.raises(ValueError, match="calls"):
        chain._core.time_selected_rows(np.zeros(4), 0, 3)
    with pytest.raises(ValueError, match="theta"):
        chain._core.time_selected_rows(np.zeros(3), 10, 3)


def test_rows_made_names_each_revision_once_with_its_machine():
    rows = [{"git_revision": "aaa", "cpu": "X", "cores": 2, "p13_ns": 700.0},
            {"git_revision": "aaa", "cpu": "Y", "cores": 8, "p13_ns": 300.0},
            {"git_revision": "bbb", "cpu": "Y", "cores": 8, "p13_ns": 300.0}]
    assert rows_made(rows) == ("at aaa on X (2 cores; P at 13 links 700 ns); "
                               "at bbb on Y (8 cores; P at 13 links 300 ns)")
    assert rows_made([]) == "no rows"


def test_a_study_records_the_code_it_started_with(tmp_path, monkeypatch):
    # A long study whose sources are edited while it runs must keep the revision it ran, not the edited one.
    from zpm.experiments import _study

    tree = {"revision": "abc1234"}
    monkeypatch.setattr(_study, "provenance", lambda command: {"git_revision": tree["revision"], "command": command})

    def task(number):
        tree["revision"] = "abc1234+changes"  # an edit while the study runs
        return [{"task": number}]

    written = {}
    _study.run_study(tmp_path, "study", task, [1, 2], workers=1, command="zpm x",
                     report=lambda out, rows, head: written.update(head, rows=rows))
    assert written["git_revision"] == "abc1234" and written["experiment"] == "study"
    assert written["rows"] == [{"task": 1}, {"task": 2}] and written["wall_seconds"] >= 0
