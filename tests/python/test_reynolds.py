"""Swimmers in MuJoCo with inertia: the drag MuJoCo applies, and the Stokes limit it must reach.

Oracles: MuJoCo's own site Jacobians (the drag's generalized forces summed
link by link, against the callback's vectorized sums), and zpm's kinematic
viscous model, which MuJoCo's full dynamics must reproduce as the links'
inertia vanishes (and leave, in proportion, as it grows).
"""

import numpy as np
import pytest

import zpm

import mujoco  # a test dependency: make test installs it, and a missing one fails the run


def test_drag_is_the_sum_of_each_links_resistive_force(rng):
    from zpm.execution.fluid import ResistiveDrag

    chain = zpm.ViscousChain(7, base_link=2, drag_ratio=4.0)
    fluid = zpm.Fluid(0.01, drag_coefficient=2.5)
    model = zpm.mujoco_model(chain, fluid=fluid)
    data = mujoco.MjData(model)
    data.qpos[:] = rng.uniform(-1, 1, model.nq)
    data.qvel[:] = rng.uniform(-1, 1, model.nv)
    mujoco.mj_forward(model, data)
    data.qfrc_passive[:] = 0.0
    ResistiveDrag(model, chain, fluid)(model, data)
    expected = np.zeros(model.nv)
    l, k, c = chain.link_length, chain.drag_ratio, fluid.drag_coefficient
    for i in range(chain.n_links):
        site = model.site(f"centre_{i}").id
        jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        mujoco.mj_jacSite(model, data, jacp, jacr, site)
        velocity, spin = jacp @ data.qvel, (jacr @ data.qvel)[2]
        along = data.site_xmat[site].reshape(3, 3)[:, 0]
        across = np.cross([0, 0, 1], along)
        force = -c * l * (velocity @ along * along + k * (velocity @ across) * across)
        expected += jacp.T @ force + jacr.T @ np.array([0, 0, -c * k * l**3 / 12 * spin])
    np.testing.assert_allclose(data.qfrc_passive, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


def test_reynolds_number_is_mass_times_rate_over_drag():
    chain = zpm.ViscousChain(13)
    fluid = zpm.Fluid.at_reynolds(chain, 0.5, joint_rate=2.0, drag_coefficient=3.0)
    assert fluid.link_mass == pytest.approx(0.5 * 3.0 * chain.link_length / 2.0)
    assert fluid.reynolds(chain, 2.0) == pytest.approx(0.5)
    assert fluid.relaxation_time(chain) == pytest.approx(fluid.link_mass / (3.0 * 10.0 * chain.link_length))
    with pytest.raises(ValueError, match="link_mass"):
        zpm.Fluid(0.0)


def base_gap(chain, reynolds: float) -> float:
    """MuJoCo's final base pose against zpm's viscous model integrated along the joint path MuJoCo
    executed, for a 0.7 s motion at ``reynolds``."""
    rng = np.random.default_rng(0)
    q0 = rng.uniform(-0.5, 0.5, chain.n_joints)
    fluid = zpm.Fluid.at_reynolds(chain, reynolds, joint_rate=1.0)
    trajectory = zpm.time_parametrize(np.array([q0, q0 + rng.uniform(-0.5, 0.5, chain.n_joints)]), 1.0, 4.0,
                                      rate=max(1000.0, 1.0 / fluid.relaxation_time(chain)))
    run = zpm.simulate(chain, trajectory, zpm.PDServo(feedforward=True), fluid=fluid, settle=0.1)
    final = run.base_pose[-1]
    assert np.linalg.norm(final[:2, 3]) > 1e-2  # the base does swim
    kinematic = zpm.integrate_base(chain, run.q, max_step=1e-3)[-1]
    return float(np.abs([final[0, 3] - kinematic[0], final[1, 3] - kinematic[1],
                         np.arctan2(final[1, 0], final[0, 0]) - kinematic[2]]).max())


def test_vanishing_inertia_reproduces_the_viscous_connection():
    chain = zpm.ViscousChain(9)
    low, higher = base_gap(chain, 3e-3), base_gap(chain, 3e-2)
    assert low < 1e-4
    assert 5 * low < higher < 20 * low  # the gap is inertia's: in proportion to the Reynolds-like number


def test_reynolds_study_writes_its_report(tmp_path):
    from zpm.experiments import reynolds_study

    rows = reynolds_study.run_study(tmp_path, scenes=["emplacement-1"], methods=["rrt"], seeds=1,
                                    reynolds=[0.1, 10.0], workers=1, command="test")
    assert [r["reynolds"] for r in rows] == [0.1, 10.0]
    # RRT's plan moves the base; with little inertia it moves as planned, with more it does not.
    errors = [abs(r["final_displacement"] - r["planned_displacement"]) for r in rows]
    assert errors[0] < 0.05 * rows[0]["planned_displacement"] and errors[0] < errors[1]
    first = [(tmp_path / name).read_text() for name in ("reynolds_cells.csv", "reynolds.md", "reynolds.json")]
    assert (tmp_path / "reynolds.png").stat().st_size > 0
    reynolds_study.rewrite_report(tmp_path)
    assert [(tmp_path / name).read_text() for name in ("reynolds_cells.csv", "reynolds.md", "reynolds.json")] == first


def test_the_fluid_stays_with_its_swimmer_across_threads():
    from concurrent.futures import ThreadPoolExecutor

    swimmer, floater = zpm.ViscousChain(7), zpm.FreeFloatingChain(7)
    path = np.array([np.zeros(6), np.full(6, 0.4)])
    fluid = zpm.Fluid.at_reynolds(swimmer, 0.1, joint_rate=1.0)
    swim = zpm.time_parametrize(path, 1.0, 4.0, rate=max(1000.0, 1.0 / fluid.relaxation_time(swimmer)))
    float_ = zpm.time_parametrize(path, 1.0, 4.0)
    servo = zpm.PDServo(feedforward=True)
    alone = [zpm.simulate(swimmer, swim, servo, fluid=fluid).base_pose[-1],
             zpm.simulate(floater, float_, servo).base_pose[-1]]
    with ThreadPoolExecutor(4) as pool:
        swimmers = [pool.submit(zpm.simulate, swimmer, swim, servo, fluid=fluid) for _ in range(2)]
        floaters = [pool.submit(zpm.simulate, floater, float_, servo) for _ in range(2)]
        for future in swimmers:
            np.testing.assert_array_equal(future.result().base_pose[-1], alone[0])
        for future in floaters:
            np.testing.assert_array_equal(future.result().base_pose[-1], alone[1])
